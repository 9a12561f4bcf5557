// SPDX-License-Identifier: MIT
// Text helpers shared by the line-based readers (IES, EULUMDAT, OBJ).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace luxplan {

/// The whole file as bytes, without a leading UTF-8 byte-order mark; throws luxplan::Error
/// naming the file when it cannot be read.
std::string readTextFile(const std::filesystem::path& file);
/// Splits text into lines; CRLF, LF and a lone CR all end a line. A last line without a line
/// end is kept; the line ends are not.
std::vector<std::string> splitLines(std::string_view text);
/// `text` without leading and trailing white space.
std::string trim(std::string_view text);
/// `text` in ASCII lower case.
std::string toLower(std::string text);

}  // namespace luxplan
