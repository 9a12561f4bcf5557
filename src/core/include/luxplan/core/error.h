// SPDX-License-Identifier: MIT
// Error channels of luxplan: LUXPLAN_CHECK for broken invariants, luxplan::Error for bad input.
#pragma once

#include <stdexcept>
#include <string>

namespace luxplan {

/// Bad input or I/O: carries the file and the place in it (line, or an entity such as
/// "#20909 IFCSPACE"), so the message a user sees names both.
class Error : public std::runtime_error {
 public:
  /// An error with no position inside the file.
  Error(std::string file, std::string message);
  /// An error at a 1-based line of the file.
  Error(std::string file, int line, std::string message);
  /// An error at a named place (JSON pointer, STEP entity, ...).
  Error(std::string file, std::string place, std::string message);

  const std::string& file() const { return m_file; }
  /// 1-based line, 0 when the error has no line.
  int line() const { return m_line; }
  const std::string& place() const { return m_place; }
  /// The message without file and place.
  const std::string& message() const { return m_message; }

 private:
  std::string m_file;
  int m_line = 0;
  std::string m_place;
  std::string m_message;
};

namespace detail {
[[noreturn]] void checkFailed(const char* expression, const char* file, int line);
}  // namespace detail

}  // namespace luxplan

/// Aborts with file:line when an invariant is broken. Never use it for user input.
#define LUXPLAN_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::luxplan::detail::checkFailed(#cond, __FILE__, __LINE__))
