// SPDX-License-Identifier: MIT
#include "luxplan/io/json_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "luxplan/core/error.h"

namespace luxplan::io {

nlohmann::json readJsonFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Convert the byte offset to line and column for the message.
    const std::size_t offset = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    int line = 1;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < offset; ++i)
      if (text[i] == '\n') {
        ++line;
        lineStart = i + 1;
      }
    std::string what = e.what();
    if (auto pos = what.find("syntax error"); pos != std::string::npos) what = what.substr(pos);
    throw Error(file.string(), line,
                "column " + std::to_string(offset - lineStart + 1) + ": invalid JSON (" + what +
                    "; NaN and Infinity are not allowed)");
  }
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
  return x;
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
  for (int i = 0; i < 3; ++i) r[i] = toNumber(v[static_cast<std::size_t>(i)], key + "/" + std::to_string(i));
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
