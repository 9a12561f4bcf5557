// SPDX-License-Identifier: MIT
// The error contract (core/error.h, core/check.h): what the user gave wrong is an Error naming
// the file, what the machine failed is an IoError, a bug is a failed check that says where.
#include "luxplan/core/error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>

#include "../check_failure.h"
#include "luxplan/core/text.h"

namespace luxplan {
namespace {

using luxplan::testing::kCheckFailed;
using ::testing::HasSubstr;

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                   (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Which of the two a failure is decides the exit code (2 or 4), so a test pins the type.
template <typename Thrown>
std::string messageOf(const std::filesystem::path& file) {
  try {
    readTextFile(file);
  } catch (const IoError& e) {
    if constexpr (std::is_same_v<Thrown, IoError>) return e.what();
    return std::string("IoError instead of Error: ") + e.what();
  } catch (const Error& e) {
    if constexpr (std::is_same_v<Thrown, Error>) return e.what();
    return std::string("Error instead of IoError: ") + e.what();
  }
  return "nothing thrown";
}

TEST(ErrorContract, AMissingFileOrADirectoryIsTheUsersError) {
  const auto dir = scratch("error-contract");
  EXPECT_EQ(messageOf<Error>(dir / "absent.ies"), (dir / "absent.ies").string() + ": no such file");
  EXPECT_EQ(messageOf<Error>(dir), dir.string() + ": is a directory, not a file");
  std::ofstream(dir / "present.txt") << "text";
  EXPECT_EQ(readTextFile(dir / "present.txt"), "text");
}

TEST(ErrorContract, AFileThatCannotBeOpenedIsAnIoErrorWithTheSystemsReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root opens a file without read permission";
  const auto dir = scratch("error-contract-io");
  const auto file = dir / "locked.ies";
  std::ofstream(file) << "IESNA:LM-63-2002";
  std::filesystem::permissions(file, std::filesystem::perms::none);
  EXPECT_EQ(messageOf<IoError>(file), file.string() + ": cannot open file: Permission denied");
  std::filesystem::permissions(file, std::filesystem::perms::owner_all);
}

TEST(ErrorContract, AFailedCheckNamesTheLineTheExpressionAndBothValues) {
  const int rooms = 3;
  const int names = 4;
  EXPECT_DEATH(LUXPLAN_CHECK_EQ(rooms, names),
               "internal error: check failed at .*error_test.cpp:[0-9]+: rooms == names \\(rooms = "
               "3, names = 4\\)");
  EXPECT_DEATH(LUXPLAN_CHECK_MSG(rooms > names, "more rooms than names"),
               std::string(kCheckFailed) + ".*rooms > names \\(more rooms than names\\)");
  EXPECT_EXIT(LUXPLAN_CHECK(rooms == names), ::testing::ExitedWithCode(1), kCheckFailed);
  LUXPLAN_CHECK_LT(rooms, names);
  LUXPLAN_CHECK_NE(rooms, names);
}

TEST(ErrorContract, ComparisonsEvaluateTheirOperandsOnce) {
  int evaluated = 0;
  LUXPLAN_CHECK_GE(++evaluated, 1);
  EXPECT_EQ(evaluated, 1);
#ifdef NDEBUG
  LUXPLAN_DCHECK_EQ(++evaluated, 100);  // compiled out: neither evaluated nor checked
  EXPECT_EQ(evaluated, 1);
#else
  LUXPLAN_DCHECK_EQ(++evaluated, 2);
  EXPECT_EQ(evaluated, 2);
#endif
}

}  // namespace
}  // namespace luxplan
