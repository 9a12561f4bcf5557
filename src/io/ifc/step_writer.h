// SPDX-License-Identifier: MIT
// Private to the IFC writers: writing ISO 10303-21 instances (numbers, strings, references).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "luxplan/core/geometry.h"

namespace luxplan::io::step::writing {

// A STEP REAL: always with a decimal point, exponent as E.
inline std::string real(double v) {
  if (!std::isfinite(v)) v = 0;
  if (std::abs(v) < 1e-300) return "0.";
  std::string s = fmt::format("{:.12g}", v);
  for (char& c : s)
    if (c == 'e') c = 'E';
  if (s.find('.') == std::string::npos) {
    const auto e = s.find('E');
    s.insert(e == std::string::npos ? s.size() : e, ".");
  }
  return s;
}

// A STEP string literal from UTF-8: '' and \\ escaped, other than printable ASCII as \X2\ (UTF-16)
// or \X4\ (beyond the BMP).
inline std::string text(const std::string& utf8) {
  std::string out = "'";
  for (std::size_t i = 0; i < utf8.size();) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    if (c >= 0x20 && c < 0x7f) {
      if (c == '\'')
        out += "''";
      else if (c == '\\')
        out += "\\\\";
      else
        out += static_cast<char>(c);
      ++i;
      continue;
    }
    std::uint32_t cp = c;
    int extra = 0;
    if (c >= 0xf0)
      cp = c & 0x07, extra = 3;
    else if (c >= 0xe0)
      cp = c & 0x0f, extra = 2;
    else if (c >= 0xc0)
      cp = c & 0x1f, extra = 1;
    else
      cp = '?';
    ++i;
    for (int k = 0; k < extra && i < utf8.size(); ++k, ++i)
      cp = (cp << 6) | (static_cast<unsigned char>(utf8[i]) & 0x3f);
    out +=
        cp > 0xffff ? fmt::format("\\X4\\{:08X}\\X0\\", cp) : fmt::format("\\X2\\{:04X}\\X0\\", cp);
  }
  return out + "'";
}

inline std::string ref(std::uint32_t id) { return "#" + std::to_string(id); }

inline std::string refs(const std::vector<std::uint32_t>& ids) {
  std::string s = "(";
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? "," : "") + ref(ids[i]);
  return s + ")";
}

class Writer {
 public:
  explicit Writer(std::uint32_t firstId) : m_next(firstId) {}

  std::uint32_t add(const std::string& type, const std::string& arguments) {
    const std::uint32_t id = m_next++;
    m_text += fmt::format("#{}={}({});\n", id, type, arguments);
    ++m_count;
    return id;
  }
  std::uint32_t point(const Vec3& p) {
    return add("IFCCARTESIANPOINT",
               fmt::format("({},{},{})", real(p.x()), real(p.y()), real(p.z())));
  }
  std::uint32_t direction(const Vec3& d) {
    return add("IFCDIRECTION", fmt::format("({},{},{})", real(d.x()), real(d.y()), real(d.z())));
  }
  std::uint32_t axis(const Vec3& origin, const Vec3& z, const Vec3& x) {
    const std::uint32_t p = point(origin), a = direction(z), r = direction(x);
    return add("IFCAXIS2PLACEMENT3D", fmt::format("{},{},{}", ref(p), ref(a), ref(r)));
  }
  const std::string& text() const { return m_text; }
  std::size_t count() const { return m_count; }

 private:
  std::uint32_t m_next;
  std::string m_text;
  std::size_t m_count = 0;
};

}  // namespace luxplan::io::step::writing
