// SPDX-License-Identifier: MIT
// `luxplan export-ifc` on the shared IFC models (FZK-Haus, IFC4; duplex, IFC2X3): an independent
// reader (web-ifc, tests/ifc_check) finds every fixture where the layout put it, the exported
// file analyses to the layout's numbers, exporting again replaces the earlier fixtures, and bad
// exports write nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "../shared_data.h"
#include "cli_support.h"

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;
using namespace cli_support;

const fs::path kIfcDir = fs::path(LUXPLAN_SHARED_DATA_DIR) / "ifc";
const fs::path kPhotometry = fs::path(LUXPLAN_SOURCE_DIR) / "data/photometry";
const fs::path kChecker = fs::path(LUXPLAN_SOURCE_DIR) / "tests/ifc_check";

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A layout of `n` luminaires, one in each of the model's first rooms, 0.1 m below its ceiling at
// its outline's vertex mean; two photometry files, the second aimed off the vertical and spun.
nlohmann::json layoutFor(const std::string& model, const fs::path& dir, std::size_t n) {
  const CliRun info = luxplan("info " + model + " --json " + (dir / "info.json").string());
  EXPECT_EQ(info.exitCode, 0) << info.output;
  const nlohmann::json rooms = readJson(dir / "info.json")["rooms"];
  nlohmann::json luminaires = nlohmann::json::array();
  for (std::size_t r = 0; r < rooms.size() && luminaires.size() < n; ++r) {
    double x = 0, y = 0;
    const auto& outline = rooms[r]["footprint"];
    for (const auto& p : outline)
      x += p[0].get<double>() / static_cast<double>(outline.size()),
          y += p[1].get<double>() / static_cast<double>(outline.size());
    const double z = rooms[r]["floor_z_m"].get<double>() + rooms[r]["height_m"].get<double>() - 0.1;
    const bool second = luminaires.size() % 2 == 1;
    nlohmann::json l = {
        {"id", "L" + std::to_string(luminaires.size() + 1)},
        {"position", {x, y, z}},
        {"photometry", (kPhotometry / (second ? "sample_01.ldt" : "sample_05.ldt")).string()},
        {"flux_lm", second ? 6000.0 : 900.0 + 10.0 * static_cast<double>(r)}};
    if (second) {
      l["aim"] = {0.3, 0.0, -1.0};
      l["spin_deg"] = 30.0;
    }
    luminaires.push_back(l);
  }
  return {{"format", "luxplan-luminaires"}, {"luminaires", luminaires}};
}

bool haveWebIfc() {
  return fs::exists(kChecker / "node_modules/web-ifc") && shell("node --version").exitCode == 0;
}

// web-ifc's verdict on an export (tests/ifc_check/check.js), as JSON; none where web-ifc is not
// installed, which fails the test under CI.
std::optional<nlohmann::json> webIfc(const fs::path& exported, const std::string& layout,
                                     const std::string& original) {
  if (!haveWebIfc()) {
    if (std::getenv("CI"))
      ADD_FAILURE()
          << "web-ifc is not installed in tests/ifc_check (tools/install-deps.sh installs it)";
    return std::nullopt;
  }
  const CliRun run = shell("node " + (kChecker / "check.js").string() + " " + exported.string() +
                           " " + layout + " " + original);
  EXPECT_EQ(run.exitCode, 0) << run.output;
  const std::size_t line = run.output.rfind("{\"schema\"");
  if (line == std::string::npos) return nlohmann::json::object();
  return nlohmann::json::parse(run.output.substr(line, run.output.find('\n', line) - line));
}

// web-ifc reads the export as `schema` with each of the layout's `fixtures` typed, contained in a
// storey and placed within 1 mm.
void expectWebIfcFixtures(const fs::path& exported, const fs::path& layout,
                          const std::string& original, const std::string& schema, int fixtures) {
  const std::optional<nlohmann::json> seen = webIfc(exported, layout.string(), original);
  if (!seen) return;
  EXPECT_EQ((*seen)["schema"], schema);
  EXPECT_EQ((*seen)["fixtures"], fixtures);
  EXPECT_EQ((*seen)["typed"], fixtures);
  EXPECT_EQ((*seen)["contained"], fixtures);
  EXPECT_LE((*seen)["max_position_error_mm"].get<double>(), 1.0);
}

// The exported file analysed alone gives the table the model gives with the layout, and its
// luminaires come back where they were, aimed and spun as they were, at their flux.
void expectRoundTrip(const std::string& model, const fs::path& exported, const fs::path& layout,
                     const fs::path& dir) {
  const CliRun a = luxplan("analyze " + exported.string() + " --direct-only --json " +
                           (dir / "exported.json").string());
  const CliRun b = luxplan("analyze " + model + " --luminaires " + layout.string() +
                           " --direct-only --json " + (dir / "layout.json").string());
  ASSERT_TRUE(a.exitCode == 0 || a.exitCode == 3) << a.output;
  ASSERT_TRUE(b.exitCode == 0 || b.exitCode == 3) << b.output;
  EXPECT_EQ(roomTable(a.output), roomTable(b.output));
  const nlohmann::json x = readJson(dir / "exported.json"), y = readJson(dir / "layout.json");
  ASSERT_EQ(x["luminaires"].size(), y["luminaires"].size());
  for (const auto& want : y["luminaires"]) {
    SCOPED_TRACE(want["id"].get<std::string>());
    const auto got = std::find_if(x["luminaires"].begin(), x["luminaires"].end(),
                                  [&](const nlohmann::json& l) { return l["id"] == want["id"]; });
    ASSERT_NE(got, x["luminaires"].end());
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR((*got)["position"][k].get<double>(), want["position"][k].get<double>(), 1e-6);
      EXPECT_NEAR((*got)["aim"][k].get<double>(), want["aim"][k].get<double>(), 1e-9);
    }
    EXPECT_NEAR((*got)["spin_deg"].get<double>(), want["spin_deg"].get<double>(), 1e-7);
    EXPECT_NEAR((*got)["flux_lm"].get<double>(), want["flux_lm"].get<double>(), 1e-6);
    EXPECT_EQ(fs::path((*got)["photometry"].get<std::string>()).filename(),
              fs::path(want["photometry"].get<std::string>()).filename());
  }
  for (std::size_t r = 0; r < y["rooms"].size(); ++r)
    EXPECT_NEAR(x["rooms"][r]["Em_lx"].get<double>(), y["rooms"][r]["Em_lx"].get<double>(),
                1e-9 * std::max(1.0, y["rooms"][r]["Em_lx"].get<double>()));
}

TEST(IfcExport, FzkHausFixturesAreReadBackByWebIfcAndAnalyseAsTheLayout) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string model = (kIfcDir / "AC20-FZK-Haus.ifc").string();
  const fs::path dir = freshDir("ifc-export-fzk");
  std::ofstream(dir / "layout.json") << layoutFor(model, dir, 5);
  const std::string before = readText(model);
  const CliRun run =
      luxplan("export-ifc " + model + " --luminaires " + (dir / "layout.json").string() +
              " --out " + (dir / "fzk.ifc").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("5 light fixtures of 2 types"));
  EXPECT_EQ(readText(model), before) << "the input is never modified";
  const std::string exported = readText(dir / "fzk.ifc");
  EXPECT_EQ(exported.substr(0, exported.find("ENDSEC;")), before.substr(0, before.find("ENDSEC;")))
      << "the header is the input's";
  EXPECT_EQ(count(exported, "=IFCLIGHTFIXTURE("), 5u);
  EXPECT_EQ(count(exported, "=IFCLIGHTFIXTURETYPE("), 2u);
  EXPECT_TRUE(fs::exists(dir / "sample_05.ldt") && fs::exists(dir / "sample_01.ldt"))
      << "photometry beside it";

  expectWebIfcFixtures(dir / "fzk.ifc", dir / "layout.json", model, "IFC4", 5);
  expectRoundTrip(model, dir / "fzk.ifc", dir / "layout.json", dir);

  // Exported again onto its own output: the same file; with another layout, its fixtures only.
  const CliRun again =
      luxplan("export-ifc " + (dir / "fzk.ifc").string() + " --luminaires " +
              (dir / "layout.json").string() + " --out " + (dir / "again.ifc").string());
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("the 5 fixtures of an earlier export replaced"));
  EXPECT_EQ(readText(dir / "again.ifc"), exported);
  std::ofstream(dir / "two.json") << layoutFor(model, dir, 2);
  const CliRun two = luxplan("export-ifc " + (dir / "fzk.ifc").string() + " --luminaires " +
                             (dir / "two.json").string() + " --out " + (dir / "two.ifc").string());
  ASSERT_EQ(two.exitCode, 0) << two.output;
  const std::string replaced = readText(dir / "two.ifc");
  EXPECT_EQ(count(replaced, "=IFCLIGHTFIXTURE("), 2u);
  EXPECT_EQ(count(replaced, "luxplan_Luminaire'"), 2u);
  // Everyone else's entities are all there: the input's text up to its DATA section's end is kept.
  const std::size_t end = before.find("ENDSEC;", before.find("DATA;"));
  EXPECT_EQ(replaced.substr(0, end), before.substr(0, end));

  // A fixture someone put in a relation of their own, with an element of theirs, stays (theirs
  // now), and the file stays whole.
  // The id of the first instance of `type` ("#12= IFCWALL(" or "#12=IFCWALL(").
  auto idBefore = [&](const std::string& text, const std::string& type) {
    for (std::size_t at = text.find(type + "("); at != std::string::npos;
         at = text.find(type + "(", at + 1)) {
      const std::size_t equals = text.find_last_not_of(' ', at - 1);
      if (text[equals] != '=') continue;
      const std::size_t hash = text.rfind('#', equals);
      return text.substr(hash, equals - hash);
    }
    ADD_FAILURE() << "no " << type;
    return std::string("#0");
  };
  std::string adopted = exported;
  adopted.insert(adopted.rfind("ENDSEC;"),
                 "#999999=IFCRELCONTAINEDINSPATIALSTRUCTURE('0userRelation000000000',$,$,$,(" +
                     idBefore(exported, "IFCLIGHTFIXTURE") + "," +
                     idBefore(exported, "IFCWALLSTANDARDCASE") + ")," +
                     idBefore(exported, "IFCBUILDINGSTOREY") + ");\n");
  std::ofstream(dir / "adopted.ifc", std::ios::binary) << adopted;
  const CliRun kept =
      luxplan("export-ifc " + (dir / "adopted.ifc").string() + " --luminaires " +
              (dir / "two.json").string() + " --out " + (dir / "kept.ifc").string());
  ASSERT_EQ(kept.exitCode, 0) << kept.output;
  EXPECT_THAT(kept.output, HasSubstr("the 4 fixtures of an earlier export replaced"));
  EXPECT_EQ(count(readText(dir / "kept.ifc"), "=IFCLIGHTFIXTURE("), 3u);
  const CliRun reread = luxplan("info " + (dir / "kept.ifc").string());
  EXPECT_EQ(reread.exitCode, 0) << reread.output
                                << " (a reference the export left dangling fails the parse)";
}

TEST(IfcExport, DuplexIfc2x3FixturesAreFlowTerminalsThatRoundTrip) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string model = (kIfcDir / "duplex.ifc").string();
  const fs::path dir = freshDir("ifc-export-duplex");
  std::ofstream(dir / "layout.json") << layoutFor(model, dir, 4);
  const CliRun run =
      luxplan("export-ifc " + model + " --luminaires " + (dir / "layout.json").string() +
              " --out " + (dir / "duplex.ifc").string() + " --mounting RECESSED");
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const std::string exported = readText(dir / "duplex.ifc");
  EXPECT_EQ(count(exported, "=IFCLIGHTFIXTURE("), 0u) << "IFC2X3 has no IfcLightFixture";
  EXPECT_EQ(count(exported, "IFCLABEL('RECESSED')"), 2u);
  expectWebIfcFixtures(dir / "duplex.ifc", dir / "layout.json", model, "IFC2X3", 4);
  expectRoundTrip(model, dir / "duplex.ifc", dir / "layout.json", dir);
}

// A plan written as IFC4 (`luxplan convert`): web-ifc reads every entity at its schema's
// attribute count, and luxplan reads back the same storeys and rooms (names, types, outlines,
// floors, heights) and the same elements by class.
TEST(IfcExport, APlanConvertsToIfc4AndReadsBack) {
  const std::string plan = std::string(LUXPLAN_SOURCE_DIR) + "/data/apartment/apartment.plan.json";
  const fs::path dir = freshDir("ifc-convert");
  const CliRun run = luxplan("convert " + plan + " " + (dir / "apartment.ifc").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("IFC4, 9 rooms, 1 storeys"));
  if (const std::optional<nlohmann::json> seen = webIfc(dir / "apartment.ifc", "-", "-")) {
    EXPECT_EQ((*seen)["schema"], "IFC4");
    EXPECT_EQ((*seen)["spaces"], 9);
    EXPECT_EQ((*seen)["storeys"], 1);
    EXPECT_GT((*seen)["entities_written"].get<int>(), 500);
  }
  ASSERT_EQ(luxplan("info " + plan + " --json " + (dir / "plan.json").string()).exitCode, 0);
  const CliRun info = luxplan("info " + (dir / "apartment.ifc").string() + " --json " +
                              (dir / "ifc.json").string());
  ASSERT_EQ(info.exitCode, 0) << info.output;
  const nlohmann::json a = readJson(dir / "plan.json"), b = readJson(dir / "ifc.json");
  ASSERT_EQ(a["rooms"].size(), b["rooms"].size());
  for (std::size_t r = 0; r < a["rooms"].size(); ++r) {
    SCOPED_TRACE(a["rooms"][r]["name"].get<std::string>());
    EXPECT_EQ(b["rooms"][r]["name"], a["rooms"][r]["name"]);
    EXPECT_EQ(b["rooms"][r]["type"], a["rooms"][r]["type"]);
    EXPECT_EQ(b["rooms"][r]["storey"], a["rooms"][r]["storey"]);
    EXPECT_NEAR(b["rooms"][r]["floor_area_m2"].get<double>(),
                a["rooms"][r]["floor_area_m2"].get<double>(), 1e-9);
    EXPECT_NEAR(b["rooms"][r]["floor_z_m"].get<double>(), a["rooms"][r]["floor_z_m"].get<double>(),
                1e-9);
    EXPECT_NEAR(b["rooms"][r]["height_m"].get<double>(), a["rooms"][r]["height_m"].get<double>(),
                1e-9);
  }
  EXPECT_EQ(b["element_counts"]["IfcDoor"], 4);
  EXPECT_EQ(b["element_counts"]["IfcWindow"], 13);
  EXPECT_EQ(b["element_counts"]["IfcFurniture"], 25);
  const CliRun again =
      luxplan("convert " + (dir / "apartment.ifc").string() + " " + (dir / "again.ifc").string());
  EXPECT_EQ(again.exitCode, 2) << again.output;
  EXPECT_THAT(again.output, HasSubstr("is an IFC already"));
}

// The colour temperature a photometry file states goes into the light sources; one that states
// none gets the 4000 K the schema's required attribute needs, and the type says it was not stated.
TEST(IfcExport, TheStatedColourTemperatureIsWritten) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string model = (kIfcDir / "AC20-FZK-Haus.ifc").string();
  const fs::path dir = freshDir("ifc-export-cct");
  std::istringstream lines(readText(kPhotometry / "sample_05.ldt"));
  std::string ldt, line;
  for (int k = 0; std::getline(lines, line); ++k)
    ldt += (k == 29 ? std::string("3000K") : line) + "\n";  // line 30: colour appearance
  std::ofstream(dir / "warm.ldt") << ldt;
  nlohmann::json layout = layoutFor(model, dir, 2);
  layout["luminaires"][0]["photometry"] = (dir / "warm.ldt").string();
  std::ofstream(dir / "layout.json") << layout;
  const CliRun run =
      luxplan("export-ifc " + model + " --luminaires " + (dir / "layout.json").string() +
              " --out " + (dir / "out" / "fzk.ifc").string());
  EXPECT_EQ(run.exitCode, 2) << "the output's directory does not exist";
  fs::create_directories(dir / "out");
  const CliRun ok =
      luxplan("export-ifc " + model + " --luminaires " + (dir / "layout.json").string() +
              " --out " + (dir / "out" / "fzk.ifc").string());
  ASSERT_EQ(ok.exitCode, 0) << ok.output;
  const std::string exported = readText(dir / "out" / "fzk.ifc");
  EXPECT_EQ(count(exported, ",3000.,"), 2u) << "the type's source and the luminaire's";
  EXPECT_EQ(count(exported, ",4000.,"), 2u);
  EXPECT_EQ(count(exported, "'ColourTemperatureStated',$,IFCBOOLEAN(.T.)"), 1u);
  EXPECT_EQ(count(exported, "'ColourTemperatureStated',$,IFCBOOLEAN(.F.)"), 1u);
  EXPECT_TRUE(fs::exists(dir / "out" / "warm.ldt"));
}

// Exports that cannot be written: exit 2 with the reason, and no file.
TEST(IfcExport, BadExportsWriteNothing) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string model = (kIfcDir / "AC20-FZK-Haus.ifc").string();
  const fs::path dir = freshDir("ifc-export-bad");
  auto layout = [&](const std::string& name, const nlohmann::json& luminaire) {
    std::ofstream(dir / name) << nlohmann::json{{"luminaires", nlohmann::json::array({luminaire})}};
    return (dir / name).string();
  };
  const std::string below =
      layout("below.json", {{"id", "Deep"},
                            {"position", {5, -5, -40}},
                            {"photometry", (kPhotometry / "sample_05.ldt").string()}});
  const CliRun deep = luxplan("export-ifc " + model + " --luminaires " + below + " --out " +
                              (dir / "deep.ifc").string());
  EXPECT_EQ(deep.exitCode, 2) << deep.output;
  EXPECT_THAT(deep.output,
              HasSubstr("luminaire Deep at (5.000, -5.000, -40.000) m lies below every storey"));
  EXPECT_FALSE(fs::exists(dir / "deep.ifc"));
  EXPECT_FALSE(fs::exists(dir / "sample_05.ldt")) << "nor the photometry beside it";

  const std::string point = layout(
      "point.json",
      {{"id", "P"}, {"position", {5, -5, 2}}, {"photometry", "isotropic"}, {"flux_lm", 1000}});
  const CliRun iso = luxplan("export-ifc " + model + " --luminaires " + point + " --out " +
                             (dir / "iso.ifc").string());
  EXPECT_EQ(iso.exitCode, 2) << iso.output;
  EXPECT_THAT(iso.output, HasSubstr("built-in isotropic photometry"));
  EXPECT_FALSE(fs::exists(dir / "iso.ifc"));

  const std::string plan = std::string(LUXPLAN_SOURCE_DIR) + "/data/studio/studio.luxplan.json";
  const CliRun notIfc = luxplan("export-ifc " + plan + " --out " + (dir / "studio.ifc").string());
  EXPECT_EQ(notIfc.exitCode, 2) << notIfc.output;
  EXPECT_THAT(notIfc.output, HasSubstr("needs an IFC model"));

  const CliRun onto = luxplan("export-ifc " + model + " --luminaires " + point + " --out " + model);
  EXPECT_EQ(onto.exitCode, 2) << onto.output;
  EXPECT_THAT(onto.output, HasSubstr("would overwrite the input model"));
}

}  // namespace
