// SPDX-License-Identifier: MIT
// Helpers for tests that write small input files.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "luxplan/core/error.h"

// Whether AddressSanitizer instruments this build (GCC says so with a macro, clang with a feature).
#if defined(__SANITIZE_ADDRESS__)
#define LUXPLAN_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LUXPLAN_TEST_ASAN 1
#endif
#endif
#ifndef LUXPLAN_TEST_ASAN
#define LUXPLAN_TEST_ASAN 0
#endif

namespace luxplan::testing {

/// True under AddressSanitizer (the dev-asan preset): wall times there say nothing about the
/// program's, and memory comes from ASan's allocator instead of glibc's.
inline constexpr bool kAddressSanitizer = LUXPLAN_TEST_ASAN != 0;

/// The running test's own directory under the test temp dir, so tests run in parallel
/// (ctest -j) never share a file.
inline std::filesystem::path testDirectoryPath() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::filesystem::path(::testing::TempDir()) / "luxplan" /
         (std::string(info->test_suite_name()) + "." + info->name());
}

/// The running test's directory, emptied.
inline std::filesystem::path testDirectory() {
  const std::filesystem::path dir = testDirectoryPath();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to `name` in the running test's directory (kept between calls of one test).
inline std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = testDirectoryPath();
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

inline std::filesystem::path writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The luxplan::Error that `read` throws for `text` written to `name` in the test's directory;
/// a test failure (and an empty error) when it throws none.
template <typename Read>
luxplan::Error errorOf(Read&& read, const std::string& name, const std::string& text) {
  try {
    read(writeTemp(name, text));
  } catch (const luxplan::Error& error) {
    return error;
  }
  ADD_FAILURE() << name << ": no error";
  return luxplan::Error("", "");
}

/// `text` with the first occurrence of `from` replaced; fails the test when it is missing.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the file";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace luxplan::testing
