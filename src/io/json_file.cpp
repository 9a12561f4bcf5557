// SPDX-License-Identifier: MIT
#include "luxplan/io/json_file.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/core/text.h"

namespace luxplan::io {

namespace {

// Larger than any quantity a luxplan file holds (limits.h), smaller than a 300-digit typo.
constexpr double kLargestNumber = 1e15;

// The DOM parser, keeping the byte offset of the error it reports: nlohmann reports a number
// that overflows a double (1e999, -1e400) as out_of_range.406, which carries no offset.
class LocatingParser : public nlohmann::detail::json_sax_dom_parser<nlohmann::json> {
 public:
  explicit LocatingParser(nlohmann::json& result) : json_sax_dom_parser(result, true) {}
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& token, const Exception& e) {
    m_position = position;
    m_token = token;
    return json_sax_dom_parser::parse_error(position, token, e);
  }
  std::size_t position() const { return m_position; }
  const std::string& token() const { return m_token; }

 private:
  std::size_t m_position = 0;
  std::string m_token;
};

}  // namespace

nlohmann::json readJsonFile(const std::filesystem::path& file) {
  std::ifstream in = openInputFile(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  // An error at the 1-based line and column of a byte offset.
  auto errorAt = [&](std::size_t byte, const std::string& message) {
    const std::size_t offset = std::min<std::size_t>(byte > 0 ? byte - 1 : 0, text.size());
    int line = 1;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < offset; ++i)
      if (text[i] == '\n') {
        ++line;
        lineStart = i + 1;
      }
    return Error(file.string(), line,
                 "column " + std::to_string(offset - lineStart + 1) + ": " + message);
  };
  nlohmann::json root;
  LocatingParser parser(root);
  try {
    nlohmann::json::sax_parse(text, &parser);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    if (auto pos = what.find("syntax error"); pos != std::string::npos) what = what.substr(pos);
    throw errorAt(e.byte, "invalid JSON (" + what + "; NaN and Infinity are not allowed)");
  } catch (const nlohmann::json::out_of_range&) {
    // The offset is that of the character after the number.
    throw errorAt(parser.position() > parser.token().size()
                      ? parser.position() - parser.token().size() + 1
                      : 1,
                  "number " + parser.token() + " is out of range (larger than 1.8e308)");
  }
  return root;
}

JsonObject::JsonObject(const nlohmann::json& node, std::string file, std::string pointer)
    : m_node(&node), m_file(std::move(file)), m_pointer(std::move(pointer)) {
  if (!node.is_object()) fail("expected a JSON object");
}

std::string JsonObject::pointer(const std::string& key) const {
  std::string p = m_pointer.empty() ? std::string() : m_pointer;
  if (!key.empty()) p += "/" + key;
  return p.empty() ? "/" : p;
}

void JsonObject::fail(const std::string& message, const std::string& key) const {
  throw Error(m_file, pointer(key), message);
}

bool JsonObject::has(const std::string& key) const {
  m_used.insert(key);
  return m_node->contains(key) && !(*m_node)[key].is_null();
}

const nlohmann::json& JsonObject::at(const std::string& key) const {
  m_used.insert(key);
  auto it = m_node->find(key);
  if (it == m_node->end()) fail("missing required key \"" + key + "\"");
  return *it;
}

const nlohmann::json& JsonObject::raw(const std::string& key) const { return at(key); }

double JsonObject::toNumber(const nlohmann::json& value, const std::string& key) const {
  if (!value.is_number()) fail("expected a number", key);
  const double x = value.get<double>();
  if (!std::isfinite(x)) fail("number is not finite", key);
  // No quantity luxplan reads comes near; a 300-digit figure is a typing or export error.
  if (std::abs(x) > kLargestNumber) fail("number " + value.dump() + " is implausibly large", key);
  return x;
}

Vec3 JsonObject::position(const std::string& key) const {
  const Vec3 p = vec3(key);
  if (p.cwiseAbs().maxCoeff() > limits::kCoordinateM)
    fail(
        "position is more than " + fmt::format("{:g}", limits::kCoordinateM) + " m from the origin",
        key);
  return p;
}

std::filesystem::path JsonObject::path(const std::string& key,
                                       const std::filesystem::path& base) const {
  const std::string name = string(key);
  if (name.empty()) fail("file name is empty", key);
  if (name.find('\0') != std::string::npos) fail("file name contains a NUL character", key);
  return (base / name).lexically_normal();
}

double JsonObject::number(const std::string& key) const { return toNumber(at(key), key); }

std::optional<double> JsonObject::optionalNumber(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return number(key);
}

double JsonObject::numberIn(const std::string& key, double lo, double hi) const {
  const double x = number(key);
  if (x < lo || x > hi)
    fail("value " + std::to_string(x) + " is outside [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]",
         key);
  return x;
}

std::string JsonObject::string(const std::string& key) const {
  const auto& v = at(key);
  if (!v.is_string()) fail("expected a string", key);
  return v.get<std::string>();
}

std::optional<std::string> JsonObject::optionalString(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return string(key);
}

std::optional<bool> JsonObject::optionalBool(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  const auto& v = at(key);
  if (!v.is_boolean()) fail("expected true or false", key);
  return v.get<bool>();
}

Vec3 JsonObject::vec3(const std::string& key) const {
  const auto& v = at(key);
  if (!v.is_array() || v.size() != 3) fail("expected an array of 3 numbers", key);
  Vec3 r;
  for (int i = 0; i < 3; ++i)
    r[i] = toNumber(v[static_cast<std::size_t>(i)], key + "/" + std::to_string(i));
  return r;
}

std::optional<Vec3> JsonObject::optionalVec3(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return vec3(key);
}

Polygon2 JsonObject::polygon(const std::string& key) const {
  const auto& v = at(key);
  if (!v.is_array()) fail("expected an array of [x, y] points", key);
  Polygon2 points;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = key + "/" + std::to_string(i);
    if (!v[i].is_array() || v[i].size() != 2) fail("expected a point [x, y]", where);
    points.emplace_back(toNumber(v[i][0], where + "/0"), toNumber(v[i][1], where + "/1"));
    if (points.back().cwiseAbs().maxCoeff() > limits::kCoordinateM)
      fail("point is more than " + fmt::format("{:g}", limits::kCoordinateM) + " m from the origin",
           where);
  }
  return points;
}

JsonObject JsonObject::object(const std::string& key) const {
  return JsonObject(at(key), m_file, pointer(key));
}

void JsonObject::forEachObject(const std::string& key,
                               const std::function<void(const JsonObject&)>& visit) const {
  if (!has(key)) return;
  const auto& v = at(key);
  if (!v.is_array()) fail("expected an array", key);
  for (std::size_t i = 0; i < v.size(); ++i)
    visit(JsonObject(v[i], m_file, pointer(key) + "/" + std::to_string(i)));
}

void JsonObject::finish(Diagnostics& diagnostics) const {
  for (const auto& [key, value] : m_node->items())
    if (!m_used.count(key))
      diagnostics.warn(m_file + ": " + pointer(key) + ": unknown key ignored");
}

}  // namespace luxplan::io
