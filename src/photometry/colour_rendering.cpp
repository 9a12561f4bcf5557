// SPDX-License-Identifier: MIT
// Ra as photometry files write it.
#include <cctype>
#include <string>

#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {

std::optional<double> parseColourRendering(std::string_view text) {
  std::string t;
  for (char ch : text)
    if (!std::isspace(static_cast<unsigned char>(ch)))
      t += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  // CIE 29.2 groups, with and without the letter.
  if (t == "1A") return 90.0;
  if (t == "1B" || t == "1") return 80.0;
  if (t == "2A") return 70.0;
  if (t == "2B" || t == "2") return 60.0;
  if (t == "3") return 40.0;
  if (t == "4") return 20.0;
  // The first number of two or three digits, after any "RA", "CRI", ">", "≥", "=", ":".
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(t[i]))) continue;
    std::size_t end = i;
    while (end < t.size() && std::isdigit(static_cast<unsigned char>(t[end]))) ++end;
    const int value = std::stoi(t.substr(i, std::min<std::size_t>(end - i, 4)));
    if (end - i >= 2 && end - i <= 3 && value >= 10 && value <= 100)
      return static_cast<double>(value);
    return std::nullopt;  // "0", a year, a part number: not a rendering index
  }
  return std::nullopt;
}

std::optional<double> parseColourTemperature(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) continue;
    std::size_t end = i;
    while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
    const std::size_t digits = end - i;
    if (digits > 5) return std::nullopt;
    const int value = std::stoi(std::string(text.substr(i, digits)));
    if (digits >= 4 && value >= 1000 && value <= 20000) return static_cast<double>(value);
    if (digits == 3 && value / 100 >= 6 && value % 100 >= 17 && value % 100 <= 65)
      return 100.0 * (value % 100);
    return std::nullopt;  // "0", a wattage, a part number
  }
  return std::nullopt;
}

}  // namespace luxplan::photometry
