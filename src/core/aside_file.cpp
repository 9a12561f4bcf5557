// SPDX-License-Identifier: MIT
#include "luxplan/core/aside_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

#include "luxplan/core/error.h"
#include "luxplan/core/system_reason.h"

namespace luxplan {

bool AsideFile::create(const std::filesystem::path& directory, std::string& reason) {
  close();
  m_written = 0;
  m_directory = directory;
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  std::string name = (directory / "luxplan-aside-XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    const int code = errno;
    reason = "cannot create a file in " + directory.string() + ": " + systemReason(code);
    return false;
  }
  ::unlink(name.c_str());
  m_file.reset(::fdopen(fd, "w+b"));
  if (!m_file) {
    const int code = errno;
    reason = "cannot open a file in " + directory.string() + ": " + systemReason(code);
    ::close(fd);
    return false;
  }
  return true;
}

bool AsideFile::writeBytes(const void* data, std::size_t bytes, std::string& reason) {
  if (bytes == 0) return true;
  errno = 0;
  if (!m_file || std::fwrite(data, 1, bytes, m_file.get()) != bytes) {
    const int code = errno;
    reason = "cannot write " + std::to_string(bytes) + " bytes in " + m_directory.string() + ": " +
             systemReason(code, "short write");
    return false;
  }
  m_written += bytes;
  return true;
}

bool AsideFile::finishWriting(std::string& reason) {
  errno = 0;
  if (!m_file || std::fflush(m_file.get()) != 0) {
    const int code = errno;
    reason = "cannot write in " + m_directory.string() + ": " + systemReason(code, "not open");
    return false;
  }
  return true;
}

void AsideFile::rewind() {
  if (m_file) std::rewind(m_file.get());
}

void AsideFile::readBytes(void* data, std::size_t bytes) {
  if (bytes == 0) return;
  errno = 0;
  if (!m_file || std::fread(data, 1, bytes, m_file.get()) != bytes) {
    const int code = errno;
    throw IoError(m_directory.string(),
                  "cannot read back what was set aside in a temporary file: " +
                      systemReason(code, "the file is short"));
  }
}

}  // namespace luxplan
