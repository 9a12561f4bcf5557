// SPDX-License-Identifier: MIT
#include "luxplan/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace luxplan {
namespace {
std::string compose(const std::string& file, int line, const std::string& place,
                    const std::string& message) {
  // Built with append() only: GCC 12 warns falsely (-Wrestrict) on chained operator+ at -O3.
  std::string text = file;
  if (line > 0) text.append(":").append(std::to_string(line));
  if (!place.empty()) {
    if (!text.empty()) text.append(": ");
    text.append(place);
  }
  if (text.empty()) return message;
  text.append(": ").append(message);
  return text;
}
}  // namespace

Error::Error(std::string file, std::string message)
    : std::runtime_error(compose(file, 0, {}, message)),
      m_file(std::move(file)),
      m_message(std::move(message)) {}

Error::Error(std::string file, int line, std::string message)
    : std::runtime_error(compose(file, line, {}, message)),
      m_file(std::move(file)),
      m_line(line),
      m_message(std::move(message)) {}

Error::Error(std::string file, std::string place, std::string message)
    : std::runtime_error(compose(file, 0, place, message)),
      m_file(std::move(file)),
      m_place(std::move(place)),
      m_message(std::move(message)) {}

namespace detail {
void checkFailed(const char* expression, const char* file, int line, const std::string& detail) {
  std::fprintf(stderr, "luxplan: internal error: check failed at %s:%d: %s%s%s\n", file, line,
               expression, detail.empty() ? "" : " (",
               detail.empty() ? "" : (detail + ")").c_str());
  std::fflush(stderr);
  // No unwinding: destructors of broken state could crash or write. Exit status 1, as for any
  // internal error (src/cli/commands.h).
  std::_Exit(1);
}
}  // namespace detail
}  // namespace luxplan
