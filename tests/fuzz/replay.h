// SPDX-License-Identifier: MIT
// Replays a fuzz target's saved inputs (tests/fuzz/corpus/<target>/ and regressions/<target>/)
// through its entry function in an ordinary test.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.h"

namespace luxplan::fuzz {

/// The files of corpus/<target>/ and regressions/<target>/ (either may be missing), sorted.
inline std::vector<std::filesystem::path> savedInputs(const std::string& target) {
  const std::filesystem::path root = std::filesystem::path(LUXPLAN_SOURCE_DIR) / "tests" / "fuzz";
  std::vector<std::filesystem::path> files;
  for (const char* folder : {"corpus", "regressions"}) {
    const std::filesystem::path dir = root / folder / target;
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename().string().front() != '.')
        files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Feeds every saved input of `target` to `entry`, which must return normally: it catches
/// luxplan::Error itself, so an exception here, a crash or a sanitizer report is a defect.
inline void replaySavedInputs(const std::string& target, Entry entry) {
  const std::vector<std::filesystem::path> files = savedInputs(target);
  ASSERT_FALSE(files.empty()) << "no seed corpus in tests/fuzz/corpus/" << target;
  for (const std::filesystem::path& file : files) {
    SCOPED_TRACE(file.string());
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  }
}

}  // namespace luxplan::fuzz
