// SPDX-License-Identifier: MIT
#include "luxplan/photometry/formats.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <vector>

#include "luxplan/core/error.h"
#include "luxplan/core/text.h"

namespace luxplan::photometry {
namespace {

constexpr std::array<const char*, 1> kIesExtensions = {".ies"};
constexpr std::array<const char*, 1> kEulumdatExtensions = {".ldt"};

// The registry. A row per format.
const std::array<Format, 2> kFormats = {{
    {"IES LM-63", kIesExtensions, &readIes},
    {"EULUMDAT", kEulumdatExtensions, &readEulumdat},
}};

std::string upperCase(std::string text) {
  for (char& ch : text) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return text;
}

// "a", "a or b", "a, b or c".
template <typename Words>
std::string inWords(const Words& words) {
  std::string text;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) text += i + 1 == words.size() ? " or " : ", ";
    text += words[i];
  }
  return text;
}

}  // namespace

std::span<const Format> formats() { return kFormats; }

const Format* formatOf(const std::filesystem::path& file) {
  const std::string extension = toLower(file.extension().string());
  for (const Format& format : kFormats)
    if (std::find(format.extensions.begin(), format.extensions.end(), extension) !=
        format.extensions.end())
      return &format;
  return nullptr;
}

std::string extensionsInWords() {
  std::vector<std::string> extensions;
  for (const Format& format : kFormats)
    for (const char* extension : format.extensions) extensions.emplace_back(extension);
  return inWords(extensions);
}

std::string namesInWords() {
  std::vector<std::string> names;
  for (const Format& format : kFormats) names.emplace_back(format.name);
  return inWords(names);
}

std::string fileDialogFilter() {
  std::string patterns;
  for (const Format& format : kFormats)
    for (const char* extension : format.extensions) {
      if (!patterns.empty()) patterns += ' ';
      patterns.append("*").append(extension).append(" *").append(upperCase(extension));
    }
  return "Photometry (" + patterns + ")";
}

Photometry readFile(const std::filesystem::path& file) {
  if (const Format* format = formatOf(file)) return format->read(file);
  throw Error(file.string(), "unknown photometry file type '" + file.extension().string() +
                                 "' (expected " + extensionsInWords() + ")");
}

}  // namespace luxplan::photometry
