// SPDX-License-Identifier: MIT
#include "luxplan/io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <system_error>

#include "luxplan/core/error.h"
#include "luxplan/core/system_reason.h"

namespace luxplan::io {

AtomicOutputs::~AtomicOutputs() {
  for (const Staged& s : m_staged) {
    std::error_code ignored;
    std::filesystem::remove(s.temporary, ignored);
  }
}

void AtomicOutputs::stage(const std::filesystem::path& target, const std::string& content) {
  const std::filesystem::path directory =
      target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  if (!std::filesystem::is_directory(directory))
    throw Error(target.string(),
                "cannot write: directory " + directory.string() + " does not exist");
  // A hidden name beside the target, unique per process and per staged file (built with
  // append(): GCC 12 warns falsely, -Wrestrict, on chained operator+ at -O3).
  std::string name = ".";
  name.append(target.filename().string()).append(".tmp").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(m_staged.size()));
  const std::filesystem::path temporary = directory / name;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      const int code = errno;  // before building the message can change it
      throw IoError(target.string(),
                    "cannot write file " + temporary.string() + ": " + systemReason(code));
    }
    m_staged.push_back({temporary, target});
    out << content;
    out.flush();
    if (!out) throw IoError(target.string(), "write failed (disk full?)");
  }
}

void AtomicOutputs::commit() {
  for (const Staged& s : m_staged) {
    std::error_code error;
    std::filesystem::rename(s.temporary, s.target, error);
    if (error)
      throw IoError(s.target.string(),
                    "cannot move the finished file into place: " + error.message());
  }
  m_staged.clear();
}

void writeFileAtomically(const std::filesystem::path& target, const std::string& content) {
  AtomicOutputs outputs;
  outputs.stage(target, content);
  outputs.commit();
}

}  // namespace luxplan::io
