// SPDX-License-Identifier: MIT
// What luxplan reports to its user. Three channels, each with its exit code in the CLI:
//   luxplan::Error    bad input: the file and the place in it (exit 2); SettingError
//                     (setting.h) for a setting's value, which the CLI names by its flag
//   luxplan::IoError  the machine failed a read or a write: the file and the system's reason (exit
//   4) LUXPLAN_CHECK...  a bug in luxplan: check.h (exit 1)
// Numerical outcomes (did not converge, infeasible) are statuses in results, not exceptions.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace luxplan {

/// Bad input: carries the file and the place in it (line, or an entity such as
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

/// A read or a write the machine failed (permission denied, disk full, a file that vanished):
/// not the content's fault, and not luxplan's. Carries the file and the system's reason.
/// Derived from Error, so code that reports any user-facing failure catches both.
class IoError : public Error {
 public:
  IoError(std::string file, std::string message) : Error(std::move(file), std::move(message)) {}
};

}  // namespace luxplan

// Most files that report errors also check invariants.
#include "luxplan/core/check.h"
