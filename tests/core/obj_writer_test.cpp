// SPDX-License-Identifier: MIT
// io::sceneObj read back by io::readObj: the same triangles at the same places (to the six
// decimals written), each room a group, and each material's reflectance on the same area.
#include "luxplan/io/obj_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "luxplan/io/obj_reader.h"
#include "luxplan/io/plan_reader.h"
#include "test_files.h"

namespace luxplan::io {
namespace {

using luxplan::testing::testDirectory;

// Area (m²) of each reflectance, to the four decimals the MTL keeps.
std::map<long, double> areaByReflectance(const Scene& s) {
  std::map<long, double> area;
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    area[std::lround(s.faceReflectance(t) * 1e4)] += s.faceArea(t);
  return area;
}

TEST(ObjWriter, StudioReadsBackWithItsTrianglesRoomsAndReflectances) {
  Diagnostics diagnostics;
  const Scene studio =
      readPlan(std::string(LUXPLAN_SOURCE_DIR) + "/data/studio/studio.plan.json", diagnostics);
  ASSERT_GT(studio.triangleCount(), 100u);
  const ObjText text = sceneObj(studio, "studio.plan.json", "studio.mtl");
  EXPECT_THAT(text.obj, ::testing::HasSubstr("mtllib studio.mtl\n"));

  const auto dir = testDirectory();
  std::ofstream(dir / "studio.obj") << text.obj;
  std::ofstream(dir / "studio.mtl") << text.mtl;
  Diagnostics readBack;
  const Scene again =
      readObj(dir / "studio.obj", ObjOptions{LengthUnit::Metre, /*yUp=*/false}, readBack);
  EXPECT_THAT(readBack.warnings, ::testing::IsEmpty());

  ASSERT_EQ(again.triangleCount(), studio.triangleCount());
  ASSERT_EQ(again.vertices().size(), studio.vertices().size());
  for (std::size_t v = 0; v < studio.vertices().size(); ++v)
    EXPECT_LE((again.vertices()[v] - studio.vertices()[v]).cwiseAbs().maxCoeff(), 5e-7)
        << "vertex " << v;

  // Each room is one group, in the rooms' order, and the faces outside every room follow.
  std::vector<std::string> groups;
  std::istringstream lines(text.obj);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("g ", 0) == 0) groups.push_back(line.substr(2));
  std::vector<std::string> rooms;
  std::set<std::int32_t> withFaces(studio.faceRooms().begin(), studio.faceRooms().end());
  for (std::size_t r = 0; r < studio.rooms.size(); ++r)
    if (withFaces.count(static_cast<std::int32_t>(r))) rooms.push_back(studio.rooms[r].name);
  if (withFaces.count(-1)) rooms.push_back("outside_rooms");
  EXPECT_EQ(groups, rooms);

  const auto before = areaByReflectance(studio), after = areaByReflectance(again);
  ASSERT_EQ(before.size(), after.size());
  for (const auto& [rho, area] : before) {
    ASSERT_TRUE(after.count(rho)) << "reflectance " << rho * 1e-4 << " is lost";
    EXPECT_NEAR(after.at(rho), area, 1e-5 * area) << "reflectance " << rho * 1e-4;
  }
}

}  // namespace
}  // namespace luxplan::io
