// SPDX-License-Identifier: MIT
// The third-party files beside the repository (../shared/data, described in its SOURCES.md).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

/// Skips the running test when the files at LUXPLAN_SHARED_DATA_DIR are absent, as in a clone on
/// its own; CI lays them out beside the clone.
#define LUXPLAN_SKIP_WITHOUT_SHARED_DATA()               \
  if (!std::filesystem::exists(LUXPLAN_SHARED_DATA_DIR)) \
  GTEST_SKIP() << "no shared data at " LUXPLAN_SHARED_DATA_DIR
