// SPDX-License-Identifier: MIT
#include "luxplan/io/plan_reader.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <queue>
#include <set>

#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/io/json_file.h"
#include "test_files.h"

namespace luxplan::io {
namespace {

using nlohmann::json;

// Writes `name` into a directory of the running test's own (emptied when the test starts).
std::filesystem::path writeFile(const std::string& name, const std::string& text) {
  static std::string test;
  static std::filesystem::path directory;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (const std::string current = std::string(info->test_suite_name()) + "." + info->name();
      current != test) {
    test = current;
    directory = luxplan::testing::testDirectory();
  }
  return luxplan::testing::writeFile(directory / name, text);
}

std::filesystem::path writePlan(const std::string& name, const json& plan) {
  return writeFile(name, plan.dump(2));
}

json room(const std::string& name, double x0, double y0, double x1, double y1) {
  return {
      {"name", name}, {"type", "office"}, {"polygon", {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}};
}

// A plan of one storey holding the given rooms (4 × 3 m, 2.6 m high when none are given).
json plan(json rooms = json::array({room("Room", 0, 0, 4, 3)}), json openings = json::array(),
          json furniture = json::array()) {
  return {{"format", "luxplan-plan"},
          {"version", 1},
          {"defaults",
           {{"room_height", 2.6}, {"wall_thickness", 0.12}, {"exterior_wall_thickness", 0.3}}},
          {"storeys",
           {{{"name", "Ground floor"},
             {"rooms", rooms},
             {"openings", openings},
             {"furniture", furniture}}}}};
}

Scene load(const std::string& name, const json& p, Diagnostics* diagnostics = nullptr) {
  Diagnostics local;
  return readPlan(writePlan(name, p), diagnostics ? *diagnostics : local);
}

const std::string& kindOf(const Scene& s, std::size_t t) {
  return s.elements()[s.faceElements()[t]].kind;
}

double areaWhere(const Scene& s, const std::function<bool(std::size_t)>& pick) {
  double a = 0;
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    if (pick(t)) a += s.faceArea(t);
  return a;
}

Vec3 centroid(const Scene& s, std::size_t t) {
  const auto& tri = s.triangles()[t];
  return (s.vertices()[tri[0]] + s.vertices()[tri[1]] + s.vertices()[tri[2]]) / 3.0;
}

// Number of triangles using each edge, after welding vertices closer than 0.1 µm; faces for
// which `skip` is true are left out. `turn` gets, per edge, the uses from the lower to the higher
// vertex minus the uses the other way (0 where two neighbours are consistently oriented).
std::map<std::pair<int, int>, int> edgeUse(const Scene& s,
                                           const std::function<bool(std::size_t)>& skip = {},
                                           std::map<std::pair<int, int>, int>* turn = nullptr) {
  std::map<std::array<long long, 3>, int> weld;
  std::vector<int> id(s.vertices().size());
  for (std::size_t i = 0; i < s.vertices().size(); ++i) {
    const Vec3& v = s.vertices()[i];
    const std::array<long long, 3> key{std::llround(v.x() * 1e7), std::llround(v.y() * 1e7),
                                       std::llround(v.z() * 1e7)};
    id[i] = weld.try_emplace(key, static_cast<int>(weld.size())).first->second;
  }
  std::map<std::pair<int, int>, int> use;
  for (std::size_t t = 0; t < s.triangleCount(); ++t) {
    if (skip && skip(t)) continue;
    const auto& tri = s.triangles()[t];
    for (int i = 0; i < 3; ++i) {
      const int a = id[tri[i]], b = id[tri[(i + 1) % 3]];
      ++use[{std::min(a, b), std::max(a, b)}];
      if (turn) (*turn)[{std::min(a, b), std::max(a, b)}] += a < b ? 1 : -1;
    }
  }
  return use;
}

// Every edge is shared by exactly two triangles that traverse it in opposite directions: a
// closed, consistently oriented surface (so normals that point into the air do so everywhere).
bool watertight(const Scene& s, const std::function<bool(std::size_t)>& skip = {}) {
  std::map<std::pair<int, int>, int> turn;
  const auto use = edgeUse(s, skip, &turn);
  for (const auto& [edge, count] : use)
    if (count != 2 || turn[edge] != 0) return false;
  return !use.empty();
}

bool isFurnitureOrLeaf(const Scene& s, std::size_t t) {
  return kindOf(s, t) == "plan-furniture" || s.faceRoles()[t] == SurfaceRole::Door;
}

// Expects a luxplan::Error whose message names the file and the JSON pointer.
void expectError(const std::string& name, const json& p, const std::string& pointer,
                 const std::string& words = {}) {
  const std::filesystem::path path = writePlan(name, p);
  Diagnostics d;
  try {
    readPlan(path, d);
    ADD_FAILURE() << name << ": no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_EQ(e.place(), pointer) << what;
    EXPECT_NE(what.find(pointer), std::string::npos) << what;
    if (!words.empty()) {
      EXPECT_NE(what.find(words), std::string::npos) << what;
    }
  }
}

// ---- one room ------------------------------------------------------------------------------

TEST(PlanReader, SingleRoomAreasAreExact) {
  const Scene s = load("single.plan.json", plan());
  ASSERT_EQ(s.rooms.size(), 1u);
  const auto role = [&](SurfaceRole r) {
    return [&s, r](std::size_t t) { return s.faceRoles()[t] == r; };
  };
  EXPECT_NEAR(areaWhere(s, role(SurfaceRole::Floor)), 12.0, 1e-12);
  EXPECT_NEAR(areaWhere(s, role(SurfaceRole::Ceiling)), 12.0, 1e-12);
  EXPECT_NEAR(areaWhere(s, role(SurfaceRole::Wall)), 14.0 * 2.6, 1e-12);  // perimeter × height
  for (std::size_t t = 0; t < s.triangleCount(); ++t) EXPECT_EQ(s.faceRooms()[t], 0);

  const Room& r = s.rooms[0];
  EXPECT_EQ(r.name, "Room");
  EXPECT_EQ(r.storey, "Ground floor");
  EXPECT_EQ(r.type, "office");
  EXPECT_DOUBLE_EQ(r.floorZ, 0.0);
  EXPECT_DOUBLE_EQ(r.height, 2.6);
  EXPECT_NEAR(signedArea(r.footprint), 12.0, 1e-12);
  ASSERT_EQ(s.storeys.size(), 1u);
  EXPECT_DOUBLE_EQ(s.storeys[0].height, 2.6 + 0.25);  // tallest room + default slab

  std::set<std::string> ids;
  for (const SourceElement& e : s.elements()) ids.insert(e.id + " " + e.kind);
  EXPECT_EQ(ids, (std::set<std::string>{
                     "Ground floor/Room/floor plan-floor", "Ground floor/Room/ceiling plan-ceiling",
                     "Ground floor/Room/wall/0 plan-wall", "Ground floor/Room/wall/1 plan-wall",
                     "Ground floor/Room/wall/2 plan-wall", "Ground floor/Room/wall/3 plan-wall"}));
}

TEST(PlanReader, NormalsPointIntoTheRoom) {
  // An L-shaped room, so that one wall faces a re-entrant corner.
  json rooms = json::array({{{"name", "L"},
                             {"type", "office"},
                             {"polygon", {{0, 0}, {5, 0}, {5, 2}, {2, 2}, {2, 4}, {0, 4}}}}});
  const Scene s = load("normals.plan.json", plan(rooms));
  const Polygon2& footprint = s.rooms[0].footprint;
  for (std::size_t t = 0; t < s.triangleCount(); ++t) {
    const Vec3 n = s.faceNormal(t);
    ASSERT_NEAR(n.norm(), 1.0, 1e-12);
    switch (s.faceRoles()[t]) {
      case SurfaceRole::Floor:
        EXPECT_NEAR(n.z(), 1.0, 1e-12);
        break;
      case SurfaceRole::Ceiling:
        EXPECT_NEAR(n.z(), -1.0, 1e-12);
        break;
      case SurfaceRole::Wall: {
        EXPECT_NEAR(n.z(), 0.0, 1e-12);
        // A step of 1 cm along the normal from the face's centre lands inside the room.
        const Vec3 c = centroid(s, t) + 0.01 * n;
        EXPECT_TRUE(contains(footprint, c.head<2>()) &&
                    distanceToBoundary(footprint, c.head<2>()) > 0.005)
            << "triangle " << t;
        break;
      }
      default:
        ADD_FAILURE() << "unexpected role";
    }
  }
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return s.faceRoles()[t] == SurfaceRole::Floor; }),
              14.0, 1e-12);
}

TEST(PlanReader, ClosedRoomIsWatertight) {
  EXPECT_TRUE(watertight(load("closed.plan.json", plan())));
}

TEST(PlanReader, ClockwiseClosedPolygonIsReorientedAndKeepsWallNumbers) {
  // Clockwise, with the first point repeated at the end: edge 0 of the file is the west wall.
  json rooms = json::array({{{"name", "Room"},
                             {"type", "office"},
                             {"polygon", {{0, 0}, {0, 3}, {4, 3}, {4, 0}, {0, 0}}}}});
  const Scene s = load("clockwise.plan.json", plan(rooms));
  ASSERT_EQ(s.rooms[0].footprint.size(), 4u);
  EXPECT_NEAR(signedArea(s.rooms[0].footprint), 12.0, 1e-12);
  int westFaces = 0;
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    if (s.elements()[s.faceElements()[t]].id == "Ground floor/Room/wall/0") {
      ++westFaces;
      EXPECT_NEAR(centroid(s, t).x(), 0.0, 1e-12);
      EXPECT_NEAR(s.faceNormal(t).x(), 1.0, 1e-12);
    }
  EXPECT_EQ(westFaces, 2);
  EXPECT_TRUE(watertight(s));
}

TEST(PlanReader, UnitsScaleEveryLength) {
  json p = plan(json::array({room("Room", 0, 0, 4000, 3000)}));
  p["unit"] = "mm";
  p["defaults"] = {{"room_height", 2600}};
  p["storeys"][0]["elevation"] = 3000;
  const Scene s = load("mm.plan.json", p);
  EXPECT_NEAR(s.rooms[0].height, 2.6, 1e-12);
  EXPECT_NEAR(s.rooms[0].floorZ, 3.0, 1e-12);
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return s.faceRoles()[t] == SurfaceRole::Wall; }),
              36.4, 1e-9);
  EXPECT_NEAR(s.bounds().max().z(), 5.6, 1e-12);
  // The glare observers' eye height and the positions a room names, in the plan's unit too.
  p["storeys"][0]["rooms"][0]["eye_height"] = 1600;
  p["storeys"][0]["rooms"][0]["glare_observers"] =
      json::array({{{"name", "Desk"}, {"at", {1000, 2500}}}});
  const RoomCalculation c = load("mm-observers.plan.json", p).rooms[0].calculation;
  EXPECT_NEAR(c.eyeHeight.value(), 1.6, 1e-12);
  ASSERT_EQ(c.observers.size(), 1u);
  EXPECT_NEAR((c.observers[0].at - Vec2(1, 2.5)).norm(), 0, 1e-12);
}

TEST(PlanReader, MaterialsAndCalculationOverrides) {
  json p = plan();
  p["materials"] = {{"paint", {{"reflectance", 0.8}}}, {"oak", {{"rgb", {0.55, 0.38, 0.22}}}}};
  p["storeys"][0]["rooms"][0]["materials"] = {{"floor", "oak"}, {"walls", "paint"}};
  p["storeys"][0]["rooms"][0]["workplane_height"] = 0.75;
  p["storeys"][0]["rooms"][0]["border"] = 0.5;
  p["storeys"][0]["rooms"][0]["target_Em"] = 500;
  p["storeys"][0]["rooms"][0]["target_U0"] = 0.6;
  p["storeys"][0]["furniture"] = {{{"type", "box"}, {"center", {1, 1}}, {"size", {1, 0.5, 0.7}}}};
  const Scene s = load("materials.plan.json", p);
  const double oak = 0.2126 * 0.55 + 0.7152 * 0.38 + 0.0722 * 0.22;
  for (std::size_t t = 0; t < s.triangleCount(); ++t) {
    const double rho = s.faceReflectance(t);
    switch (s.faceRoles()[t]) {
      case SurfaceRole::Floor:
        EXPECT_NEAR(rho, oak, 1e-12);
        break;
      case SurfaceRole::Wall:
        EXPECT_DOUBLE_EQ(rho, 0.8);
        break;
      case SurfaceRole::Ceiling:
        EXPECT_DOUBLE_EQ(rho, 0.7);
        break;  // default
      case SurfaceRole::Furniture:
        EXPECT_DOUBLE_EQ(rho, 0.4);
        break;  // default
      default:
        ADD_FAILURE();
    }
  }
  const RoomCalculation& c = s.rooms[0].calculation;
  EXPECT_DOUBLE_EQ(c.workPlaneHeight.value(), 0.75);
  EXPECT_DOUBLE_EQ(c.borderZone.value(), 0.5);
  EXPECT_DOUBLE_EQ(c.targetIlluminance.value(), 500);
  EXPECT_DOUBLE_EQ(c.targetUniformity.value(), 0.6);
  EXPECT_FALSE(c.gridSpacing.has_value());
}

TEST(PlanReader, DefaultFloorReflectanceAndMissingTypeWarns) {
  json p = plan();
  p["storeys"][0]["rooms"][0].erase("type");
  Diagnostics d;
  const Scene s = load("notype.plan.json", p, &d);
  EXPECT_EQ(s.rooms[0].type, "unspecified");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find("/storeys/0/rooms/0"), std::string::npos) << d.warnings[0];
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    if (s.faceRoles()[t] == SurfaceRole::Floor) {
      EXPECT_DOUBLE_EQ(s.faceReflectance(t), 0.2);
    }
}

TEST(PlanReader, UnknownKeyIsAWarning) {
  json p = plan();
  p["storeys"][0]["rooms"][0]["colour"] = "blue";
  p["extra"] = 1;
  Diagnostics d;
  const std::filesystem::path path = writePlan("unknown_key.plan.json", p);
  readPlan(path, d);
  ASSERT_EQ(d.warnings.size(), 2u);
  std::string all = d.warnings[0] + "\n" + d.warnings[1];
  EXPECT_NE(all.find(path.string() + ": /storeys/0/rooms/0/colour: unknown key"), std::string::npos)
      << all;
  EXPECT_NE(all.find("/extra: unknown key"), std::string::npos) << all;
}

// ---- openings ------------------------------------------------------------------------------

TEST(PlanReader, WindowCutsTheWallAndRevealAndGlazingCloseIt) {
  json window = {{"type", "window"}, {"room", "Room"}, {"at", {2.0, -0.15}},
                 {"width", 1.2},     {"sill", 0.9},    {"height", 1.3}};
  const Scene s = load("window.plan.json",
                       plan(json::array({room("Room", 0, 0, 4, 3)}), json::array({window})));
  const double opening = 1.2 * 1.3;
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return kindOf(s, t) == "plan-wall"; }),
              14.0 * 2.6 - opening, 1e-12);
  // Reveals: the opening's perimeter times the exterior wall thickness.
  EXPECT_NEAR(areaWhere(s,
                        [&](std::size_t t) {
                          return kindOf(s, t) == "plan-window" &&
                                 s.faceRoles()[t] == SurfaceRole::Wall;
                        }),
              2 * (1.2 + 1.3) * 0.3, 1e-12);
  int glazing = 0;
  for (std::size_t t = 0; t < s.triangleCount(); ++t) {
    if (s.faceRoles()[t] != SurfaceRole::Glazing) continue;
    ++glazing;
    EXPECT_DOUBLE_EQ(s.faceReflectance(t), 0.0);
    EXPECT_EQ(s.materials()[s.faceMaterials()[t]].name, "glazing");
    EXPECT_NEAR(s.faceNormal(t).y(), 1.0, 1e-12);  // into the room
    EXPECT_NEAR(centroid(s, t).y(), -0.3, 1e-12);  // at the outer face
  }
  EXPECT_EQ(glazing, 2);
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return s.faceRoles()[t] == SurfaceRole::Glazing; }),
              opening, 1e-12);
  EXPECT_TRUE(watertight(s));
}

TEST(PlanReader, FrenchWindowReachesTheFloor) {
  json window = {{"type", "window"}, {"room", "Room"}, {"at", {2.0, 0.0}},
                 {"width", 1.8},     {"sill", 0.0},    {"height", 2.2}};
  const Scene s = load("french.plan.json",
                       plan(json::array({room("Room", 0, 0, 4, 3)}), json::array({window})));
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return kindOf(s, t) == "plan-wall"; }),
              36.4 - 1.8 * 2.2, 1e-12);
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return kindOf(s, t) == "plan-floor"; }), 12.0,
              1e-12);
  EXPECT_TRUE(watertight(s));
}

json twoRooms() { return json::array({room("A", 0, 0, 4, 3), room("B", 4.12, 0, 7.12, 3)}); }

TEST(PlanReader, DoorBetweenRoomsIsWatertight) {
  json door = {{"type", "door"},
               {"rooms", {"A", "B"}},
               {"at", {4.06, 1.5}},
               {"width", 0.9},
               {"height", 2.1}};
  const Scene s = load("door.plan.json", plan(twoRooms(), json::array({door})));
  const double hole = 0.9 * 2.1;
  const double perimeter[] = {14.0, 12.0};  // A is 4 × 3 m, B 3 × 3 m
  for (int r = 0; r < 2; ++r)
    EXPECT_NEAR(
        areaWhere(
            s, [&](std::size_t t) { return kindOf(s, t) == "plan-wall" && s.faceRooms()[t] == r; }),
        perimeter[r] * 2.6 - hole, 1e-12);
  // Reveals through the 0.12 m wall: two jambs, the head and the threshold, all in room A.
  const auto reveal = [&](std::size_t t) { return kindOf(s, t) == "plan-door"; };
  EXPECT_NEAR(areaWhere(s, reveal), (2 * 2.1 + 2 * 0.9) * 0.12, 1e-12);
  EXPECT_NEAR(
      areaWhere(s,
                [&](std::size_t t) { return reveal(t) && s.faceRoles()[t] == SurfaceRole::Floor; }),
      0.9 * 0.12, 1e-12);
  const Vec3 middle(4.06, 1.5, 1.05);
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    if (reveal(t)) {
      EXPECT_EQ(s.faceRooms()[t], 0);
      EXPECT_GT(s.faceNormal(t).dot(middle - centroid(s, t)), 0)
          << "reveal normals point into the opening";
    }
  EXPECT_TRUE(watertight(s));
  // Either room alone now has a hole.
  EXPECT_FALSE(watertight(s, [&](std::size_t t) { return s.faceRooms()[t] != 0 || reveal(t); }));
}

TEST(PlanReader, ClosedDoorLeafIsDoubleSided) {
  json door = {{"type", "door"}, {"rooms", {"A", "B"}}, {"at", {4.0, 1.5}}, {"leaf", "closed"}};
  const Scene s = load("leaf.plan.json", plan(twoRooms(), json::array({door})));
  int towardsA = 0, towardsB = 0;
  for (std::size_t t = 0; t < s.triangleCount(); ++t) {
    if (s.faceRoles()[t] != SurfaceRole::Door) continue;
    EXPECT_NEAR(centroid(s, t).x(), 4.06, 1e-12);  // in the middle of the reveal
    EXPECT_DOUBLE_EQ(s.faceReflectance(t), 0.4);
    (s.faceNormal(t).x() < 0 ? towardsA : towardsB)++;
  }
  EXPECT_EQ(towardsA, 2);
  EXPECT_EQ(towardsB, 2);
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return s.faceRoles()[t] == SurfaceRole::Door; }),
              2 * 0.9 * 2.1,
              1e-12);  // default door size
  EXPECT_TRUE(watertight(s, [&](std::size_t t) { return s.faceRoles()[t] == SurfaceRole::Door; }));
}

TEST(PlanReader, FurnitureBoxHasFiveOutwardFaces) {
  json box = {{"type", "box"},      {"name", "Desk"},
              {"center", {2, 1.5}}, {"size", {1.6, 0.8, 0.75}},
              {"rotation_deg", 30}, {"elevation", 0.1}};
  const Scene s = load("box.plan.json", plan(json::array({room("Room", 0, 0, 4, 3)}), json::array(),
                                             json::array({box})));
  const Vec3 centre(2, 1.5, 0.1 + 0.375);
  int faces = 0;
  for (std::size_t t = 0; t < s.triangleCount(); ++t) {
    if (s.faceRoles()[t] != SurfaceRole::Furniture) continue;
    ++faces;
    EXPECT_EQ(s.faceRooms()[t], 0);  // found by containment
    EXPECT_EQ(s.elements()[s.faceElements()[t]].id, "Ground floor/furniture/Desk");
    EXPECT_GT(s.faceNormal(t).dot(centroid(s, t) - centre), 0);
  }
  EXPECT_EQ(faces, 10);
  EXPECT_NEAR(
      areaWhere(s, [&](std::size_t t) { return s.faceRoles()[t] == SurfaceRole::Furniture; }),
      1.6 * 0.8 + 2 * (1.6 + 0.8) * 0.75, 1e-12);
}

TEST(PlanReader, ObjFurnitureIsPlacedRotatedAndRoled) {
  // One triangle in centimetres, placed at (2, 1) turned by 90°.
  writeFile("chair.obj", "v 0 0 0\nv 50 0 0\nv 0 0 80\nf 1 2 3\n");
  json chair = {{"type", "obj"},        {"name", "Chair"},       {"file", "chair.obj"},
                {"unit", "cm"},         {"position", {2, 1, 0}}, {"rotation_deg", 90},
                {"material", "plastic"}};
  json p = plan(json::array({room("Room", 0, 0, 4, 3)}), json::array(), json::array({chair}));
  p["materials"] = {{"plastic", {{"reflectance", 0.3}}}};
  const Scene s = load("obj.plan.json", p);
  std::vector<std::size_t> faces;
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    if (kindOf(s, t) == "plan-furniture") faces.push_back(t);
  ASSERT_EQ(faces.size(), 1u);
  const std::size_t t = faces[0];
  EXPECT_EQ(s.faceRoles()[t], SurfaceRole::Furniture);
  EXPECT_EQ(s.faceRooms()[t], 0);
  EXPECT_DOUBLE_EQ(s.faceReflectance(t), 0.3);
  const auto& tri = s.triangles()[t];
  EXPECT_NEAR((s.vertices()[tri[0]] - Vec3(2, 1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((s.vertices()[tri[1]] - Vec3(2, 1.5, 0)).norm(), 0, 1e-12);  // +x turned to +y
  EXPECT_NEAR((s.vertices()[tri[2]] - Vec3(2, 1, 0.8)).norm(), 0, 1e-12);
}

// ---- errors --------------------------------------------------------------------------------

// A bad OBJ a plan places is found from the plan: its pointer, then the OBJ's own line.
TEST(PlanReaderErrors, BadFurnitureObjNamesThePlanKeyAndItsLine) {
  writeFile("broken.obj", "v 0 0 0\nv 1 0 0\nv 0 x 1\nf 1 2 3\n");
  json chair = {
      {"type", "obj"}, {"name", "Chair"}, {"file", "broken.obj"}, {"position", {2, 1, 0}}};
  const json p = plan(json::array({room("Room", 0, 0, 4, 3)}), json::array(), json::array({chair}));
  expectError("broken-furniture.plan.json", p, "/storeys/0/furniture/0/file",
              "broken.obj:3: expected a finite number");
}

TEST(PlanReaderErrors, SelfIntersectingPolygon) {
  json rooms = json::array(
      {{{"name", "Bowtie"}, {"type", "office"}, {"polygon", {{0, 0}, {4, 3}, {4, 0}, {0, 3}}}}});
  expectError("bowtie.plan.json", plan(rooms), "/storeys/0/rooms/0/polygon", "self-intersecting");
}

TEST(PlanReaderErrors, PolygonThatDoesNotClose) {
  json twoPoints = json::array({{{"name", "Line"}, {"polygon", {{0, 0}, {4, 0}}}}});
  expectError("two_points.plan.json", plan(twoPoints), "/storeys/0/rooms/0/polygon", "at least 3");
  json repeated = json::array({{{"name", "R"}, {"polygon", {{0, 0}, {4, 0}, {4, 0}, {4, 3}}}}});
  expectError("repeated.plan.json", plan(repeated), "/storeys/0/rooms/0/polygon", "repeats");
  json flat = json::array({{{"name", "Flat"}, {"polygon", {{0, 0}, {2, 0}, {4, 0}}}}});
  expectError("flat.plan.json", plan(flat), "/storeys/0/rooms/0/polygon", "zero area");
}

TEST(PlanReaderErrors, NaNNamesFileAndLine) {
  const std::filesystem::path path =
      writeFile("nan.plan.json",
                "{\n  \"format\": \"luxplan-plan\",\n  \"version\": 1,\n"
                "  \"defaults\": {\"room_height\": NaN}\n}\n");
  Diagnostics d;
  try {
    readPlan(path, d);
    ADD_FAILURE() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find(path.string() + ":4:"), std::string::npos) << e.what();
  }
}

// nlohmann reports a number beyond a double as out_of_range.406, with no offset: it came out as
// an internal error naming neither file nor line.
TEST(PlanReaderErrors, NumberBeyondADoubleNamesFileLineAndColumn) {
  for (const char* number : {"1e999", "-1e400"}) {
    SCOPED_TRACE(number);
    const std::filesystem::path path = writeFile(
        "overflow.plan.json", std::string("{\n  \"format\": \"luxplan-plan\",\n  \"version\": 1,\n"
                                          "  \"defaults\": {\"room_height\": ") +
                                  number + "}\n}\n");
    Diagnostics d;
    try {
      readPlan(path, d);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.line(), 4);
      EXPECT_EQ(e.message(), std::string("column 31: number ") + number +
                                 " is out of range (larger than 1.8e308)");
    }
  }
}

// Finite, but no length, reflectance or illuminance is 10¹⁵: a 300-digit figure or a 21-digit
// integer is a typing or export error, not a value to compute with.
TEST(PlanReaderErrors, ImplausiblyLargeNumbers) {
  json p = plan();
  p["defaults"]["room_height"] = 1e300;
  expectError("tall.plan.json", p, "/defaults/room_height", "implausibly large");
  const std::filesystem::path path =
      writeFile("digits.plan.json",
                "{\"format\": \"luxplan-plan\", \"version\": 1, \"defaults\": "
                "{\"wall_thickness\": 123456789012345678901}}");
  Diagnostics d;
  try {
    readPlan(path, d);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.place(), "/defaults/wall_thickness") << e.what();
    EXPECT_NE(e.message().find("implausibly large"), std::string::npos) << e.what();
  }
}

// A plan declaring more rooms than any building has is refused before one of them is read (the
// rooms here are empty objects: reading any would fail differently).
TEST(PlanReaderErrors, MoreRoomsThanAnyBuildingAreRefusedBeforeReading) {
  json rooms = json::array();
  for (std::size_t i = 0; i <= limits::kRooms; ++i) rooms.push_back(json::object());
  expectError("many_rooms.plan.json", plan(rooms), "/storeys/0/rooms", "more than 100000 rooms");
}

TEST(PlanReaderErrors, UnknownRoomInDoor) {
  json door = {{"type", "door"}, {"rooms", {"A", "Kitchen"}}, {"at", {4.06, 1.5}}};
  expectError("unknown_room.plan.json", plan(twoRooms(), json::array({door})),
              "/storeys/0/openings/0/rooms/1", "unknown room \"Kitchen\"");
}

TEST(PlanReaderErrors, ReflectanceOutOfRange) {
  json p = plan();
  p["materials"] = {{"mirror", {{"reflectance", 1.2}}}};
  expectError("reflectance.plan.json", p, "/materials/mirror/reflectance", "outside [0, 1)");
}

TEST(PlanReaderErrors, UnknownMaterial) {
  json p = plan();
  p["storeys"][0]["rooms"][0]["materials"] = {{"walls", "marble"}};
  expectError("material.plan.json", p, "/storeys/0/rooms/0/materials/walls",
              "unknown material \"marble\"");
}

TEST(PlanReaderErrors, WindowOutsideItsWall) {
  // A 1.2 m window centred 3.8 m along a 4 m wall.
  json window = {{"type", "window"}, {"room", "Room"}, {"at", {3.8, -0.15}}, {"width", 1.2}};
  expectError("window_outside.plan.json",
              plan(json::array({room("Room", 0, 0, 4, 3)}), json::array({window})),
              "/storeys/0/openings/0", "does not lie within its wall");
  // Above the ceiling.
  json tall = {
      {"type", "window"}, {"room", "Room"}, {"at", {2, -0.15}}, {"sill", 1.5}, {"height", 1.5}};
  expectError("window_tall.plan.json",
              plan(json::array({room("Room", 0, 0, 4, 3)}), json::array({tall})),
              "/storeys/0/openings/0", "above the ceiling");
  // Far from every wall.
  json lost = {{"type", "window"}, {"room", "Room"}, {"at", {2, 1.5}}};
  expectError("window_lost.plan.json",
              plan(json::array({room("Room", 0, 0, 4, 3)}), json::array({lost})),
              "/storeys/0/openings/0", "from the nearest wall");
}

TEST(PlanReaderErrors, WindowInAnInteriorWall) {
  json window = {{"type", "window"}, {"room", "A"}, {"at", {4.06, 1.5}}};
  expectError("window_interior.plan.json", plan(twoRooms(), json::array({window})),
              "/storeys/0/openings/0", "not in an exterior wall");
}

TEST(PlanReaderErrors, OverlappingOpenings) {
  json w1 = {{"type", "window"}, {"room", "Room"}, {"at", {1.5, -0.15}}, {"width", 1.2}};
  json w2 = {{"type", "window"}, {"room", "Room"}, {"at", {2.5, -0.15}}, {"width", 1.2}};
  expectError("overlap_openings.plan.json", plan(json::array({room("Room", 0, 0, 4, 3)}), {w1, w2}),
              "/storeys/0/openings/1", "overlaps the opening at /storeys/0/openings/0");
}

TEST(PlanReaderErrors, DoorWithoutFacingWalls) {
  // The rooms are 1 m apart: no wall between them is thin enough.
  json rooms = json::array({room("A", 0, 0, 4, 3), room("B", 5, 0, 8, 3)});
  json door = {{"type", "door"}, {"rooms", {"A", "B"}}, {"at", {4.5, 1.5}}};
  expectError("no_wall.plan.json", plan(rooms, json::array({door})), "/storeys/0/openings/0",
              "faces a wall");
}

TEST(PlanReaderErrors, DuplicateAndOverlappingRooms) {
  expectError("duplicate.plan.json",
              plan(json::array({room("A", 0, 0, 4, 3), room("A", 5, 0, 8, 3)})),
              "/storeys/0/rooms/1/name", "duplicate room name");
  expectError("overlap.plan.json",
              plan(json::array({room("A", 0, 0, 4, 3), room("B", 3, 1, 6, 2)})),
              "/storeys/0/rooms/1/polygon", "overlaps room \"A\"");
  expectError("same.plan.json", plan(json::array({room("A", 0, 0, 4, 3), room("B", 0, 0, 4, 3)})),
              "/storeys/0/rooms/1/polygon", "overlaps");
}

TEST(PlanReaderErrors, WrongFormat) {
  json p = plan();
  p["format"] = "something-else";
  expectError("format.plan.json", p, "/format");
  p = plan();
  p["version"] = 2;
  expectError("version.plan.json", p, "/version", "unsupported version");
}

// ---- samples -------------------------------------------------------------------------------

// Rooms of the sample's JSON and which can be reached from `start` through doors and doorways.
std::set<std::string> reachable(const json& plan, const std::string& start) {
  std::map<std::string, std::set<std::string>> links;
  for (const auto& opening : plan["storeys"][0]["openings"])
    if (opening.contains("rooms")) {
      const std::string a = opening["rooms"][0], b = opening["rooms"][1];
      links[a].insert(b);
      links[b].insert(a);
    }
  std::set<std::string> seen{start};
  std::queue<std::string> queue;
  queue.push(start);
  while (!queue.empty()) {
    const std::string r = queue.front();
    queue.pop();
    for (const std::string& n : links[r])
      if (seen.insert(n).second) queue.push(n);
  }
  return seen;
}

void checkSample(const Scene& s, const json& plan, const std::string& hub) {
  // Every room has a floor, a ceiling and walls.
  for (std::size_t r = 0; r < s.rooms.size(); ++r) {
    std::set<SurfaceRole> roles;
    for (std::size_t t = 0; t < s.triangleCount(); ++t)
      if (s.faceRooms()[t] == static_cast<std::int32_t>(r)) roles.insert(s.faceRoles()[t]);
    EXPECT_TRUE(roles.count(SurfaceRole::Floor) && roles.count(SurfaceRole::Ceiling) &&
                roles.count(SurfaceRole::Wall))
        << s.rooms[r].name;
    EXPECT_NE(s.rooms[r].type, "unspecified") << s.rooms[r].name;
  }
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    ASSERT_GT(s.faceArea(t), 1e-9) << "degenerate face";
  // Floor faces cover the room polygons exactly.
  double polygons = 0;
  for (const Room& r : s.rooms) polygons += signedArea(r.footprint);
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return kindOf(s, t) == "plan-floor"; }), polygons,
              1e-9);
  // Every room is reachable from the hub.
  const std::set<std::string> seen = reachable(plan, hub);
  for (const Room& r : s.rooms)
    EXPECT_TRUE(seen.count(r.name)) << r.name << " is not reachable from " << hub;
  // The interior surfaces are closed except where a door leads outside (4 edges each).
  std::size_t exteriorDoors = 0;
  for (const auto& opening : plan["storeys"][0]["openings"])
    if (opening["type"] == "door" && opening.contains("room")) ++exteriorDoors;
  std::size_t open = 0;
  std::map<std::pair<int, int>, int> turn;
  for (const auto& [edge, count] : edgeUse(
           s, [&](std::size_t t) { return isFurnitureOrLeaf(s, t); }, &turn)) {
    EXPECT_LE(count, 2);
    if (count == 1) ++open;
    if (count == 2) {
      EXPECT_EQ(turn[edge], 0) << "neighbouring faces wound inconsistently";
    }
  }
  EXPECT_EQ(open, 4 * exteriorDoors);
}

TEST(PlanReaderSamples, Apartment) {
  const std::string path = LUXPLAN_SOURCE_DIR "/data/apartment/apartment.plan.json";
  Diagnostics d;
  const Scene s = readPlan(path, d);
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  ASSERT_EQ(s.rooms.size(), 9u);
  // Clear floor areas of the polygons, m²: living 5.0 × 4.2, kitchen 2.7 × 4.2, main bedroom
  // 3.06 × 4.2, L-shaped hallway 11.0 × 1.2 + 1.5 × 3.32, children's room 3.2 × 3.2, study
  // 2.2 × 3.2, bathroom 2.3 × 3.2, WC 1.32 × 1.5, utility 1.32 × 1.58.
  const double expected = 21.0 + 11.34 + 12.852 + 18.18 + 10.24 + 7.04 + 7.36 + 1.98 + 2.0856;
  EXPECT_NEAR(areaWhere(s, [&](std::size_t t) { return kindOf(s, t) == "plan-floor"; }), expected,
              1e-9);
  EXPECT_NEAR(expected, 92.0776, 1e-9);
  EXPECT_EQ(s.rooms[s.findRoom("Hallway")].footprint.size(), 6u);
  EXPECT_NEAR(s.rooms[0].floorZ, 8.7, 1e-12);
  checkSample(s, readJsonFile(path), "Hallway");
}

TEST(PlanReaderSamples, Studio) {
  const std::string path = LUXPLAN_SOURCE_DIR "/data/studio/studio.plan.json";
  Diagnostics d;
  const Scene s = readPlan(path, d);
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  ASSERT_EQ(s.rooms.size(), 2u);
  double area = 0;
  for (const Room& r : s.rooms) area += signedArea(r.footprint);
  EXPECT_NEAR(area, 8.4 * 6.0 - 2.4 * 2.4 + 2.28 * 2.28, 1e-9);  // lengths in cm in the file
  checkSample(s, readJsonFile(path), "Studio");
}

TEST(PlanReaderSamples, OfficeFloor) {
  const std::string path = LUXPLAN_SOURCE_DIR "/data/office_floor/office_floor.plan.json";
  Diagnostics d;
  const Scene s = readPlan(path, d);
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  EXPECT_EQ(s.rooms.size(), 26u);
  double area = 0;
  for (const Room& r : s.rooms) area += signedArea(r.footprint);
  EXPECT_GT(area, 500);
  EXPECT_LT(area, 700);
  checkSample(s, readJsonFile(path), "Corridor");
}

}  // namespace
}  // namespace luxplan::io
