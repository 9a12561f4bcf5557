// SPDX-License-Identifier: MIT
#include "luxplan/compliance/grid.h"

#include <gtest/gtest.h>

#include <cmath>

namespace luxplan::compliance {
namespace {

Scene sceneWithRoom(Polygon2 footprint, double floorZ = 0) {
  Scene scene;
  Room room;
  room.name = "R";
  room.footprint = std::move(footprint);
  room.floorZ = floorZ;
  room.height = 2.6;
  scene.rooms.push_back(room);
  return scene;
}

TEST(Grid, SpacingFromTheStandardsFormula) {
  // EN 12464-1 worked values: p = 0.2 · 5^log10(d), rounded to the millimetre.
  EXPECT_NEAR(gridSpacing(1), 0.200, 5e-4);
  EXPECT_NEAR(gridSpacing(5), 0.616, 5e-4);
  EXPECT_NEAR(gridSpacing(10), 1.000, 5e-4);
  EXPECT_NEAR(gridSpacing(50), 3.080, 5e-4);
  EXPECT_DOUBLE_EQ(gridSpacing(10000), 10.0);  // capped
}

TEST(Grid, PointCountsByEdition) {
  const double p = gridSpacing(5);
  EXPECT_EQ(gridPointCount(5, p, GridRule::En12464_2021), 8);  // 8.12 → 8
  EXPECT_EQ(gridPointCount(4, p, GridRule::En12464_2021), 6);  // 6.49 → 6
  EXPECT_EQ(gridPointCount(5, p, GridRule::En12464_2011), 9);  // rounded up
  EXPECT_EQ(gridPointCount(4, p, GridRule::En12464_2011), 7);
  EXPECT_EQ(gridPointCount(0.1, p, GridRule::En12464_2021), 1);
}

TEST(Grid, DimensionRule) {
  EXPECT_DOUBLE_EQ(gridDimension(5, 4), 5);
  EXPECT_DOUBLE_EQ(gridDimension(10, 4), 4);  // ratio ≥ 2: the shorter side
  EXPECT_DOUBLE_EQ(gridDimension(3, 8), 3);
}

TEST(Grid, FiveByFourAreaHasEightBySixPointsAtCellCentres) {
  // A 6 × 5 m room minus the 0.5 m border is the 5 × 4 m area of the standard's example.
  const Scene scene = sceneWithRoom({{0, 0}, {6, 0}, {6, 5}, {0, 5}}, 3.0);
  Diagnostics d;
  const CalcGrid grid = makeGrid(scene, 0, Settings{}, d);
  EXPECT_TRUE(d.warnings.empty());
  EXPECT_EQ(grid.countU, 8);
  EXPECT_EQ(grid.countV, 6);
  ASSERT_EQ(grid.points.size(), 48u);
  EXPECT_DOUBLE_EQ(grid.spacingU, 5.0 / 8);
  EXPECT_DOUBLE_EQ(grid.spacingV, 4.0 / 6);
  EXPECT_NEAR(grid.points.front().x(), 0.5 + 5.0 / 16, 1e-12);
  EXPECT_NEAR(grid.points.front().y(), 0.5 + 4.0 / 12, 1e-12);
  EXPECT_DOUBLE_EQ(grid.points.front().z(), 3.8);  // floor + 0.80 m
  double sx = 0, sy = 0;
  for (const Vec3& p : grid.points) sx += p.x(), sy += p.y();
  EXPECT_NEAR(sx / 48, 3.0, 1e-12);  // centred in the room
  EXPECT_NEAR(sy / 48, 2.5, 1e-12);
}

TEST(Grid, RoomOverridesAndEdition2011) {
  Scene scene = sceneWithRoom({{0, 0}, {6, 0}, {6, 5}, {0, 5}});
  scene.rooms[0].calculation.workPlaneHeight = 0.0;
  scene.rooms[0].calculation.borderZone = 0.0;
  Settings settings;
  settings.gridRule = GridRule::En12464_2011;
  Diagnostics d;
  const CalcGrid grid = makeGrid(scene, 0, settings, d);
  // d = 6 m: p = 0.2 · 5^log10(6) = 0.6999 m; 6/p = 8.57 → 9, 5/p = 7.14 → 8.
  EXPECT_NEAR(grid.maxSpacing, 0.2 * std::pow(5, std::log10(6.0)), 1e-12);
  EXPECT_EQ(grid.countU, 9);
  EXPECT_EQ(grid.countV, 8);
  EXPECT_DOUBLE_EQ(grid.workPlaneZ, 0.0);
}

TEST(Grid, ForcedSpacingFromProjectAndRoom) {
  Scene scene = sceneWithRoom({{0, 0}, {6, 0}, {6, 5}, {0, 5}});
  Settings settings;
  settings.gridSpacing = 0.5;
  Diagnostics d;
  CalcGrid grid = makeGrid(scene, 0, settings, d);
  EXPECT_EQ(grid.countU, 10);                    // 5 m / 0.5 m
  EXPECT_EQ(grid.countV, 8);                     // 4 m / 0.5 m
  scene.rooms[0].calculation.gridSpacing = 1.0;  // the room's own wins
  grid = makeGrid(scene, 0, settings, d);
  EXPECT_EQ(grid.countU, 5);
  EXPECT_EQ(grid.countV, 4);
}

TEST(Grid, LShapedRoomKeepsOnlyPointsInsideTheInwardOffset) {
  const Polygon2 l{{0, 0}, {8, 0}, {8, 3}, {3, 3}, {3, 7}, {0, 7}};
  const Scene scene = sceneWithRoom(l);
  Diagnostics d;
  const CalcGrid grid = makeGrid(scene, 0, Settings{}, d);
  ASSERT_FALSE(grid.points.empty());
  for (const Vec3& p : grid.points) {
    EXPECT_TRUE(contains(l, {p.x(), p.y()}));
    EXPECT_GE(distanceToBoundary(l, {p.x(), p.y()}), 0.5 - 1e-9);
  }
  // Fewer points than the bounding rectangle's grid: the notch is excluded.
  EXPECT_LT(grid.points.size(), static_cast<std::size_t>(grid.countU * grid.countV));
}

TEST(Grid, RotatedRoomGetsAlignedAxes) {
  const double c = std::cos(0.5), s = std::sin(0.5);
  Polygon2 rotated;
  for (const Vec2& p : Polygon2{{0, 0}, {6, 0}, {6, 5}, {0, 5}})
    rotated.emplace_back(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  const Scene scene = sceneWithRoom(rotated);
  Diagnostics d;
  const CalcGrid grid = makeGrid(scene, 0, Settings{}, d);
  EXPECT_EQ(grid.points.size(), 48u);  // the same 8 × 6 as the axis-aligned room
}

TEST(Grid, WorkPlaneAboveTheCeilingIsReported) {
  Scene scene = sceneWithRoom({{0, 0}, {6, 0}, {6, 5}, {0, 5}});
  scene.rooms[0].height = 0.55;  // a model box smaller than the 0.80 m work plane
  Diagnostics d;
  makeGrid(scene, 0, Settings{}, d);
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find("work plane"), std::string::npos);
}

TEST(Grid, SmallRoomGetsAReducedBorderAndAWarning) {
  const Scene scene = sceneWithRoom({{0, 0}, {1.2, 0}, {1.2, 1.5}, {0, 1.5}});
  Diagnostics d;
  const CalcGrid grid = makeGrid(scene, 0, Settings{}, d);
  EXPECT_DOUBLE_EQ(grid.borderZone, 0.3);
  EXPECT_EQ(d.warnings.size(), 1u);
  EXPECT_FALSE(grid.points.empty());
}

}  // namespace
}  // namespace luxplan::compliance
