// SPDX-License-Identifier: MIT
#include "luxplan/compliance/statistics.h"

#include <gtest/gtest.h>

#include <memory>
#include <optional>

#include "luxplan/photometry/photometry.h"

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

// A 6 × 5 m office (Em 500 lx, U0 0.60, Ra 80), 3 m high, and a grid of four points in it.
Scene officeScene() {
  Scene scene;
  Room room;
  room.name = "Office";
  room.type = "office";
  room.height = 3;
  room.footprint = {{0, 0}, {6, 0}, {6, 5}, {0, 5}};
  scene.rooms.push_back(room);
  return scene;
}
CalcGrid fourPoints() {
  CalcGrid grid;
  grid.room = 0;
  grid.points.assign(4, Vec3::Zero());
  return grid;
}

TEST(Statistics, MaintainedValuesUniformityAndVerdict) {
  Scene scene = officeScene();
  const CalcGrid grid = fourPoints();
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

// Ra: a luminaire below the minimum fails the room; one that gives no Ra makes the verdict
// "unknown", which is shown and does not pass silently, but does not fail the room either.
TEST(Statistics, ColourRenderingPassesFailsOrIsUnknown) {
  Scene scene = officeScene();  // Ra ≥ 80
  auto photometry =
      std::make_shared<const photometry::Photometry>(photometry::Photometry::isotropic(1000));
  auto luminaire = [&](double x, std::optional<double> ra) {
    Luminaire l;
    l.id = "L" + std::to_string(scene.luminaires.size());
    l.position = Vec3(x, 2.5, 3.02);  // a surface-mounted centre, 2 cm above the ceiling
    l.photometry = photometry;
    l.colourRenderingOverride = ra;
    scene.luminaires.push_back(l);
  };
  const CalcGrid grid = fourPoints();
  Settings settings;
  settings.maintenanceFactor = 1.0;
  const std::vector<double> computed{700, 650, 600, 450};  // passes Em and U0

  RoomResult r = evaluateRoom(scene, grid, computed, settings);
  EXPECT_EQ(r.colourRendering.verdict, Verdict::Unknown) << "a room with no luminaire of its own";
  luminaire(1, 90);
  luminaire(2, 82);
  r = evaluateRoom(scene, grid, computed, settings);
  EXPECT_EQ(r.colourRendering.luminaires, 2);
  EXPECT_DOUBLE_EQ(*r.colourRendering.lowest, 82);
  EXPECT_DOUBLE_EQ(*r.colourRendering.required, 80);
  EXPECT_EQ(r.colourRendering.verdict, Verdict::Pass);
  EXPECT_TRUE(r.pass);
  luminaire(3, std::nullopt);  // the isotropic photometry gives no Ra
  r = evaluateRoom(scene, grid, computed, settings);
  EXPECT_EQ(r.colourRendering.unknown, 1);
  EXPECT_EQ(r.colourRendering.verdict, Verdict::Unknown);
  EXPECT_STREQ(toString(r.colourRendering.verdict), "unknown");
  EXPECT_TRUE(r.pass);
  luminaire(4, 70);
  r = evaluateRoom(scene, grid, computed, settings);
  EXPECT_EQ(r.colourRendering.verdict, Verdict::Fail) << "a known failure outweighs an unknown";
  EXPECT_FALSE(r.pass);
  // The room's own minimum (target_Ra) replaces the row's, also when judged again.
  scene.rooms[0].calculation.targetColourRendering = 60;
  rejudgeRoom(r, scene.rooms[0], settings);
  EXPECT_DOUBLE_EQ(*r.colourRendering.required, 60);
  EXPECT_EQ(r.colourRendering.verdict, Verdict::Unknown);
  EXPECT_TRUE(r.pass);
  // A luminaire outside the room does not count.
  scene.luminaires.back().position.x() = 7;
  EXPECT_EQ(colourRenderingOf(scene, 0, 80.0).luminaires, 3);
}

// What a room fails, as the design's log and warnings name it; whether more light can mend it.
TEST(Statistics, FailuresNameEachRequirementWithItsValues) {
  Scene scene = officeScene();  // 500 lx, U0 0.6, Ra 80, UGR_L 19
  Settings settings;
  settings.maintenanceFactor = 0.8;
  RoomResult r =
      evaluateRoom(scene, fourPoints(), std::vector<double>{700, 650, 600, 450}, settings);
  EXPECT_EQ(failures(r), (std::vector<std::string>{"Em 480 of 500 lx"}));
  EXPECT_TRUE(failsOnLight(r));
  settings.maintenanceFactor = 1.0;
  r = evaluateRoom(scene, fourPoints(), std::vector<double>{700, 650, 600, 250},
                   settings);                                             // U0 0.45
  EXPECT_EQ(failures(r), (std::vector<std::string>{"U0 0.45 of 0.60"}));  // Em 550 lx passes
  r = evaluateRoom(scene, fourPoints(), std::vector<double>{700, 650, 600, 450}, settings);
  EXPECT_TRUE(failures(r).empty());
  EXPECT_FALSE(failsOnLight(r));
  r.colourRendering = {80.0, 70.0, 1, 0, Verdict::Fail};
  compliance::RoomGlare glare;
  glare.limit = 19;
  glare.maximum = 21.34;
  glare.verdict = Verdict::Fail;
  applyGlare(r, glare, {});
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(failures(r), (std::vector<std::string>{"Ra 70 under 80", "UGR 21.3 over 19"}));
  EXPECT_TRUE(failsOnLight(r)) << "more lights, each dimmer, lower the glare";
  r.glare.verdict = Verdict::Pass;
  EXPECT_FALSE(failsOnLight(r)) << "only another luminaire mends Ra";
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
