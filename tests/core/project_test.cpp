// SPDX-License-Identifier: MIT
#include "luxplan/io/project.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../shared_data.h"
#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/luminaire_file.h"
#include "luxplan/photometry/luminaire.h"
#include "luxplan/photometry/photometry.h"
#include "test_files.h"

namespace luxplan::io {
namespace {

using luxplan::testing::readText;
using luxplan::testing::testDirectory;
using luxplan::testing::writeFile;
using ::testing::HasSubstr;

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
  const auto file =
      writeFile(dir / "lum.json",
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
  const auto noFlux = writeFile(
      dir / "a.json",
      R"({"luminaires": [{"id": "L1", "position": [0,0,2], "photometry": "lambertian"}]})");
  try {
    readLuminaireFile(noFlux, d);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("a.json: /luminaires/0"));
    EXPECT_THAT(e.what(), HasSubstr("flux_lm"));
  }
  const auto badPos = writeFile(
      dir / "b.json",
      R"({"luminaires": [{"id": "L1", "position": [0,2], "photometry": "isotropic", "flux_lm": 5}]})");
  EXPECT_THROW(readLuminaireFile(badPos, d), Error);
  const auto dup = writeFile(dir / "c.json", R"({"luminaires": [
    {"id": "L1", "position": [0,0,2], "photometry": "isotropic", "flux_lm": 5},
    {"id": "L1", "position": [1,0,2], "photometry": "isotropic", "flux_lm": 5}]})");
  EXPECT_THROW(readLuminaireFile(dup, d), Error);
  const auto missing = writeFile(
      dir / "d.json",
      R"({"luminaires": [{"id": "L1", "position": [0,0,2], "photometry": "nowhere.ies"}]})");
  EXPECT_THROW(readLuminaireFile(missing, d), Error);
}

// Positions Embree cannot trace (it aborted on 1e20), and fluxes and powers past any luminaire's.
// "ra" gives a luminaire's colour rendering where its photometry file does not (or overrides it).
TEST(Project, LuminaireFileGivesColourRendering) {
  const auto dir = testDirectory();
  Diagnostics d;
  const auto file = writeFile(dir / "l.json", R"({"luminaires": [
      {"id": "L1", "position": [0, 0, 2], "photometry": "isotropic", "flux_lm": 5, "ra": 85},
      {"id": "L2", "position": [1, 0, 2], "photometry": "isotropic", "flux_lm": 5}]})");
  const std::vector<Luminaire> l = readLuminaireFile(file, d);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_DOUBLE_EQ(*photometry::colourRendering(l[0]), 85);
  EXPECT_FALSE(photometry::colourRendering(l[1]));
}

TEST(Project, LuminaireFileRefusesImplausibleValues) {
  const auto dir = testDirectory();
  Diagnostics d;
  struct Case {
    const char* entry;
    const char* pointer;
    const char* words;
  };
  for (const Case& c : std::vector<Case>{
           {R"("position": [1e20, 0, 2], "photometry": "isotropic", "flux_lm": 5)",
            "/luminaires/0/position/0", "implausibly large"},
           {R"("position": [2e6, 0, 2], "photometry": "isotropic", "flux_lm": 5)",
            "/luminaires/0/position", "more than 1e+06 m from the origin"},
           {R"("position": [0, 0, 2], "photometry": "isotropic", "flux_lm": 1e300)",
            "/luminaires/0/flux_lm", "implausibly large"},
           {R"("position": [0, 0, 2], "photometry": "isotropic", "flux_lm": 2e8)",
            "/luminaires/0/flux_lm", "at most 1e+08 lm"},
           {R"("position": [0, 0, 2], "photometry": "isotropic", "flux_lm": 5, "power_w": 2e6)",
            "/luminaires/0/power_w", "0..1e+06 W"},
           {R"("position": [0, 0, 2], "photometry": "isotropic", "flux_lm": 5, "ra": 120)",
            "/luminaires/0/ra", "within 0..100"},
       }) {
    SCOPED_TRACE(c.entry);
    const auto file = writeFile(dir / "l.json",
                                std::string(R"({"luminaires": [{"id": "L1", )") + c.entry + "}]}");
    try {
      readLuminaireFile(file, d);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_EQ(e.place(), c.pointer) << e.what();
      EXPECT_THAT(e.message(), HasSubstr(c.words));
    }
  }
}

// An error in a file a JSON file names is found from the JSON: its file and key, then the
// named file's own message.
TEST(Project, ErrorsOfReferencedFilesNameTheJsonKey) {
  const auto dir = testDirectory();
  Diagnostics d;
  writeFile(dir / "bad.ies",
            "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 2 1 1 2 0 0 0\n1 1 10\n0 180\n0\n5\n");
  struct Case {
    std::string photometry;
    std::string words;
  };
  for (const Case& c : std::vector<Case>{
           {"lamp.txt", "in the file it names: " + (dir / "lamp.txt").string() +
                            ": unknown photometry file type '.txt'"},
           {"nowhere.ies",
            "in the file it names: " + (dir / "nowhere.ies").string() + ": no such file"},
           {"bad.ies", "in the file it names: " + (dir / "bad.ies").string() +
                           ":7: expected 2 candela values, found 1"},
           {std::string("x\0.ies", 6), "file name contains a NUL character"},
           {"", "file name is empty"},
       }) {
    SCOPED_TRACE(c.photometry);
    nlohmann::json doc = {
        {"luminaires", {{{"id", "L1"}, {"position", {0, 0, 2}}, {"photometry", c.photometry}}}}};
    const auto file = writeFile(dir / "l.json", doc.dump());
    try {
      readLuminaireFile(file, d);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_EQ(e.place(), "/luminaires/0/photometry") << e.what();
      EXPECT_THAT(e.message(), HasSubstr(c.words));
    }
  }
  // A project's geometry file the same way.
  const auto project = writeFile(dir / "p.luxplan.json", R"({"geometry": {"file": "house.dwg"}})");
  try {
    loadProject(project, LoadOptions{}, d);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), project.string());
    EXPECT_EQ(e.place(), "/geometry/file") << e.what();
    EXPECT_THAT(e.message(), HasSubstr("house.dwg: unknown model format"));
  }
}

// A model larger than any building is a unit or coordinate error: refused when loaded, before
// meshing and sampling asked for gigabytes (an OBJ with one vertex at 4 km, a 100 km room) or
// Embree aborted (a vertex at 1e20 m).
TEST(Project, ModelsLargerThanABuildingAreRefused) {
  const auto dir = testDirectory();
  Diagnostics d;
  struct Case {
    const char* name;
    std::string text;
    const char* words;
  };
  const std::string box = kBoxObj;
  for (
      const Case& c : std::vector<Case>{
          {"far.obj", "v 4000 0 0\n" + box,
           "the model is 4000 × 2 × 3 m (at most 2000 m along any axis)"},
          {"huge.obj", "v 1e20 0 0\n" + box,
           "the model reaches 1e+20 m from the origin (at most 1e+06 m)"},
          {"wide.plan.json",
           R"({"format": "luxplan-plan", "version": 1, "storeys": [{"name": "G", "elevation": 0, "height": 3,
                "rooms": [{"name": "R", "polygon": [[0, 0], [100000, 0], [100000, 100000], [0, 100000]]}]}]})",
           "the model is 100000 × 100000 × 3 m"},
          {"hall.plan.json",
           R"({"format": "luxplan-plan", "version": 1, "storeys": [{"name": "G", "elevation": 0, "height": 3,
                "rooms": [{"name": "R", "polygon": [[0, 0], [1500, 0], [1500, 1500], [0, 1500]]}]}]})",
           "the model's surfaces measure 4.52e+06 m² (at most 1e+06 m²)"},
      }) {
    SCOPED_TRACE(c.name);
    const auto file = writeFile(dir / c.name, c.text);
    try {
      loadProject(file, LoadOptions{}, d);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_THAT(e.message(), HasSubstr(c.words));
    }
  }
  // The same numbers 1,000 times smaller load.
  EXPECT_NO_THROW(loadProject(writeFile(dir / "near.obj", "v 4 0 0\n" + box), LoadOptions{}, d));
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
  const photometry::Photometry shipped = photometry::readIes(
      std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data" / "photometry" / "examp1.ies");
  EXPECT_DOUBLE_EQ(lums[0].photometry->flux(), shipped.flux());
  EXPECT_NEAR(shipped.flux(), 5296.7, 0.05);  // as `luxplan luminaire` prints it
  for (double gamma : {0.0, 35.0, 90.0, 150.0})
    EXPECT_DOUBLE_EQ(lums[0].photometry->intensity(30.0, gamma), shipped.intensity(30.0, gamma))
        << gamma;
  EXPECT_DOUBLE_EQ(lums[0].powerW, 63.7);
  EXPECT_NEAR(lums[1].photometry->flux(), 2648.35, 1e-9);
  EXPECT_EQ(lums[0].photometrySource, "default");
  EXPECT_TRUE(photometry::isBuiltIn(lums[0].photometrySource));
  EXPECT_FALSE(photometry::isBuiltIn("examp1.ies"));
}

TEST(Project, MeasuredPhotometryIsRescaledAndUnknownKeysWarn) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const auto dir = testDirectory();
  const auto file =
      writeFile(dir / "lum.json", std::string(R"({"luminaires": [
    {"id": "D1", "position": [0,0,2.6], "photometry": ")") +
                                      LUXPLAN_SHARED_DATA_DIR +
                                      R"(/ldt/sample_05.ldt", "flux_lm": 2000, "colour": "red"},
    {"id": "D2", "position": [1,0,2.6], "photometry": ")" +
                                      LUXPLAN_SHARED_DATA_DIR + R"(/ldt/sample_05.ldt"}]})");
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

// Glare observers: the project's defaults, a room standing (1.6 m) with positions it names, and
// the errors: a view step that would miss the room's axes, an eye above the ceiling, a position
// outside the room.
TEST(Project, GlareObserverSettingsAndTheirErrors) {
  const auto dir = testDirectory();
  writeFile(dir / "box.obj", kBoxObj);
  auto project = [&](const std::string& room, const std::string& glare) {
    return writeFile(
        dir / "glare.luxplan.json",
        R"({"geometry": {"file": "box.obj", "up": "z"}, "rooms": [{"name": "Hall", "polygon": )"
        R"([[0,0],[4,0],[4,3],[0,3]], "floor_z": 0, "height": 2.5)" +
            room + R"(}], "settings": {"glare": )" + glare + "}}");
  };
  Diagnostics d;
  const Project p = loadProject(
      project(
          R"(, "eye_height": 1.6, "glare_observers": [{"name": "Reception desk", "at": [1, 2], "view_deg": 180},)"
          R"( {"name": "Door", "at": [3.5, 0.5]}])",
          R"({"eye_height": 1.1, "spacing": 1.5, "view_step_deg": 15})"),
      LoadOptions{}, d);
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  EXPECT_DOUBLE_EQ(p.settings.glare.eyeHeight, 1.1);
  EXPECT_DOUBLE_EQ(p.settings.glare.spacing, 1.5);
  EXPECT_DOUBLE_EQ(p.settings.glare.viewStepDeg, 15);
  const RoomCalculation& c = p.scene.rooms[0].calculation;
  EXPECT_EQ(c.eyeHeight, 1.6);
  ASSERT_EQ(c.observers.size(), 2u);
  EXPECT_EQ(c.observers[0].name, "Reception desk");
  EXPECT_EQ(c.observers[0].at, Vec2(1, 2));
  EXPECT_EQ(c.observers[0].viewDeg, 180);
  EXPECT_FALSE(c.observers[1].viewDeg);

  auto error = [&](const std::string& room, const std::string& glare) {
    try {
      loadProject(project(room, glare), LoadOptions{}, d);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("", R"({"view_step_deg": 40})"),
              HasSubstr("glare.luxplan.json: /settings/glare/view_step_deg"));
  EXPECT_THAT(error(R"(, "eye_height": 2.5)", "{}"),
              HasSubstr("/rooms/0/eye_height: the eye height must lie"));
  EXPECT_THAT(error(R"(, "glare_observers": [{"name": "Out", "at": [5, 1]}])", "{}"),
              HasSubstr("/rooms/0/glare_observers/0/at: (5, 1) m is not inside room \"Hall\""));
  EXPECT_THAT(error(R"(, "glare_observers": [{"at": [1, 1]}])", "{}"),
              HasSubstr("/rooms/0/glare_observers/0"));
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
