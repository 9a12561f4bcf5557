// SPDX-License-Identifier: MIT
// Candidate luminaire cells and the ray caster's proximity query, against counts done by hand.
#include "luxplan/transport/candidates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <tuple>

#include "luxplan/core/error.h"
#include "luxplan/io/project.h"
#include "scene_builders.h"

namespace luxplan::transport {
namespace {

using luxplan::testing::addQuad;
using luxplan::testing::boxRoom;

// The six faces of the box [lo, hi], normals inwards (a room) or outwards (a closed object).
void addBoxFaces(Scene& scene, const Vec3& lo, const Vec3& hi, bool outward, SurfaceRole bottom,
                 SurfaceRole top, SurfaceRole sides) {
  auto quad = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, SurfaceRole role) {
    if (outward)
      addQuad(scene, a, d, c, b, role);
    else
      addQuad(scene, a, b, c, d, role);
  };
  const double x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
  quad({x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}, bottom);
  quad({x0, y0, z1}, {x0, y1, z1}, {x1, y1, z1}, {x1, y0, z1}, top);
  quad({x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}, sides);
  quad({x1, y0, z0}, {x1, y0, z1}, {x1, y1, z1}, {x1, y1, z0}, sides);
  quad({x0, y0, z0}, {x0, y0, z1}, {x1, y0, z1}, {x1, y0, z0}, sides);
  quad({x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}, sides);
}

// The Room entry for the box [lo, hi].
Room boxRoomEntry(const std::string& name, const Vec3& lo, const Vec3& hi) {
  Room room;
  room.name = name;
  room.footprint = {{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}};
  room.floorZ = lo.z();
  room.height = hi.z() - lo.z();
  return room;
}

// boxRoom(4, 3, 2.6) with its room declared.
Scene officeBox() {
  Scene scene = boxRoom(4, 3, 2.6);
  scene.rooms.push_back(boxRoomEntry("Office", {0, 0, 0}, {4, 3, 2.6}));
  return scene;
}

CandidateSettings settingsFor(const std::string& mode, double spacing, double clearance) {
  CandidateSettings s;
  parseMountMode(mode, s);
  s.spacing = spacing;
  s.clearance = clearance;
  return s;
}

CandidateSet candidatesOf(const Scene& scene, const CandidateSettings& settings) {
  const RayCaster caster(scene);
  return makeCandidates(scene, caster, settings, Progress::none());
}

// Least distance from p to the faces of the box [lo, hi] when p is inside it.
double distanceToBoxWalls(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return std::min((p - lo).minCoeff(), (hi - p).minCoeff());
}

// Distance from p to the solid box [lo, hi] (0 inside).
double distanceToSolidBox(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
}

// Every structural promise of a CandidateSet for `scene`.
void expectWellFormed(const Scene& scene, const CandidateSet& set) {
  ASSERT_EQ(set.room.size(), set.size());
  ASSERT_EQ(set.roomStart.size(), scene.rooms.size() + 1);
  EXPECT_EQ(set.roomStart.front(), 0u);
  EXPECT_EQ(set.roomStart.back(), set.size());
  EXPECT_TRUE(std::is_sorted(set.roomStart.begin(), set.roomStart.end()));
  for (std::size_t r = 0; r < scene.rooms.size(); ++r)
    for (std::size_t n = set.roomStart[r]; n < set.roomStart[r + 1]; ++n) {
      ASSERT_EQ(set.room[n], static_cast<std::int32_t>(r));
      const Room& room = scene.rooms[r];
      const Vec3& p = set.positions[n];
      EXPECT_TRUE(contains(room.footprint, p.head<2>())) << room.name << " " << p.transpose();
      EXPECT_GT(p.z(), room.floorZ);
      EXPECT_LT(p.z(), room.floorZ + room.height);
    }
  // Sorted by room, then z, y, x, with no position twice.
  for (std::size_t n = 1; n < set.size(); ++n) {
    const Vec3 &a = set.positions[n - 1], &b = set.positions[n];
    EXPECT_LT(std::make_tuple(set.room[n - 1], a.z(), a.y(), a.x()),
              std::make_tuple(set.room[n], b.z(), b.y(), b.x()));
  }
}

// --- RayCaster::surfaceWithin -----------------------------------------------------------------

// True at 1 µm beyond the exact distance, false at 1 µm short of it.
void expectDistance(const RayCaster& caster, const Vec3& p, double distance) {
  EXPECT_TRUE(caster.surfaceWithin(p, distance + 1e-6)) << p.transpose() << " at " << distance;
  EXPECT_FALSE(caster.surfaceWithin(p, distance - 1e-6)) << p.transpose() << " at " << distance;
}

TEST(CandidateSurfaceWithin, MatchesClosedFormDistancesToAQuad) {
  // The unit square in z = 0, as two triangles split along the diagonal (0,0)–(1,1).
  Scene scene;
  addQuad(scene, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, SurfaceRole::Floor);
  const RayCaster caster(scene);
  expectDistance(caster, {0.3, 0.6, 0.2}, 0.2);         // above the face
  expectDistance(caster, {0.5, 0.5, 0.1}, 0.1);         // above the shared diagonal
  expectDistance(caster, {0.5, 0.2, -0.25}, 0.25);      // below: both sides count
  expectDistance(caster, {1.3, 0.5, 0.4}, 0.5);         // beyond an edge: √(0.3² + 0.4²)
  expectDistance(caster, {-0.2, -0.1, 0.2}, 0.3);       // beyond a corner: √(0.04 + 0.01 + 0.04)
  expectDistance(caster, {0.5, 1.0 + 0.7, 0}, 0.7);     // in the plane, off an edge
  EXPECT_TRUE(caster.surfaceWithin({0.4, 0.4, 0}, 0));  // on the surface, radius 0
  EXPECT_FALSE(caster.surfaceWithin({0.4, 0.4, 1e-4}, 0));
}

TEST(CandidateSurfaceWithin, FindsEveryVoronoiRegionOfATriangle) {
  // (0,0,0), (2,0,0), (0,2,0): a point near each vertex, each edge and the face.
  Scene scene;
  const std::uint32_t m = scene.materialIndex("grey", 0.5);
  const std::uint32_t e = scene.addElement({"triangle", "test"});
  scene.addTriangle(
      {scene.addVertex({0, 0, 0}), scene.addVertex({2, 0, 0}), scene.addVertex({0, 2, 0})}, m,
      SurfaceRole::Other, -1, e);
  const RayCaster caster(scene);
  expectDistance(caster, {-1, -1, 1}, std::sqrt(3.0));       // vertex a
  expectDistance(caster, {3, -1, 0.5}, 1.5);                 // vertex b: √(1 + 1 + 0.25)
  expectDistance(caster, {-1, 3, 0}, std::sqrt(2.0));        // vertex c
  expectDistance(caster, {1, -1, 0}, 1.0);                   // edge ab
  expectDistance(caster, {-0.5, 1, 0}, 0.5);                 // edge ca
  expectDistance(caster, {1.5, 1.5, 0.3}, std::sqrt(0.59));  // edge bc, nearest (1, 1, 0)
  expectDistance(caster, {0.5, 0.5, -0.4}, 0.4);             // face
}

TEST(CandidateSurfaceWithin, IsExactAtBuildingCoordinates) {
  // Embree holds float vertices: float(124.4) is 1.5 µm off, yet the answer must flip within
  // 1 µm of the true distance.
  Scene scene;
  const Vec3 o(123.4, 87.6, 8.7);
  addQuad(scene, o, o + Vec3(1, 0, 0), o + Vec3(1, 1, 0), o + Vec3(0, 1, 0), SurfaceRole::Ceiling);
  const RayCaster caster(scene);
  expectDistance(caster, o + Vec3(0.5, 0.5, -0.1), 0.1);
  expectDistance(caster, o + Vec3(1.1, 0.5, 0), 0.1);  // beside the edge at x = 124.4
}

TEST(CandidateSurfaceWithin, EmptySceneHasNoSurface) {
  const Scene scene;
  const RayCaster caster(scene);
  EXPECT_FALSE(caster.surfaceWithin({0, 0, 0}, 1e6));
}

// --- makeCandidates -----------------------------------------------------------------------------

TEST(CandidateGrid, FreeModeInABoxRoomKeepsTheCellCentresCountedByHand) {
  const Scene scene = officeBox();
  // Centres at 0.25, 0.75, ...: 8 along x in [0, 4], 6 along y in [0, 3], 5 along z below
  // 2.6 (0.25 … 2.25; 2.75 is above the ceiling). A 0.1 m clearance rejects none of them: the
  // nearest surfaces are 0.25 m away. 8 × 6 × 5 = 240.
  const CandidateSet set = candidatesOf(scene, settingsFor("free", 0.5, 0.1));
  expectWellFormed(scene, set);
  EXPECT_EQ(set.size(), 240u);
  EXPECT_EQ(set.cellsVisited, 240u);
  EXPECT_DOUBLE_EQ(set.spacing, 0.5);
  for (const Vec3& p : set.positions) EXPECT_GE(distanceToBoxWalls(p, {0, 0, 0}, {4, 3, 2.6}), 0.1);

  // A 0.3 m clearance drops the outer centres at 0.25 m from a wall or the floor (not the top
  // layer, 0.35 m below the ceiling): 6 × 4 × 4 = 96.
  const CandidateSet clear = candidatesOf(scene, settingsFor("free", 0.5, 0.3));
  expectWellFormed(scene, clear);
  EXPECT_EQ(clear.size(), 96u);
  for (const Vec3& p : clear.positions)
    EXPECT_GE(distanceToBoxWalls(p, {0, 0, 0}, {4, 3, 2.6}), 0.3);
}

TEST(CandidateGrid, ResolutionSetsTheSpacingFromTheLongestSide) {
  const Scene scene = officeBox();
  CandidateSettings s = settingsFor("free", 0, 0.1);
  s.resolution = 8;  // 4 m / 8 = 0.5 m
  const CandidateSet fromResolution = candidatesOf(scene, s);
  const CandidateSet fromSpacing = candidatesOf(scene, settingsFor("free", 0.5, 0.1));
  EXPECT_DOUBLE_EQ(fromResolution.spacing, 0.5);
  EXPECT_EQ(fromResolution.positions, fromSpacing.positions);
}

TEST(CandidateGrid, CeilingModeFollowsASlopedRoofAndStaysUnderIt) {
  // A 4 × 3 m room under a lean-to roof from 2.0 m (y = 0) to 3.0 m (y = 3); the room's prism
  // goes to 3.0 m. Every candidate sits 0.1 m from the roof along its normal, none above it.
  Scene scene;
  addQuad(scene, {0, 0, 0}, {4, 0, 0}, {4, 3, 0}, {0, 3, 0}, SurfaceRole::Floor);
  addQuad(scene, {0, 0, 2}, {0, 3, 3}, {4, 3, 3}, {4, 0, 2}, SurfaceRole::Ceiling);  // faces down
  addQuad(scene, {0, 0, 0}, {0, 0, 2}, {4, 0, 2}, {4, 0, 0}, SurfaceRole::Wall);
  addQuad(scene, {0, 3, 0}, {4, 3, 0}, {4, 3, 3}, {0, 3, 3}, SurfaceRole::Wall);
  addQuad(scene, {0, 0, 0}, {0, 3, 0}, {0, 3, 3}, {0, 0, 2}, SurfaceRole::Wall);
  addQuad(scene, {4, 0, 0}, {4, 0, 2}, {4, 3, 3}, {4, 3, 0}, SurfaceRole::Wall);
  scene.rooms.push_back(boxRoomEntry("Attic", {0, 0, 0}, {4, 3, 3}));
  const CandidateSet set = candidatesOf(scene, settingsFor("ceiling", 0.5, 0.1));
  ASSERT_GT(set.size(), 20u);
  const Vec3 up = Vec3(0, -1, 3).normalized();  // the roof plane z = 2 + y / 3, its upper side
  for (const Vec3& p : set.positions) {
    EXPECT_NEAR(-(p - Vec3(0, 0, 2)).dot(up), 0.1, 2e-5)
        << p.transpose();  // under it, along its normal
    EXPECT_LT(p.z(), 2 + p.y() / 3) << p.transpose();
  }
}

TEST(CandidateGrid, ResultIsDeterministic) {
  const Scene scene = officeBox();
  const CandidateSettings s = settingsFor("free", 0.1, 0.1);
  const CandidateSet a = candidatesOf(scene, s), b = candidatesOf(scene, s);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.room, b.room);
}

TEST(CandidateGrid, CeilingModeIsOneLayerBelowTheCeiling) {
  const Scene scene = officeBox();
  // Default offset 0.1 m = default clearance: the ceiling at exactly the clearance does not
  // reject the layer at z = 2.5; 8 × 6 centres.
  const CandidateSet set = candidatesOf(scene, settingsFor("ceiling", 0.5, 0.1));
  expectWellFormed(scene, set);
  EXPECT_EQ(set.size(), 48u);
  EXPECT_EQ(set.cellsVisited, 48u);
  for (const Vec3& p : set.positions) EXPECT_DOUBLE_EQ(p.z(), 2.5);

  // 0.3 m offset and clearance: z = 2.3, the centres 0.25 m from a wall go; 6 × 4.
  CandidateSettings deeper = settingsFor("ceiling", 0.5, 0.3);
  deeper.ceilingOffset = 0.3;
  const CandidateSet low = candidatesOf(scene, deeper);
  EXPECT_EQ(low.size(), 24u);
  for (const Vec3& p : low.positions) EXPECT_DOUBLE_EQ(p.z(), 2.3);
}

TEST(CandidateGrid, PendantModeIsOneLayerAboveTheFloor) {
  const Scene scene = officeBox();
  const CandidateSet set = candidatesOf(scene, settingsFor("pendant:2.0", 0.5, 0.1));
  expectWellFormed(scene, set);
  EXPECT_EQ(set.size(), 48u);
  for (const Vec3& p : set.positions) EXPECT_DOUBLE_EQ(p.z(), 2.0);

  // 2.55 m is above the ceiling (2.6 m) minus the clearance: the room has no candidates.
  const CandidateSet tooHigh = candidatesOf(scene, settingsFor("pendant:2.55", 0.5, 0.1));
  expectWellFormed(scene, tooHigh);
  EXPECT_EQ(tooHigh.size(), 0u);
  EXPECT_EQ(tooHigh.cellsVisited, 0u);
}

TEST(CandidateGrid, FurnitureExcludesTheCellsInsideAndNearIt) {
  // A closed cupboard [1, 2] × [1, 2] × [0, 1.1] on the floor of the office.
  Scene scene = officeBox();
  const Vec3 lo(1, 1, 0), hi(2, 2, 1.1);
  addBoxFaces(scene, lo, hi, true, SurfaceRole::Furniture, SurfaceRole::Furniture,
              SurfaceRole::Furniture);

  // Clearance 0.1: the 2 × 2 × 2 centres inside are 0.25 m from every face, so only the
  // inside-furniture test removes them; those above the top (0.15 m) stay. 240 − 8 = 232.
  const CandidateSet set = candidatesOf(scene, settingsFor("free", 0.5, 0.1));
  expectWellFormed(scene, set);
  EXPECT_EQ(set.size(), 232u);
  for (const Vec3& p : set.positions) EXPECT_GT(distanceToSolidBox(p, lo, hi), 0.1);

  // Clearance 0.2 also removes the 2 × 2 centres at z = 1.25, 0.15 m above the top; the
  // diagonal neighbours are √(0.25² + 0.15²) = 0.29 m away. 240 − 12 = 228.
  const CandidateSet clear = candidatesOf(scene, settingsFor("free", 0.5, 0.2));
  EXPECT_EQ(clear.size(), 228u);
  for (const Vec3& p : clear.positions) EXPECT_GE(distanceToSolidBox(p, lo, hi), 0.2);
}

TEST(CandidateGrid, TwoRoomsGetTheirOwnCandidates) {
  // East [4.5, 7.5] × [0, 3] × [0, 3] comes first in scene order, West [0, 4] × [0, 3] × [0, 2.6]
  // second, so the order is by room, not by x.
  Scene scene;
  const Vec3 eastLo(4.5, 0, 0), eastHi(7.5, 3, 3), westLo(0, 0, 0), westHi(4, 3, 2.6);
  addBoxFaces(scene, eastLo, eastHi, false, SurfaceRole::Floor, SurfaceRole::Ceiling,
              SurfaceRole::Wall);
  addBoxFaces(scene, westLo, westHi, false, SurfaceRole::Floor, SurfaceRole::Ceiling,
              SurfaceRole::Wall);
  scene.rooms.push_back(boxRoomEntry("East", eastLo, eastHi));
  scene.rooms.push_back(boxRoomEntry("West", westLo, westHi));

  // Free: East has 6 centres along x (4.75 … 7.25), 6 along y, 6 along z (0.25 … 2.75):
  // 216; West 8 × 6 × 5 = 240.
  const CandidateSet freeSet = candidatesOf(scene, settingsFor("free", 0.5, 0.1));
  expectWellFormed(scene, freeSet);
  EXPECT_EQ(freeSet.roomStart, (std::vector<std::size_t>{0, 216, 456}));

  // Ceiling: East at z = 2.9 (6 × 6), West at z = 2.5 (8 × 6).
  const CandidateSet ceiling = candidatesOf(scene, settingsFor("ceiling", 0.5, 0.1));
  expectWellFormed(scene, ceiling);
  EXPECT_EQ(ceiling.roomStart, (std::vector<std::size_t>{0, 36, 84}));
  EXPECT_DOUBLE_EQ(ceiling.positions[ceiling.roomStart[0]].z(), 2.9);
  EXPECT_DOUBLE_EQ(ceiling.positions[ceiling.roomStart[1]].z(), 2.5);
}

TEST(CandidateGrid, OverlappingRoomsDoNotShareACell) {
  // The same volume declared twice: the first room in scene order owns every cell.
  Scene scene = officeBox();
  scene.rooms.push_back(boxRoomEntry("Office again", {0, 0, 0}, {4, 3, 2.6}));
  const CandidateSet set = candidatesOf(scene, settingsFor("free", 0.5, 0.1));
  expectWellFormed(scene, set);
  EXPECT_EQ(set.roomStart, (std::vector<std::size_t>{0, 240, 240}));
}

// --- parsing and settings -----------------------------------------------------------------------

TEST(CandidateMountMode, ParsesTheThreeFormsAndWritesThemBack) {
  CandidateSettings s;
  s.ceilingOffset = 0.25;
  parseMountMode("free", s);
  EXPECT_EQ(s.mode, MountMode::Free);
  EXPECT_EQ(toString(s), "free");
  parseMountMode("ceiling", s);
  EXPECT_EQ(s.mode, MountMode::Ceiling);
  EXPECT_EQ(s.ceilingOffset, 0.25);  // the mode alone; the offset is a setting of its own
  EXPECT_EQ(toString(s), "ceiling");
  parseMountMode("pendant:2.2", s);
  EXPECT_EQ(s.mode, MountMode::Pendant);
  EXPECT_EQ(s.pendantHeight, 2.2);
  EXPECT_EQ(toString(s), "pendant:2.2");
  parseMountMode("pendant:1.875", s);
  EXPECT_EQ(s.pendantHeight, 1.875);
  CandidateSettings back;
  parseMountMode(toString(s), back);
  EXPECT_EQ(back.mode, MountMode::Pendant);
  EXPECT_EQ(back.pendantHeight, 1.875);
}

TEST(CandidateMountMode, RejectsOtherTextNamingIt) {
  for (const std::string text :
       {"", "Free", "CEILING", "hanging", "pendant", "pendant:", "pendant:abc", "pendant:-1",
        "pendant:0", "pendant:inf", "pendant:nan", "pendant:2.0m", "pendant: 2", "free "}) {
    CandidateSettings s;
    s.mode = MountMode::Free;
    try {
      parseMountMode(text, s);
      ADD_FAILURE() << "accepted \"" << text << "\"";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("\"" + text + "\""), std::string::npos) << what;
      EXPECT_NE(what.find("pendant:<height in m>"), std::string::npos) << what;
    }
    EXPECT_EQ(s.mode, MountMode::Free) << "changed by \"" << text << "\"";
  }
}

// The message of the luxplan::Error that makeCandidates throws for `settings` ("" when none).
std::string settingsError(const Scene& scene, const CandidateSettings& settings) {
  try {
    candidatesOf(scene, settings);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CandidateSettingsCheck, RejectsNonPositiveLengthsAndCounts) {
  const Scene scene = officeBox();
  EXPECT_NE(settingsError(scene, settingsFor("free", -0.5, 0.1)).find("spacing -0.5 m"),
            std::string::npos);
  EXPECT_NE(settingsError(scene, settingsFor("free", 0.5, 0)).find("clearance 0 m"),
            std::string::npos);
  EXPECT_NE(settingsError(scene, settingsFor("free", 0.5, -1)).find("clearance -1 m"),
            std::string::npos);
  CandidateSettings noCells = settingsFor("free", 0, 0.1);
  noCells.resolution = 0;
  EXPECT_NE(settingsError(scene, noCells).find("resolution 0"), std::string::npos);
  // A ceiling offset or pendant height below the clearance would leave no candidate anywhere.
  CandidateSettings offset = settingsFor("ceiling", 0.5, 0.2);
  offset.ceilingOffset = 0.1;
  EXPECT_NE(
      settingsError(scene, offset).find("ceiling offset 0.1 m is less than the clearance 0.2 m"),
      std::string::npos);
  EXPECT_NE(
      settingsError(scene, settingsFor("pendant:0.05", 0.5, 0.1)).find("pendant height 0.05 m"),
      std::string::npos);
}

TEST(CandidateSettingsCheck, RefusesMoreThanTenMillionCells) {
  const Scene scene = officeBox();
  // 1 cm cells: 400 × 300 × 260 = 31.2 million.
  const std::string message = settingsError(scene, settingsFor("free", 0.01, 0.1));
  EXPECT_NE(message.find("31200000 cells"), std::string::npos) << message;
  EXPECT_NE(message.find("coarser spacing"), std::string::npos) << message;
  // One layer of the same cells is 120 000: allowed.
  EXPECT_EQ(settingsError(scene, settingsFor("ceiling", 0.01, 0.1)), "");
  // A spacing so small that the count overflows any integer is refused as well.
  EXPECT_NE(settingsError(scene, settingsFor("free", 1e-300, 0.1)).find("10 million"),
            std::string::npos);
}

// --- progress -----------------------------------------------------------------------------------

TEST(CandidateProgress, ReportsUpToOneAndCancels) {
  const Scene scene = officeBox();
  const RayCaster caster(scene);
  const CandidateSettings fine = settingsFor("free", 0.05, 0.1);  // 80 × 60 × 52 cells

  std::mutex mutex;  // the sink is called from worker threads
  double highest = 0;
  Progress progress([&](std::string_view stage, double fraction) {
    const std::lock_guard lock(mutex);
    if (stage == "candidate cells") highest = std::max(highest, fraction);
  });
  makeCandidates(scene, caster, fine, progress);
  EXPECT_DOUBLE_EQ(highest, 1.0);

  Progress cancelledBefore;
  cancelledBefore.cancel();
  EXPECT_THROW(makeCandidates(scene, caster, fine, cancelledBefore), Cancelled);

  // Cancelled from the sink at the first report past 0: the blocks not yet started (about 240
  // blocks of 1024 cells) stop at their check and report nothing.
  Progress* self = nullptr;
  std::atomic<int> reports{0};
  Progress midway([&](std::string_view, double fraction) {
    ++reports;
    if (fraction > 0) self->cancel();
  });
  self = &midway;
  EXPECT_THROW(makeCandidates(scene, caster, fine, midway), Cancelled);
  EXPECT_LT(reports.load(), 50);
}

// --- the sample apartment -----------------------------------------------------------------------

TEST(CandidateApartment, EveryRoomGetsCandidatesInsideIt) {
  Diagnostics diagnostics;
  const io::Project project = io::loadProject(
      std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data/apartment/apartment.luxplan.json", {},
      diagnostics);
  const Scene& scene = project.scene;
  ASSERT_FALSE(scene.rooms.empty());
  const RayCaster caster(scene);
  for (const std::string mode : {"ceiling", "pendant:2.2", "free"}) {
    CandidateSettings s;  // resolution 64, clearance 0.1 m, offset 0.1 m
    parseMountMode(mode, s);
    const auto start = std::chrono::steady_clock::now();
    const CandidateSet set = makeCandidates(scene, caster, s, Progress::none());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    expectWellFormed(scene, set);
    std::cout << mode << ": " << set.size() << " candidates of " << set.cellsVisited
              << " cells, spacing " << set.spacing << " m, " << 1e3 * seconds << " ms; per room";
    for (std::size_t r = 0; r < scene.rooms.size(); ++r)
      std::cout << (r ? ", " : " ") << scene.rooms[r].name << " "
                << set.roomStart[r + 1] - set.roomStart[r];
    std::cout << "\n";
    // Every room of the sample is large enough for a luminaire at every height asked here.
    for (std::size_t r = 0; r < scene.rooms.size(); ++r)
      EXPECT_GT(set.roomStart[r + 1], set.roomStart[r]) << mode << ": " << scene.rooms[r].name;
  }
}

TEST(CandidateLattice, CornersAndWeightsOfACell) {
  // Room 0: a 3 × 2 layer at z = 2.5 on a 0.5 m grid starting at (1.25, 0.25), with one cell
  // missing and one candidate off the grid; room 1: two layers of 2 × 2 (a volume).
  CandidateSet cs;
  cs.spacing = 0.5;
  cs.roomStart.push_back(0);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      if (i == 2 && j == 1) continue;
      cs.positions.emplace_back(1.25 + 0.5 * i, 0.25 + 0.5 * j, 2.5);
      cs.room.push_back(0);
    }
  cs.positions.emplace_back(1.5, 0.5, 2.5);  // between cells: not on the grid
  cs.room.push_back(0);
  cs.roomStart.push_back(cs.size());
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        cs.positions.emplace_back(4.25 + 0.5 * i, 0.25 + 0.5 * j, 1.25 + 0.5 * k);
        cs.room.push_back(1);
      }
  cs.roomStart.push_back(cs.size());
  const CandidateLattice lattice(cs);
  std::vector<CandidateLattice::Corner> corners;
  auto weightOf = [&](std::size_t candidate) {
    double w = 0;
    for (const auto& c : corners)
      if (c.candidate == candidate) w += c.weight;
    return w;
  };
  // At a candidate: that candidate alone.
  ASSERT_TRUE(lattice.corners(cs.positions[1], 0, corners));
  ASSERT_EQ(corners.size(), 1u);
  EXPECT_EQ(corners[0].candidate, 1u);
  EXPECT_DOUBLE_EQ(corners[0].weight, 1.0);
  // Inside the first cell, bilinear: x a fifth of the way, y three quarters.
  ASSERT_TRUE(lattice.corners(Vec3(1.35, 0.625, 2.5), 0, corners));
  ASSERT_EQ(corners.size(), 4u);
  EXPECT_NEAR(weightOf(0), 0.8 * 0.25, 1e-12);
  EXPECT_NEAR(weightOf(1), 0.2 * 0.25, 1e-12);
  EXPECT_NEAR(weightOf(3), 0.8 * 0.75, 1e-12);
  EXPECT_NEAR(weightOf(4), 0.2 * 0.75, 1e-12);
  // On the edge between two candidates: those two.
  ASSERT_TRUE(lattice.corners(Vec3(1.5, 0.25, 2.5), 0, corners));
  EXPECT_EQ(corners.size(), 2u);
  EXPECT_NEAR(weightOf(0) + weightOf(1), 1.0, 1e-12);
  // The cell with the missing corner, a position beyond the grid, a room without the cell.
  EXPECT_FALSE(lattice.corners(Vec3(2.0, 0.5, 2.5), 0, corners));
  EXPECT_TRUE(corners.empty());
  EXPECT_FALSE(lattice.corners(Vec3(1.0, 0.5, 2.5), 0, corners));
  EXPECT_FALSE(lattice.corners(Vec3(1.35, 0.625, 2.5), 1, corners));
  EXPECT_FALSE(lattice.corners(Vec3(1.35, 0.625, 2.5), 2, corners));
  // Room 1's volume, trilinear: the eight weights are the products and sum to 1.
  ASSERT_TRUE(lattice.corners(Vec3(4.35, 0.5, 1.6), 1, corners));
  ASSERT_EQ(corners.size(), 8u);
  double sum = 0;
  for (const auto& c : corners) sum += c.weight;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  const std::size_t first = cs.roomStart[1];
  EXPECT_NEAR(weightOf(first + 0), 0.8 * 0.5 * 0.3, 1e-12);  // (0, 0, 0)
  EXPECT_NEAR(weightOf(first + 7), 0.2 * 0.5 * 0.7, 1e-12);  // (1, 1, 1)
  // Not a number: no cell.
  EXPECT_FALSE(lattice.corners(Vec3(std::nan(""), 0.5, 2.5), 0, corners));
}

}  // namespace
}  // namespace luxplan::transport
