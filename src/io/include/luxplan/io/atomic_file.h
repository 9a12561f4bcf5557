// SPDX-License-Identifier: MIT
// Output files written all-or-nothing: a temporary file beside the target, then a rename.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace luxplan::io {

/// A set of output files committed together: stage() writes each to a temporary file next to
/// its target; commit() renames them all into place. Files staged but not committed are removed
/// by the destructor, so an error midway leaves no partial output.
class AtomicOutputs {
 public:
  AtomicOutputs() = default;
  AtomicOutputs(const AtomicOutputs&) = delete;
  AtomicOutputs& operator=(const AtomicOutputs&) = delete;
  ~AtomicOutputs();

  /// Writes `content` to a temporary file beside `target`; throws luxplan::Error on I/O failure.
  void stage(const std::filesystem::path& target, const std::string& content);
  /// Renames every staged file onto its target.
  void commit();

 private:
  struct Staged {
    std::filesystem::path temporary;
    std::filesystem::path target;
  };
  std::vector<Staged> m_staged;
};

/// Writes one file atomically.
void writeFileAtomically(const std::filesystem::path& target, const std::string& content);

}  // namespace luxplan::io
