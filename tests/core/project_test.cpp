// SPDX-License-Identifier: MIT
#include "luxplan/io/project.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/luminaire_file.h"
#include "test_files.h"
#include "../shared_data.h"

namespace luxplan::io {
namespace {

using ::testing::HasSubstr;
using luxplan::testing::readText;
using luxplan::testing::testDirectory;
using luxplan::testing::writeFile;

const char* kBoxObj =
    "v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\nv 0 0 2.5\nv 4 0 2.5\nv 4 3 2.5\nv 0 3 2.5\n"
    "g floor\nf 1 2 3 4\ng ceiling\nf 5 8 7 6\n";

TEST(Diagnostics, AWarningGivenTwiceIsKeptOnce) {
  Diagnostics d;
  d.warn("room \"WC\": border zone 0.50 m leaves too little");
  d.warn("room \"WC\": border zone 0.50 m leaves too little");
  d.warn("room \"Utility\": border zone 0.50 m leaves too little");
  ASSERT_EQ(d.warnings.size(), 2u);
  EXPECT_THAT(d.warnings[1], HasSubstr("Utility"));
}

TEST(Project, ObjWithoutProjectGetsOneRoomAndAWarning) {
  const auto dir = testDirectory();
  const auto obj = writeFile(dir / "box.obj", kBoxObj);
  Diagnostics d;
  LoadOptions options;
  options.yUp = false;
  const Project p = loadProject(obj, options, d);
  ASSERT_EQ(p.scene.rooms.size(), 1u);
  EXPECT_EQ(p.scene.rooms[0].name, "box");
  EXPECT_DOUBLE_EQ(std::abs(signedArea(p.scene.rooms[0].footprint)), 12.0);
  EXPECT_DOUBLE_EQ(p.scene.rooms[0].height, 2.5);
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_THAT(d.warnings[0], HasSubstr("rooms"));
}

TEST(Project, ProjectDeclaresRoomsLuminairesAndSettings) {
  const auto dir = testDirectory();
  writeFile(dir / "box.obj", kBoxObj);
  const auto file = writeFile(dir / "study.luxplan.json", R"({
    "format": "luxplan-project", "version": 1, "name": "Box study",
    "geometry": {"file": "box.obj", "unit": "m", "up": "z"},
    "rooms": [{"name": "West", "polygon": [[0,0],[2,0],[2,3],[0,3],[0,0]], "floor_z": 0, "height": 2.5,
               "type": "office", "target_Em": 400},
              {"name": "East", "polygon": [[2,3],[2,0],[4,0],[4,3]], "floor_z": 0, "height": 2.5}],
    "luminaires": [{"id": "L1", "position": [1, 1.5, 2.4], "photometry": "isotropic", "flux_lm": 1000}],
    "settings": {"maintenance_factor": 0.7, "grid_rule": "EN12464-1:2011", "border": 0.25,
                 "workplane_height": 0.75}
  })");
  Diagnostics d;
  const Project p = loadProject(file, LoadOptions{}, d);
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  EXPECT_EQ(p.name, "Box study");
  ASSERT_EQ(p.scene.rooms.size(), 2u);
  EXPECT_EQ(p.scene.rooms[0].type, "office");
  EXPECT_EQ(p.scene.rooms[0].calculation.targetIlluminance, 400);
  EXPECT_GT(signedArea(p.scene.rooms[1].footprint), 0);  // clockwise input made counter-clockwise
  ASSERT_EQ(p.scene.luminaires.size(), 1u);
  EXPECT_NEAR(p.scene.luminaires[0].photometry->flux(), 1000, 1e-9);
  EXPECT_DOUBLE_EQ(p.settings.maintenanceFactor, 0.7);
  EXPECT_EQ(p.settings.gridRule, compliance::GridRule::En12464_2011);
  EXPECT_DOUBLE_EQ(p.settings.borderZone, 0.25);
  EXPECT_DOUBLE_EQ(p.settings.workPlaneHeight, 0.75);
  // Faces are assigned to the room that contains them.
  for (std::int32_t room : p.scene.faceRooms()) EXPECT_GE(room, 0);
}

TEST(Project, NaNInJsonNamesFileAndLine) {
  const auto dir = testDirectory();
  const auto file = writeFile(dir / "lum.json",
                              "{\"luminaires\": [\n  {\"id\": \"L1\",\n   \"position\": [1, NaN, 2],\n"
                              "   \"photometry\": \"isotropic\", \"flux_lm\": 100}]}\n");
  Diagnostics d;
  try {
    readLuminaireFile(file, d);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("lum.json:3"));
    EXPECT_THAT(e.what(), HasSubstr("NaN"));
  }
}

TEST(Project, LuminaireFileErrorsNameThePointer) {
  const auto dir = testDirectory();
  Diagnostics d;
  const auto noFlux = writeFile(dir / "a.json", R"({"luminaires": [{"id": "L1", "position": [0,0,2], "photometry": "lambertian"}]})");
  try {
    readLuminaireFile(noFlux, d);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("a.json: /luminaires/0"));
    EXPECT_THAT(e.what(), HasSubstr("flux_lm"));
  }
  const auto badPos = writeFile(dir / "b.json", R"({"luminaires": [{"id": "L1", "position": [0,2], "photometry": "isotropic", "flux_lm": 5}]})");
  EXPECT_THROW(readLuminaireFile(badPos, d), Error);
  const auto dup = writeFile(dir / "c.json", R"({"luminaires": [
    {"id": "L1", "position": [0,0,2], "photometry": "isotropic", "flux_lm": 5},
    {"id": "L1", "position": [1,0,2], "photometry": "isotropic", "flux_lm": 5}]})");
  EXPECT_THROW(readLuminaireFile(dup, d), Error);
  const auto missing = writeFile(dir / "d.json", R"({"luminaires": [{"id": "L1", "position": [0,0,2], "photometry": "nowhere.ies"}]})");
  EXPECT_THROW(readLuminaireFile(missing, d), Error);
}

// "default" is the luminaire the program carries: the shipped examp1.ies, bit for bit, at its
// own flux unless the file gives one, with its power scaled with it.
TEST(Project, DefaultLuminaireIsTheShippedExamp1) {
  const auto dir = testDirectory();
  const auto file = writeFile(dir / "default.json", R"({"luminaires": [
    {"id": "D1", "position": [0,0,2.6], "photometry": "default"},
    {"id": "D2", "position": [1,0,2.6], "photometry": "default", "flux_lm": 2648.35}]})");
  Diagnostics d;
  const auto lums = readLuminaireFile(file, d);
  ASSERT_EQ(lums.size(), 2u);
  const photometry::Photometry shipped =
      photometry::readIes(std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data" / "photometry" / "examp1.ies");
  EXPECT_DOUBLE_EQ(lums[0].photometry->flux(), shipped.flux());
  EXPECT_NEAR(shipped.flux(), 5296.7, 0.05);  // as `luxplan luminaire` prints it
  for (double gamma : {0.0, 35.0, 90.0, 150.0})
    EXPECT_DOUBLE_EQ(lums[0].photometry->intensity(30.0, gamma), shipped.intensity(30.0, gamma)) << gamma;
  EXPECT_DOUBLE_EQ(lums[0].powerW, 63.7);
  EXPECT_NEAR(lums[1].photometry->flux(), 2648.35, 1e-9);
  EXPECT_EQ(lums[0].photometrySource, "default");
  EXPECT_TRUE(photometry::isBuiltIn(lums[0].photometrySource));
  EXPECT_FALSE(photometry::isBuiltIn("examp1.ies"));
}

TEST(Project, MeasuredPhotometryIsRescaledAndUnknownKeysWarn) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const auto dir = testDirectory();
  const auto file = writeFile(dir / "lum.json", std::string(R"({"luminaires": [
    {"id": "D1", "position": [0,0,2.6], "photometry": ")") + LUXPLAN_SHARED_DATA_DIR +
                                                   R"(/ldt/sample_05.ldt", "flux_lm": 2000, "colour": "red"},
    {"id": "D2", "position": [1,0,2.6], "photometry": ")" + LUXPLAN_SHARED_DATA_DIR + R"(/ldt/sample_05.ldt"}]})");
  Diagnostics d;
  const auto lums = readLuminaireFile(file, d);
  ASSERT_EQ(lums.size(), 2u);
  EXPECT_NEAR(lums[0].photometry->flux(), 2000, 1e-9);
  EXPECT_GT(lums[1].powerW, 0);  // from the file
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_THAT(d.warnings[0], HasSubstr("/luminaires/0/colour"));
}

TEST(Project, BadRoomPolygonIsAnError) {
  const auto dir = testDirectory();
  writeFile(dir / "box.obj", kBoxObj);
  const auto file = writeFile(dir / "p.luxplan.json", R"({"geometry": {"file": "box.obj"},
    "rooms": [{"name": "X", "polygon": [[0,0],[4,3],[4,0],[0,3]], "floor_z": 0, "height": 2.5}]})");
  Diagnostics d;
  try {
    loadProject(file, LoadOptions{}, d);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/rooms/0/polygon"));
  }
}

TEST(AtomicOutputs, NothingIsWrittenUnlessCommitted) {
  const auto dir = testDirectory();
  {
    AtomicOutputs outputs;
    outputs.stage(dir / "a.json", "{}");
    outputs.stage(dir / "b.csv", "x");
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  AtomicOutputs outputs;
  outputs.stage(dir / "a.json", "{\"ok\": 1}");
  outputs.commit();
  EXPECT_EQ(readText(dir / "a.json"), "{\"ok\": 1}");
  EXPECT_THROW(writeFileAtomically(dir / "no" / "such" / "dir.json", "x"), Error);
}

}  // namespace
}  // namespace luxplan::io
