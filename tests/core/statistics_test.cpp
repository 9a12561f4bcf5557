// SPDX-License-Identifier: MIT
#include "luxplan/compliance/statistics.h"

#include <gtest/gtest.h>

namespace luxplan::compliance {
namespace {

TEST(Requirements, TableRowsOfTheStandard) {
  const auto office = findRequirement("office");
  ASSERT_TRUE(office);
  EXPECT_DOUBLE_EQ(office->maintainedIlluminance, 500);
  EXPECT_DOUBLE_EQ(office->uniformity, 0.60);
  EXPECT_TRUE(office->withinStandard);
  const auto corridor = findRequirement("corridor");
  ASSERT_TRUE(corridor);
  EXPECT_DOUBLE_EQ(corridor->maintainedIlluminance, 100);
  EXPECT_DOUBLE_EQ(corridor->uniformity, 0.40);
  const auto kitchen = findRequirement("residential.kitchen");
  ASSERT_TRUE(kitchen);
  EXPECT_FALSE(kitchen->withinStandard);
  for (const Requirement& r : requirementsTable()) EXPECT_FALSE(r.reference.empty()) << r.type;
}

TEST(Statistics, MaintainedValuesUniformityAndVerdict) {
  Scene scene;
  Room room;
  room.name = "Office";
  room.type = "office";
  room.footprint = {{0, 0}, {6, 0}, {6, 5}, {0, 5}};
  scene.rooms.push_back(room);
  CalcGrid grid;
  grid.room = 0;
  grid.points.assign(4, Vec3::Zero());
  Settings settings;
  settings.maintenanceFactor = 0.8;
  const std::vector<double> computed{700, 650, 600, 450};  // mean 600
  RoomResult r = evaluateRoom(scene, grid, computed, settings);
  EXPECT_DOUBLE_EQ(r.areaM2, 30);
  EXPECT_DOUBLE_EQ(r.average, 480);
  EXPECT_DOUBLE_EQ(r.minimum, 360);
  EXPECT_DOUBLE_EQ(r.maximum, 560);
  EXPECT_DOUBLE_EQ(r.uniformity, 0.75);
  EXPECT_FALSE(r.pass);  // 480 lx < 500 lx
  settings.maintenanceFactor = 1.0;
  r = evaluateRoom(scene, grid, computed, settings);
  EXPECT_TRUE(r.pass);  // 600 lx, U0 0.75
  scene.rooms[0].calculation.targetUniformity = 0.8;
  EXPECT_FALSE(evaluateRoom(scene, grid, computed, settings).pass);
}

TEST(Statistics, UnknownTypeFallsBack) {
  Room room;
  room.type = "ballroom";
  const RoomResult r = requirementFor(room);
  EXPECT_TRUE(r.requirementFromFallback);
  EXPECT_EQ(r.requirement.type, "unspecified");
}

}  // namespace
}  // namespace luxplan::compliance
