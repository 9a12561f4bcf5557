// SPDX-License-Identifier: MIT
// What a failed LUXPLAN_CHECK prints before it ends the process with status 1 (core/check.h),
// for EXPECT_DEATH. The checks these tests expect to fail come before any parallel work, so
// gtest's default ("fast", fork only) death tests are safe with TBB's threads alive.
#pragma once

namespace luxplan::testing {

inline constexpr const char* kCheckFailed = "internal error: check failed at ";

}  // namespace luxplan::testing
