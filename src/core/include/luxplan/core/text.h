// SPDX-License-Identifier: MIT
// Text helpers shared by the text readers (IES, EULUMDAT, OBJ, STEP).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace luxplan {

/// An input file opened for reading (binary). Throws luxplan::Error when it does not exist or is
/// a directory (what the user named is wrong), luxplan::IoError with the system's reason when it
/// exists but cannot be opened (permission).
std::ifstream openInputFile(const std::filesystem::path& file);
/// The whole file as UTF-8 text (toUtf8()), without a leading UTF-8 byte-order mark; throws as
/// openInputFile, and IoError when reading fails.
std::string readTextFile(const std::filesystem::path& file);
/// Whether `text` is well-formed UTF-8 (no overlong forms, surrogates or code points above
/// U+10FFFF).
bool isValidUtf8(std::string_view text);
/// `bytes` as UTF-8: unchanged when they already are, else read as Windows-1252 (the code page of
/// most manufacturers' photometry files; ISO 8859-1 is the same in its printable range), the five
/// bytes that code page leaves undefined as U+FFFD.
std::string toUtf8(std::string bytes);
/// Appends code point `cp` in UTF-8; a surrogate or a value above U+10FFFF as U+FFFD.
void appendUtf8(std::string& out, std::uint32_t cp);
/// Splits text into lines; CRLF, LF and a lone CR all end a line. A last line without a line
/// end is kept; the line ends are not.
std::vector<std::string> splitLines(std::string_view text);
/// `text` without leading and trailing white space.
std::string trim(std::string_view text);
/// `text` in ASCII lower case.
std::string toLower(std::string text);

}  // namespace luxplan
