// SPDX-License-Identifier: MIT
#include "contours.h"

#include <gtest/gtest.h>

#include "report_fixture.h"

namespace luxplan::report::detail {
namespace {

TEST(Isoline, OfALinearFieldIsAStraightLineAtTheLevel) {
  const Report report = testing::sampleReport();
  const Grid& grid = report.rooms[0].grid;   // E = 400 + 50 x
  const auto segments = isoline(grid, 550);  // x = 3 m
  // One piece per square between the first and last rows of points: 5 squares across v.
  ASSERT_EQ(segments.size(), 5u);
  for (const ContourSegment& s : segments) {
    EXPECT_NEAR(s.a.x(), 3.0, 1e-12);
    EXPECT_NEAR(s.b.x(), 3.0, 1e-12);
  }
  EXPECT_TRUE(isoline(grid, 100).empty());  // below every point
}

TEST(Isoline, LeavesHolesWhereAPointIsMissing) {
  Report report = testing::sampleReport();
  Grid& grid = report.rooms[0].grid;
  // Drop the point (iu 5, iv 2): the two squares of the line x = 3 m that use it lose their piece.
  std::erase_if(grid.points, [](const GridPoint& p) { return p.iu == 5 && p.iv == 2; });
  EXPECT_EQ(isoline(grid, 550).size(), 3u);
}

TEST(Isoline, SaddleGivesTwoPieces) {
  Grid grid;
  grid.countU = grid.countV = 2;
  grid.points = {{0, 0, Vec3(0, 0, 0), 1},
                 {1, 0, Vec3(1, 0, 0), 0},
                 {1, 1, Vec3(1, 1, 0), 1},
                 {0, 1, Vec3(0, 1, 0), 0}};
  EXPECT_EQ(isoline(grid, 0.5).size(), 2u);
}

TEST(ContourLevels, RoundStepsStrictlyInside) {
  EXPECT_EQ(contourLevels(120, 980, 6), (std::vector<double>{200, 400, 600, 800}));
  EXPECT_EQ(contourLevels(0, 100, 4), (std::vector<double>{20, 40, 60, 80}));
  EXPECT_TRUE(contourLevels(5, 5, 6).empty());
  EXPECT_DOUBLE_EQ(roundUp(731), 1000);
  EXPECT_DOUBLE_EQ(roundUp(230), 250);
  EXPECT_DOUBLE_EQ(roundUp(500), 500);
}

}  // namespace
}  // namespace luxplan::report::detail
