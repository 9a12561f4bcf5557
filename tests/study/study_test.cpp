// SPDX-License-Identifier: MIT
// The Study object: edits, the analysis kept per state, and a saved project that reads back to
// the same study.
#include "luxplan/study/study.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "luxplan/core/error.h"
#include "luxplan/photometry/ugr.h"

namespace {

using luxplan::Luminaire;
using luxplan::Vec3;
using luxplan::study::Study;

const std::filesystem::path kApartment =
    std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data/apartment/apartment.luxplan.json";
const std::filesystem::path kPhotometry =
    std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data/photometry/sample_05.ldt";

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("luxplan-study-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Study, SavedProjectReadsBackToTheSameStudy) {
  auto study = Study::open(kApartment);
  ASSERT_EQ(study->scene().luminaires.size(), 10u);
  EXPECT_FALSE(study->modified());
  study->moveLuminaire(0, Vec3(3.1, 2.4, 10.95));
  Luminaire added =
      Study::luminaireFromFile(kPhotometry, Vec3(9.0, 7.0, 11.27), study->freeLuminaireId());
  added.colourRenderingOverride = 83;  // the luminaire file's "ra"
  study->insertLuminaire(10, added);
  study->removeLuminaire(3);
  study->setRoomTarget(5, 750.0, 0.7);
  EXPECT_TRUE(study->modified());

  // Saved in another directory: geometry and photometry paths are rewritten relative to it.
  const auto file = scratch("saved") / "copy.luxplan.json";
  study->save(file);
  EXPECT_FALSE(study->modified());
  EXPECT_EQ(study->projectFile(), file);

  auto reopened = Study::open(file);
  const auto& a = study->scene().luminaires;
  const auto& b = reopened->scene().luminaires;
  ASSERT_EQ(b.size(), 10u);
  for (std::size_t j = 0; j < a.size(); ++j) {
    SCOPED_TRACE(a[j].id);
    EXPECT_EQ(b[j].id, a[j].id);
    EXPECT_EQ(b[j].position, a[j].position);
    EXPECT_EQ(b[j].aim, a[j].aim);
    EXPECT_DOUBLE_EQ(b[j].spinDeg, a[j].spinDeg);
    EXPECT_NEAR(b[j].photometry->flux(), a[j].photometry->flux(), 1e-9 * a[j].photometry->flux());
    EXPECT_DOUBLE_EQ(b[j].powerW, a[j].powerW);
    EXPECT_EQ(b[j].colourRenderingOverride, a[j].colourRenderingOverride);
    EXPECT_EQ(std::filesystem::weakly_canonical(b[j].photometrySource),
              std::filesystem::weakly_canonical(a[j].photometrySource));
  }
  EXPECT_EQ(b[9].id, "L11");
  EXPECT_EQ(b[9].colourRenderingOverride, 83.0);
  EXPECT_EQ(reopened->scene().rooms[5].calculation.targetIlluminance, 750.0);
  EXPECT_EQ(reopened->scene().rooms[5].calculation.targetUniformity, 0.7);
  EXPECT_FALSE(reopened->scene().rooms[4].calculation.targetIlluminance.has_value());
  EXPECT_EQ(reopened->scene().rooms.size(), study->scene().rooms.size());
  EXPECT_EQ(reopened->scene().triangleCount(), study->scene().triangleCount());
  EXPECT_DOUBLE_EQ(reopened->project().settings.maintenanceFactor,
                   study->project().settings.maintenanceFactor);
  EXPECT_FALSE(reopened->modified());
}

// A project's glare observers (its defaults, a room's eye height and the positions it names)
// are saved and read back, and the analysis rates the named positions under their names.
TEST(Study, GlareObserversAreSavedAndRated) {
  const auto dir = scratch("observers");
  auto apartment = Study::open(kApartment);
  const auto& rooms = apartment->scene().rooms;
  const auto study = std::find_if(rooms.begin(), rooms.end(),
                                  [](const luxplan::Room& r) { return r.name == "Study"; });
  ASSERT_NE(study, rooms.end());
  luxplan::Vec2 middle = luxplan::Vec2::Zero();
  for (const auto& p : study->footprint) middle += p / static_cast<double>(study->footprint.size());
  nlohmann::json named = nlohmann::json::array();
  named.push_back({{"name", "Desk"}, {"at", {middle.x(), middle.y()}}, {"view_deg", 90}});
  const nlohmann::json project = {
      {"format", "luxplan-project"},
      {"version", 1},
      {"geometry", {{"file", (kApartment.parent_path() / "apartment.plan.json").string()}}},
      {"luminaires", (kApartment.parent_path() / "apartment.luminaires.json").string()},
      {"rooms", nlohmann::json::array(
                    {{{"name", "Study"}, {"eye_height", 1.6}, {"glare_observers", named}}})},
      {"settings", {{"glare", {{"view_step_deg", 45}}}}}};
  std::ofstream(dir / "observers.luxplan.json") << project;

  auto opened = Study::open(dir / "observers.luxplan.json");
  const auto copy = scratch("observers-saved") / "copy.luxplan.json";
  opened->save(copy);
  auto reopened = Study::open(copy);
  EXPECT_DOUBLE_EQ(reopened->project().settings.glare.viewStepDeg, 45);
  const std::size_t index = static_cast<std::size_t>(std::distance(rooms.begin(), study));
  const luxplan::RoomCalculation& c = reopened->scene().rooms[index].calculation;
  EXPECT_EQ(c.eyeHeight, 1.6);
  ASSERT_EQ(c.observers.size(), 1u);
  EXPECT_EQ(c.observers[0].name, "Desk");
  EXPECT_NEAR((c.observers[0].at - middle).norm(), 0, 1e-12);
  EXPECT_EQ(c.observers[0].viewDeg, 90);

  const auto result = reopened->analyze(luxplan::Progress::none());
  const auto room = std::find_if(result->rooms.begin(), result->rooms.end(),
                                 [&](const auto& r) { return r.room == static_cast<int>(index); });
  ASSERT_NE(room, result->rooms.end());
  const auto& views = room->glare.views;
  ASSERT_GE(views.size(), 9u);
  EXPECT_EQ(views.size() % 8, 1u) << "8 views an eye on the lattice (every 45°), 1 for the desk";
  EXPECT_EQ(views.back().name, "Desk");
  EXPECT_NEAR(views.back().direction.y(), 1.0, 1e-12);
  for (const auto& v : views) EXPECT_NEAR(v.eye.z() - study->floorZ, 1.6, 1e-12);
}

TEST(Study, EditsAreCheckedAndSavesAreAtomic) {
  auto study = Study::open(kApartment);
  EXPECT_THROW(study->insertLuminaire(0, study->scene().luminaires[2]),
               luxplan::Error);                                             // its id is taken
  EXPECT_THROW(study->save(scratch("bad") / "copy.json"), luxplan::Error);  // not *.luxplan.json
  EXPECT_THROW(study->save("/nonexistent-dir/x.luxplan.json"), luxplan::Error);
  EXPECT_THROW(Study::luminaireFromFile(kApartment, Vec3::Zero(), "X"), luxplan::Error);
  EXPECT_THROW(study->report(), luxplan::Error);  // nothing analysed yet
  EXPECT_EQ(study->analysis(), nullptr);
  // A failed save leaves the earlier file as it was.
  const auto file = scratch("atomic") / "a.luxplan.json";
  std::ofstream(file) << "before";
  std::filesystem::permissions(
      file.parent_path(), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  if (::geteuid() != 0) {  // root writes anyway
    EXPECT_THROW(study->save(file), luxplan::Error);
    std::ifstream in(file);
    std::string text;
    in >> text;
    EXPECT_EQ(text, "before");
  }
  std::filesystem::permissions(file.parent_path(), std::filesystem::perms::owner_all);
}

TEST(Study, OpeningBadFilesNamesThem) {
  const auto dir = scratch("bad-files");
  std::ofstream(dir / "broken.luxplan.json")
      << "{\"format\": \"luxplan-project\", \"geometry\": {\"file\": \"missing.plan.json\"}}";
  try {
    Study::open(dir / "broken.luxplan.json");
    FAIL() << "no error";
  } catch (const luxplan::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.plan.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Study::open(dir / "model.xyz"), luxplan::Error);
}

// Direct light only, as `luxplan analyze --direct-only` computes it: the same numbers; the
// analysis is kept for that mode alone, and the report says which light transport it used.
TEST(Study, DirectOnlyAnalysisIsTheClis) {
  const auto json = scratch("direct") / "direct.json";
  const std::string command = std::string(LUXPLAN_CLI_PATH) + " analyze " + kApartment.string() +
                              " --direct-only -q --json " + json.string() + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3));
  std::ifstream in(json);
  const nlohmann::json cli = nlohmann::json::parse(in);

  auto study = Study::open(kApartment);
  study->setInterreflections(false);
  const auto result = study->analyze(luxplan::Progress::none());
  ASSERT_EQ(result->rooms.size(), cli["rooms"].size());
  for (std::size_t r = 0; r < result->rooms.size(); ++r) {
    EXPECT_DOUBLE_EQ(result->rooms[r].average, cli["rooms"][r]["Em_lx"].get<double>());
    EXPECT_DOUBLE_EQ(result->rooms[r].uniformity, cli["rooms"][r]["U0"].get<double>());
  }
  EXPECT_EQ(study->analysis(), result);
  EXPECT_EQ(study->report().settings.transport, "direct only");
  EXPECT_FALSE(study->report().settings.interreflections);
  study->setInterreflections(true);
  EXPECT_EQ(study->analysis(), nullptr)
      << "a direct-only analysis must not stand for one with interreflections";
  EXPECT_FALSE(study->modified()) << "the transport is not part of the project file";
}

// The report's schedule gives each type the reference UGR of its CIE 190 table at the flux it
// emits in the calculation: the file's table moved by the flux correction 8 log10(Φ / Φ_file).
TEST(Study, LuminaireTypesCarryTheirReferenceUgrAtTheirFlux) {
  auto study = Study::open(kApartment);
  study->setInterreflections(false);
  (void)study->analyze(luxplan::Progress::none());
  const auto file = luxplan::photometry::readEulumdat(std::filesystem::path(LUXPLAN_SOURCE_DIR) /
                                                      "data/photometry/sample_01.ldt");
  const auto table = luxplan::photometry::ugrTable(file, "sample_01.ldt");
  int checked = 0;
  for (const auto& t : study->report().luminaireTypes) {
    ASSERT_TRUE(t.ugrCrosswise && t.ugrEndwise) << t.type << ": " << t.ugrNote;
    if (t.name != "sample_01") continue;
    const double correction = 8 * std::log10(t.fluxLm / file.flux());
    EXPECT_NEAR(*t.ugrCrosswise, table.referenceCrosswise() + correction, 1e-9) << t.type;
    EXPECT_NEAR(*t.ugrEndwise, table.referenceEndwise() + correction, 1e-9) << t.type;
    ++checked;
  }
  EXPECT_EQ(checked, 2) << "the apartment has sample_01 at 4,000 and 3,000 lm";
}

TEST(Study, PolarCurveFollowsThePhotometry) {
  const auto l = Study::luminaireFromFile(kPhotometry, Vec3::Zero(), "X");
  const auto curve = luxplan::study::polarCurve(*l.photometry, 90, 36);
  ASSERT_EQ(curve.gammaDeg.size(), 37u);
  EXPECT_DOUBLE_EQ(curve.gammaDeg.front(), 0);
  EXPECT_DOUBLE_EQ(curve.gammaDeg.back(), 180);
  for (std::size_t k = 0; k < curve.gammaDeg.size(); ++k) {
    EXPECT_DOUBLE_EQ(curve.front[k], l.photometry->intensity(90, curve.gammaDeg[k]));
    EXPECT_DOUBLE_EQ(curve.back[k], l.photometry->intensity(270, curve.gammaDeg[k]));
  }
  EXPECT_GT(curve.front[0], 0);  // a downlight: light at the nadir
}

}  // namespace
