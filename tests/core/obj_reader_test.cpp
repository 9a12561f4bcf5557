// SPDX-License-Identifier: MIT
#include "luxplan/io/obj_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../shared_data.h"
#include "luxplan/core/error.h"
#include "test_files.h"

namespace luxplan::io {
namespace {

using luxplan::testing::testDirectory;
using luxplan::testing::writeFile;
using ::testing::HasSubstr;

const std::string kShared = LUXPLAN_SHARED_DATA_DIR;

double areaWithRole(const Scene& s, SurfaceRole role) {
  double a = 0;
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    if (s.faceRoles()[t] == role) a += s.faceArea(t);
  return a;
}

TEST(ObjReader, MeasuredCornellBoxInMillimetres) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  Diagnostics d;
  ObjOptions options;
  options.unit = LengthUnit::Millimetre;
  const Scene s = readObj(kShared + "/obj/cornell_box.obj", options, d);
  // 18 quads → 36 triangles; 9 objects, but "front_wall" has no faces (the box is open).
  EXPECT_EQ(s.triangleCount(), 36u);
  EXPECT_EQ(s.elements().size(), 8u);
  // The file's y (0..548.8 mm) becomes z; x 0..556 mm stays; its z 0..559.2 becomes −y.
  const auto box = s.bounds();
  EXPECT_NEAR(box.max().z() - box.min().z(), 0.5488, 1e-9);
  EXPECT_NEAR(box.max().x() - box.min().x(), 0.556, 1e-9);
  EXPECT_NEAR(box.max().y() - box.min().y(), 0.5592, 1e-9);
  // Named objects: the floor quad and the two block footprints on it.
  EXPECT_GT(areaWithRole(s, SurfaceRole::Floor), 0.30);
  EXPECT_GT(areaWithRole(s, SurfaceRole::Ceiling), 0.30);
  // ρ from Kd: red (1, 0, 0) → 0.2126; green → 0.7152.
  bool red = false, green = false;
  for (const Material& m : s.materials()) {
    if (m.name == "red") red = std::abs(m.reflectance - 0.2126) < 1e-12;
    if (m.name == "green") green = std::abs(m.reflectance - 0.7152) < 1e-12;
  }
  EXPECT_TRUE(red);
  EXPECT_TRUE(green);
  // The two blocks (objects with a top below the ceiling) are furniture, sides included: their
  // five quads each add up to 0.137348 + 0.247030 m² (summed from the file's vertices).
  double furniture = 0;
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    if (s.faceRoles()[t] == SurfaceRole::Furniture) furniture += s.faceArea(t);
  EXPECT_NEAR(furniture, 0.384378, 2e-6);
  // Kd 1 1 1 (white) is reflectance 1, physically impossible: clamped and reported.
  bool clamped = false;
  for (const auto& w : d.warnings) clamped |= w.find("clamped") != std::string::npos;
  EXPECT_TRUE(clamped);
}

TEST(ObjReader, EmissiveMaterialIsReportedAndCrlfIsRead) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  Diagnostics d;
  const Scene s = readObj(kShared + "/obj/CornellBox-Original.obj", ObjOptions{}, d);
  EXPECT_GT(s.triangleCount(), 0u);
  bool emissive = false;
  for (const auto& w : d.warnings) emissive |= w.find("Ke") != std::string::npos;
  EXPECT_TRUE(emissive);
}

TEST(ObjReader, SphereModelTriangleCount) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  Diagnostics d;
  const Scene s = readObj(kShared + "/obj/CornellBox-Sphere.obj", ObjOptions{}, d);
  EXPECT_GE(s.triangleCount(), 2188u);  // every face is at least one triangle
}

TEST(ObjReader, RolesFromNormalsAndNonConvexPolygon) {
  const auto dir = testDirectory();
  // z-up room 4 × 3 × 2.5 with an L-shaped (non-convex) top of a cabinet at 1 m.
  const auto file = writeFile(dir / "room.obj",
                              "v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\n"
                              "v 0 0 2.5\nv 4 0 2.5\nv 4 3 2.5\nv 0 3 2.5\n"
                              "v 1 1 1\nv 2 1 1\nv 2 1.5 1\nv 1.5 1.5 1\nv 1.5 2 1\nv 1 2 1\n"
                              "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 9 10 11 12 13 14\n");
  Diagnostics d;
  ObjOptions options;
  options.yUp = false;
  const Scene s = readObj(file, options, d);
  EXPECT_NEAR(areaWithRole(s, SurfaceRole::Floor), 12.0, 1e-12);
  EXPECT_NEAR(areaWithRole(s, SurfaceRole::Ceiling), 12.0, 1e-12);
  EXPECT_NEAR(areaWithRole(s, SurfaceRole::Wall), 10.0, 1e-12);
  EXPECT_NEAR(areaWithRole(s, SurfaceRole::Furniture), 0.75, 1e-12);  // L: 1×1 minus 0.5×0.5
  // No material: default reflectances by role.
  for (std::size_t t = 0; t < s.triangleCount(); ++t)
    EXPECT_DOUBLE_EQ(s.faceReflectance(t), defaultReflectance(s.faceRoles()[t]));
}

TEST(ObjReader, BadIndexIsAnErrorWithFileAndLine) {
  const auto dir = testDirectory();
  const auto file = writeFile(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n");
  Diagnostics d;
  try {
    readObj(file, ObjOptions{}, d);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 5);
    EXPECT_THAT(e.what(), HasSubstr("bad.obj:5"));
    EXPECT_THAT(e.what(), HasSubstr("out of range"));
  }
}

TEST(ObjReader, UnreadableNumbersAndNaNAreErrors) {
  const auto dir = testDirectory();
  Diagnostics d;
  EXPECT_THROW(readObj(writeFile(dir / "nan.obj", "v 0 nan 0\n"), ObjOptions{}, d), Error);
  EXPECT_THROW(readObj(writeFile(dir / "text.obj", "v 0 zero 0\n"), ObjOptions{}, d), Error);
  EXPECT_THROW(readObj(writeFile(dir / "short.obj", "v 0 0\n"), ObjOptions{}, d), Error);
  EXPECT_THROW(readObj(writeFile(dir / "empty.obj", "# nothing\n"), ObjOptions{}, d), Error);
  EXPECT_THROW(readObj(dir / "missing.obj", ObjOptions{}, d), Error);
}

TEST(ObjReader, MissingMtlAndDegenerateFacesAreWarnings) {
  const auto dir = testDirectory();
  const auto file = writeFile(dir / "warn.obj",
                              "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                              "usemtl paint\nf 1 2 3\nf 1 2 4\n");
  Diagnostics d;
  const Scene s = readObj(file, ObjOptions{}, d);
  EXPECT_EQ(s.triangleCount(), 1u);
  ASSERT_EQ(d.warnings.size(), 3u);
  EXPECT_THAT(d.warnings[0], HasSubstr("warn.obj:1: material library "));  // the line that names it
  EXPECT_THAT(d.warnings[0], HasSubstr("nowhere.mtl not found"));
  EXPECT_THAT(d.warnings[1], HasSubstr("warn.obj:6"));
  EXPECT_THAT(d.warnings[2], HasSubstr("degenerate"));
}

// A group name in Windows-1252 (an exporter's "Küche") reaches the scene, and every message and
// JSON file after it, as UTF-8.
TEST(ObjReader, Windows1252NamesBecomeUtf8) {
  const auto dir = testDirectory();
  const auto file = writeFile(dir / "latin.obj",
                              "mtllib Stra\xdf"
                              "e.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\ng K\xfc"
                              "che\nf 1 2 3\n");
  Diagnostics d;
  const Scene s = readObj(file, ObjOptions{}, d);
  ASSERT_EQ(s.elements().size(), 1u);
  EXPECT_EQ(s.elements()[0].id, "K\u00fcche");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_THAT(d.warnings[0], HasSubstr("Stra\u00dfe.mtl not found"));
}

TEST(ObjReader, LengthUnits) {
  EXPECT_DOUBLE_EQ(metresPer(LengthUnit::Foot), 0.3048);
  EXPECT_EQ(parseLengthUnit("cm", "x"), LengthUnit::Centimetre);
  EXPECT_THROW(parseLengthUnit("yard", "x"), Error);
}

}  // namespace
}  // namespace luxplan::io
