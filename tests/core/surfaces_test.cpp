// SPDX-License-Identifier: MIT
#include "luxplan/compliance/surfaces.h"

#include <gtest/gtest.h>

#include "luxplan/compliance/statistics.h"

namespace luxplan::compliance {
namespace {

// One 3 m × 2 m wall in the plane y = 0 facing +y, of room 0, and a ceiling face of another room.
Scene wallScene() {
  Scene scene;
  const auto m = scene.addMaterial({"paint", 0.5});
  const auto e = scene.addElement({"w", "test"});
  const auto a = scene.addVertex({0, 0, 0}), b = scene.addVertex({3, 0, 0}),
             c = scene.addVertex({3, 0, 2}), d = scene.addVertex({0, 0, 2});
  scene.addTriangle({a, c, b}, m, SurfaceRole::Wall, 0, e);
  scene.addTriangle({a, d, c}, m, SurfaceRole::Wall, 0, e);
  const auto p = scene.addVertex({0, 1, 2}), q = scene.addVertex({1, 1, 2}),
             r = scene.addVertex({1, 2, 2});
  scene.addTriangle({p, r, q}, m, SurfaceRole::Ceiling, 1, e);
  return scene;
}

TEST(SurfaceSamples, CoverTheFacesOfTheRoomWithEqualPieces) {
  const Scene scene = wallScene();
  const auto samples = surfaceSamples(scene, 0, SurfaceRole::Wall, 0.5, 1e-3);
  // Longest edge sqrt(13) = 3.61 m -> 8 cuts -> 64 pieces per triangle.
  ASSERT_EQ(samples.size(), 2u * 64u);
  double area = 0;
  for (const auto& s : samples) {
    area += s.area;
    EXPECT_NEAR(s.position.y(), 1e-3, 1e-12);  // lifted along the normal, into the room
    EXPECT_NEAR(s.normal.y(), 1, 1e-12);
    EXPECT_GT(s.position.x(), 0);
    EXPECT_LT(s.position.x(), 3);
    EXPECT_GT(s.position.z(), 0);
    EXPECT_LT(s.position.z(), 2);
  }
  EXPECT_NEAR(area, 6.0, 1e-12);
  // The centroids of equal pieces integrate a linear function exactly: the mean height is 1 m.
  double meanZ = 0;
  for (const auto& s : samples) meanZ += s.position.z() * s.area / 6.0;
  EXPECT_NEAR(meanZ, 1.0, 1e-12);
  EXPECT_TRUE(surfaceSamples(scene, 0, SurfaceRole::Ceiling, 0.5).empty());
  EXPECT_EQ(surfaceSamples(scene, 1, SurfaceRole::Ceiling, 0.5).size(),
            9u);  // edge 1.41 m -> 3 cuts
}

TEST(SurfaceStatistics, AreaWeightedWithTheMaintenanceFactor) {
  const std::vector<SurfaceSample> samples = {{Vec3::Zero(), Vec3::UnitZ(), 1.0},
                                              {Vec3::Zero(), Vec3::UnitZ(), 3.0}};
  const std::vector<double> e = {100, 200};
  const SurfaceResult r = surfaceStatistics(samples, e, 0.8);
  EXPECT_TRUE(r.computed);
  EXPECT_DOUBLE_EQ(r.areaM2, 4);
  EXPECT_DOUBLE_EQ(r.average, 0.8 * (100 * 1 + 200 * 3) / 4.0);
  EXPECT_DOUBLE_EQ(r.minimum, 80);
  EXPECT_DOUBLE_EQ(r.maximum, 160);
  EXPECT_DOUBLE_EQ(r.uniformity, 80 / r.average);
  EXPECT_FALSE(surfaceStatistics({}, {}, 0.8).computed);
}

TEST(SurfaceStatistics, WallsAndCeilingJoinTheVerdictWithThe2021Edition) {
  RoomResult room;
  room.passWorkPlane = room.pass = true;
  room.targetWallIlluminance = 75;
  room.targetCeilingIlluminance = 50;
  room.targetWallCeilingUniformity = 0.1;
  SurfaceResult walls, ceiling;
  walls.computed = ceiling.computed = true;
  walls.average = 60, walls.uniformity = 0.5;  // too dark
  ceiling.average = 80, ceiling.uniformity = 0.5;
  Settings settings;
  applySurfaceResults(room, walls, ceiling, settings);
  EXPECT_TRUE(room.wallsChecked);
  EXPECT_FALSE(room.passWalls);
  EXPECT_TRUE(room.passCeiling);
  EXPECT_FALSE(room.pass);
  settings.gridRule = GridRule::En12464_2011;  // the 2011 check is the work plane alone here
  applySurfaceResults(room, walls, ceiling, settings);
  EXPECT_FALSE(room.wallsChecked);
  EXPECT_TRUE(room.pass);
}

}  // namespace
}  // namespace luxplan::compliance
