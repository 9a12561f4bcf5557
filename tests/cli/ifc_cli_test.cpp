// SPDX-License-Identifier: MIT
// End-to-end runs of `luxplan info`, `luxplan convert` and `luxplan analyze` on IFC models.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.h"

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using namespace cli_support;

std::string readText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const fs::path kIfcDir = fs::path(LUXPLAN_SHARED_DATA_DIR) / "ifc";
const std::string kFzk = (kIfcDir / "AC20-FZK-Haus.ifc").string();

TEST(CliIfc, InfoDescribesRoomsStoreysAndElements) {
  if (!fs::exists(kFzk)) GTEST_SKIP() << "no shared data";
  const fs::path dir = freshDir("ifc-info");
  const CliRun run = luxplan("info " + kFzk + " --json " + (dir / "info.json").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("Schlafzimmer"));
  EXPECT_THAT(run.output,
              HasSubstr("GrossFloorArea 22.07 m², by its rule (space outline) 22.07 m²"));
  const nlohmann::json doc = readJson(dir / "info.json");
  EXPECT_EQ(doc["schema"], "IFC4");
  EXPECT_EQ(doc["units"]["length"], "m");
  EXPECT_EQ(doc["storeys"].size(), 2u);
  ASSERT_EQ(doc["rooms"].size(), 7u);
  for (const auto& room : doc["rooms"]) {
    for (const char* key : {"name", "long_name", "guid", "storey", "type", "floor_area_m2",
                            "height_m", "wall_centre_floor_area_m2", "declared_floor_area_m2",
                            "declared_quantity", "declared_rule", "declared_rule_floor_area_m2"})
      EXPECT_TRUE(room.contains(key)) << key;
    EXPECT_GT(room["floor_area_m2"].get<double>(), 5.0);
    // GrossFloorArea is measured on the space's outline: the footprint's own area.
    EXPECT_EQ(room["declared_rule"], "space outline");
    EXPECT_DOUBLE_EQ(room["declared_rule_floor_area_m2"].get<double>(),
                     room["floor_area_m2"].get<double>());
    EXPECT_GT(room["wall_centre_floor_area_m2"].get<double>(), room["floor_area_m2"].get<double>());
    EXPECT_EQ(room["guid"].get<std::string>().size(), 22u);  // IFC GlobalId
  }
  EXPECT_EQ(doc["element_counts"]["IfcWallStandardCase"], 13);
  EXPECT_TRUE(doc["unsupported"].is_array());

  const CliRun house =
      luxplan("info " + (kIfcDir / "IfcOpenHouse_IFC4.ifc").string() + " --json -");
  ASSERT_EQ(house.exitCode, 0) << house.output;
  EXPECT_THAT(house.output, HasSubstr("no IfcSpace"));
  EXPECT_THAT(house.output, HasSubstr("\"rooms\": []"));
}

TEST(CliIfc, BadIfcExitsWithTwoAndNamesLineAndEntity) {
  const fs::path dir = freshDir("ifc-bad");
  std::ofstream(dir / "cut.ifc")
      << "ISO-10303-21;\nHEADER;\nFILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\n"
         "#1=IFCCARTESIANPOINT((0.,0.,0.));\n#2=IFCDIRECTION((1.,0.";
  const CliRun run = luxplan("info " + (dir / "cut.ifc").string());
  EXPECT_EQ(run.exitCode, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("cut.ifc:7: #2 IFCDIRECTION"));
  EXPECT_THAT(run.output, HasSubstr("truncated"));
}

TEST(CliIfc, ConvertWritesObjWithMaterialsAndRoomGroups) {
  if (!fs::exists(kFzk)) GTEST_SKIP() << "no shared data";
  const fs::path dir = freshDir("ifc-convert");
  const CliRun run = luxplan("convert " + kFzk + " " + (dir / "fzk.obj").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const std::string obj = readText(dir / "fzk.obj");
  const std::string mtl = readText(dir / "fzk.mtl");
  EXPECT_THAT(obj, HasSubstr("mtllib fzk.mtl"));
  EXPECT_THAT(obj, HasSubstr("\ng 4\n"));  // room "4" (Schlafzimmer)
  EXPECT_THAT(obj, HasSubstr("\ng outside_rooms\n"));
  EXPECT_THAT(mtl, HasSubstr("newmtl default_wall\nKd 0.5000"));
  EXPECT_THAT(mtl, HasSubstr("newmtl glazing\nKd 0.0000"));
  // The OBJ reads back with the same triangles.
  const CliRun back =
      luxplan("info " + (dir / "fzk.obj").string() + " --json " + (dir / "back.json").string());
  ASSERT_EQ(back.exitCode, 0) << back.output;
  const CliRun original = luxplan("info " + kFzk + " --json " + (dir / "orig.json").string());
  ASSERT_EQ(original.exitCode, 0) << original.output;
  EXPECT_EQ(readJson(dir / "back.json")["triangles"], readJson(dir / "orig.json")["triangles"]);

  const CliRun wrong = luxplan("convert " + kFzk + " " + (dir / "fzk.txt").string());
  EXPECT_EQ(wrong.exitCode, 2) << wrong.output;
  EXPECT_FALSE(fs::exists(dir / "fzk.txt"));
}

// A luminaire in the hallway (Flur) of the ground floor. The bedroom, the bathroom and the
// office open off it through doors: with the leaves closed no direct light reaches them, with
// the doors open it does. The living room and the kitchen join the hallway through an open
// passage and are lit either way.
TEST(CliIfc, LightPassesOpenDoorsOnly) {
  if (!fs::exists(kFzk)) GTEST_SKIP() << "no shared data";
  const fs::path dir = freshDir("ifc-doors");
  ASSERT_EQ(luxplan("info " + kFzk + " --json " + (dir / "info.json").string()).exitCode, 0);
  const nlohmann::json info = readJson(dir / "info.json");
  double cx = 0, cy = 0, z = 0;
  for (const auto& room : info["rooms"])
    if (room["long_name"] == "Flur") {
      for (const auto& p : room["footprint"]) {
        cx += p[0].get<double>() / static_cast<double>(room["footprint"].size());
        cy += p[1].get<double>() / static_cast<double>(room["footprint"].size());
      }
      z = room["floor_z_m"].get<double>() + 2.0;
    }
  ASSERT_GT(z, 0);
  std::ofstream(dir / "lights.json")
      << "{\"format\": \"luxplan-luminaires\", \"luminaires\": [{\"id\": \"hall\", \"position\": ["
      << cx << ", " << cy << ", " << z << "], \"photometry\": \"isotropic\", \"flux_lm\": 10000}]}";
  auto illuminance = [&](const std::string& doors) {
    const fs::path out = dir / ("doors-" + doors + ".json");
    const CliRun run =
        luxplan("analyze " + kFzk + " --luminaires " + (dir / "lights.json").string() +
                " --direct-only --doors " + doors + " --json " + out.string());
    EXPECT_EQ(run.exitCode, 3) << run.output;  // one lamp in the hall: the rooms fail their Em
    std::map<std::string, double> em;
    const nlohmann::json doc = readJson(out);
    for (const auto& room : doc["rooms"]) em[room["name"]] = room["Em_lx"].get<double>();
    return em;
  };
  auto open = illuminance("open");
  auto closed = illuminance("closed");
  for (const char* room : {"2", "3", "4"}) {  // Buero, Bad, Schlafzimmer
    EXPECT_EQ(closed[room], 0.0) << room;     // direct only: no line of sight through a leaf
    EXPECT_GT(open[room], 0.1) << room;
  }
  for (const char* room : {"5", "6"}) {  // Wohnen, Kueche
    EXPECT_GT(closed[room], 1.0) << room;
    EXPECT_DOUBLE_EQ(closed[room], open[room]) << room;
  }

  // With interreflections (the default): the closed leaves still let no light through, not
  // even reflected; open, the rooms off the hall get their first light, and the hall gets
  // light back from its walls and ceiling.
  auto total = [&](const std::string& doors) {
    const fs::path out = dir / ("total-doors-" + doors + ".json");
    const CliRun run =
        luxplan("analyze " + kFzk + " --luminaires " + (dir / "lights.json").string() +
                " --doors " + doors + " --json " + out.string());
    EXPECT_EQ(run.exitCode, 3) << run.output;
    std::map<std::string, double> em;
    const nlohmann::json doc = readJson(out);
    EXPECT_GT(doc["statistics"]["links"].get<double>(), 0);
    for (const auto& room : doc["rooms"]) em[room["name"]] = room["Em_lx"].get<double>();
    return em;
  };
  auto openTotal = total("open");
  auto closedTotal = total("closed");
  for (const char* room : {"2", "3", "4"}) {
    EXPECT_EQ(closedTotal[room], 0.0) << room;
    EXPECT_GT(openTotal[room], open[room]) << room;
  }
  // Ceiling ρ 0.7 and walls 0.5 around a 10 klm lamp in an 11.5 m² hall: at least a tenth more.
  EXPECT_GT(closedTotal["1"], 1.1 * closed["1"]);
}

// The workflow on an ArchiCAD house without light fixtures: `design --lights auto`
// places the built-in luminaire and meets every room; `analyze` of the layout it wrote prints
// the same table, with the IFC room names.
TEST(CliIfc, DesignAutoMeetsEveryRoomOfFzkHausAndAnalyzeAgrees) {
  if (!fs::exists(kFzk)) GTEST_SKIP() << "no shared data";
  const fs::path dir = freshDir("ifc-design");
  const fs::path layout = dir / "layout.json";
  const CliRun design =
      luxplan("design " + kFzk + " --lights auto --cache " + (dir / "cache").string() + " --out " +
              layout.string() + " --json " + (dir / "design.json").string());
  EXPECT_EQ(design.exitCode, 0) << design.output;
  EXPECT_THAT(design.output, HasSubstr("placing the built-in luminaire \"default\""));
  const CliRun check = luxplan("analyze " + kFzk + " --luminaires " + layout.string() + " --json " +
                               (dir / "analyze.json").string());
  EXPECT_EQ(check.exitCode, 0) << check.output;
  ASSERT_FALSE(roomTable(design.output).empty()) << design.output;
  EXPECT_EQ(roomTable(design.output), roomTable(check.output));
  for (const char* name : {"2 Buero", "1 Flur", "5 Wohnen", "7 Galerie"})
    EXPECT_THAT(roomTable(check.output), HasSubstr(name));
  const nlohmann::json d = readJson(dir / "design.json");
  const nlohmann::json a = readJson(dir / "analyze.json");
  EXPECT_EQ(d["rooms_passing"], 7);
  // The verdict is the forward analysis's: with every room passing there, no warning says one is
  // short (the 99-room office's named a room the operator had failed and the analysis passed).
  EXPECT_THAT(design.output, Not(HasSubstr("no design meets every room")));
  ASSERT_EQ(a["rooms"].size(), 7u);
  for (const auto& room : a["rooms"]) {
    EXPECT_TRUE(room["pass"].get<bool>()) << room["name"];
    // Outputs are set so each room just meets its Em, or, where its neighbours' light is uneven,
    // just meets its U0 (the lights lifted above the Em): no room more than 10 % over its Em
    // unless its U0 is within 15 % of its target.
    const double em = room["Em_lx"].get<double>(), u0 = room["U0"].get<double>();
    EXPECT_TRUE(em < 1.1 * room["target_Em_lx"].get<double>() ||
                u0 < 1.15 * room["target_U0"].get<double>())
        << room["name"] << ": Em " << em << " lx, U0 " << u0;
  }
  const nlohmann::json lights = readJson(layout);
  EXPECT_EQ(lights["luminaires"].size(), d["lights"].get<std::size_t>());
  for (const auto& l : lights["luminaires"]) EXPECT_EQ(l["photometry"], "default");
}

// A part of the building: `--storey` analyses and designs one storey while every luminaire and
// the whole model carry the light; the rest's luminaires are kept as they are.
TEST(CliIfc, StoreyOfFzkHausIsAnalysedAndDesignedWithTheRestsLight) {
  if (!fs::exists(kFzk)) GTEST_SKIP() << "no shared data";
  const fs::path dir = freshDir("ifc-storey");
  const std::string cache = " --cache " + (dir / "cache").string();
  const fs::path full = dir / "full.json";
  const CliRun whole =
      luxplan("design " + kFzk + " --lights auto -q" + cache + " --out " + full.string());
  ASSERT_EQ(whole.exitCode, 0) << whole.output;
  ASSERT_EQ(luxplan("analyze " + kFzk + " -q --luminaires " + full.string() + " --json " +
                    (dir / "whole.json").string())
                .exitCode,
            0);

  // The attic analysed alone: the same rooms' numbers as in the whole analysis.
  const CliRun attic = luxplan("analyze " + kFzk + " --storey Dachgeschoss --luminaires " +
                               full.string() + " --json " + (dir / "attic.json").string());
  ASSERT_EQ(attic.exitCode, 0) << attic.output;
  EXPECT_THAT(attic.output, HasSubstr("Part: storey Dachgeschoss ("));
  const nlohmann::json a = readJson(dir / "attic.json");
  const nlohmann::json w = readJson(dir / "whole.json");
  ASSERT_FALSE(a["rooms"].empty());
  EXPECT_LT(a["rooms"].size(), w["rooms"].size());
  EXPECT_EQ(a["part"]["rooms"].size(), a["rooms"].size());
  for (const auto& room : a["rooms"]) {
    EXPECT_EQ(room["storey"], "Dachgeschoss");
    bool found = false;
    for (const auto& other : w["rooms"])
      if (other["name"] == room["name"]) {
        found = true;
        const double em = room["Em_lx"].get<double>(), all = other["Em_lx"].get<double>();
        std::cout << "  " << room["name"].get<std::string>() << ": Em " << em << " lx alone, "
                  << all << " lx in the whole analysis\n";
        // The same light, but the link refinement for the layout's light follows the grids
        // evaluated: a few tenths of a per mille apart.
        EXPECT_NEAR(em, all, 1e-3 * all) << room["name"];
        EXPECT_NEAR(room["U0"].get<double>(), other["U0"].get<double>(), 2e-3) << room["name"];
      }
    EXPECT_TRUE(found) << room["name"];
  }

  // The attic designed anew: the ground floor's luminaires stay exactly, the attic passes.
  const fs::path redesigned = dir / "attic-layout.json";
  const CliRun design = luxplan("design " + kFzk + " --storey Dachgeschoss --lights auto" + cache +
                                " --luminaires " + full.string() + " --out " + redesigned.string() +
                                " --json " + (dir / "attic-design.json").string());
  ASSERT_EQ(design.exitCode, 0) << design.output;
  EXPECT_THAT(design.output, HasSubstr("luminaires outside it kept as they are"));
  const nlohmann::json before = readJson(full)["luminaires"];
  const nlohmann::json after = readJson(redesigned)["luminaires"];
  const nlohmann::json d = readJson(dir / "attic-design.json");
  const std::size_t kept = d["part"]["luminaires_kept"].get<std::size_t>();
  ASSERT_GT(kept, 0u);
  ASSERT_LT(kept, before.size());
  ASSERT_EQ(after.size(), kept + d["lights"].get<std::size_t>());
  std::size_t same = 0;
  for (const auto& l : before)
    for (const auto& m : after)
      if (l["id"] == m["id"] && l["position"] == m["position"] && l["flux_lm"] == m["flux_lm"])
        ++same;
  EXPECT_EQ(same, kept);
  EXPECT_EQ(d["rooms_passing"].get<std::size_t>(), a["rooms"].size());
  // Every room of the house, with the new attic lights: the attic passes, and the rooms below
  // that the attic's light reaches (down the stair) are those the design analysed outside its
  // part, with the same numbers; any of them that fails was named by the design.
  const CliRun check = luxplan("analyze " + kFzk + " --luminaires " + redesigned.string() +
                               " --json " + (dir / "check.json").string());
  ASSERT_TRUE(check.exitCode == 0 || check.exitCode == 3) << check.output;
  const nlohmann::json c = readJson(dir / "check.json");
  const nlohmann::json& outside = d["part"]["rooms_outside_exchanging_light"];
  ASSERT_FALSE(outside.empty());
  std::size_t failing = 0;
  for (const auto& room : c["rooms"]) {
    const std::string name = room["name"].get<std::string>();
    if (room["storey"] == "Dachgeschoss") {
      EXPECT_TRUE(room["pass"].get<bool>()) << name;
      continue;
    }
    std::string label;
    for (const auto& o : outside)
      if (o["name"] == name) {
        label = o["label"].get<std::string>();
        std::cout << "  " << name << " below the attic: Em " << o["Em_lx"] << " lx by the design, "
                  << room["Em_lx"] << " lx by the analysis\n";
        EXPECT_NEAR(o["Em_lx"].get<double>(), room["Em_lx"].get<double>(),
                    1e-3 * room["Em_lx"].get<double>())
            << name;
        EXPECT_EQ(o["pass"], room["pass"]) << name;
      }
    if (!room["pass"].get<bool>()) {
      ++failing;
      ASSERT_FALSE(label.empty()) << name << " fails but exchanges no light with the attic";
      EXPECT_THAT(design.output, HasSubstr(label + " (Em "))
          << "the design did not name a room it made fail";
    }
  }
  EXPECT_EQ(check.exitCode == 0, failing == 0);
}

TEST(CliIfc, UnknownStoreyOrRoomIsAnErrorListingTheModelsNames) {
  if (!fs::exists(kFzk)) GTEST_SKIP() << "no shared data";
  const CliRun storey = luxplan("analyze " + kFzk + " --storey Keller");
  EXPECT_EQ(storey.exitCode, 2);
  // The library names the setting; the CLI says which flag sets it.
  EXPECT_THAT(storey.output, HasSubstr("--storey: no storey \"Keller\" in " + kFzk +
                                       "; its storeys are \"Dachgeschoss\", \"Erdgeschoss\""));
  const CliRun room = luxplan("design " + kFzk + " --rooms \"2 Buero,Keller\" --no-cache");
  EXPECT_EQ(room.exitCode, 2);
  EXPECT_THAT(room.output, HasSubstr("--rooms: no room \"Keller\" in " + kFzk));
  EXPECT_THAT(room.output, HasSubstr("\"2 Buero\""));
}

}  // namespace
