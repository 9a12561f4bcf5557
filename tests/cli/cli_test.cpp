// SPDX-License-Identifier: MIT
// End-to-end runs of the luxplan executable, as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../shared_data.h"
#include "cli_support.h"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

using namespace cli_support;

// 0 when every room of an analyze/design JSON passes, 3 when any fails.
int verdictCode(const nlohmann::json& doc) {
  for (const auto& room : doc["rooms"])
    if (!room["pass"].get<bool>()) return 3;
  return 0;
}

bool finished(int exitCode) { return exitCode == 0 || exitCode == 3; }

const std::string kApartment =
    std::string(LUXPLAN_SOURCE_DIR) + "/data/apartment/apartment.luxplan.json";

TEST(Cli, AnalyzeApartmentWritesJsonAndCsv) {
  const fs::path dir = freshDir("apartment");
  const CliRun run = luxplan("analyze " + kApartment + " --json " + (dir / "out.json").string() +
                             " --csv " + (dir / "out.csv").string());
  ASSERT_TRUE(finished(run.exitCode)) << run.output;
  EXPECT_THAT(run.output, HasSubstr("direct + indirect"));
  EXPECT_THAT(run.output, HasSubstr("Em lx"));
  const nlohmann::json doc = readJson(dir / "out.json");
  EXPECT_EQ(run.exitCode, verdictCode(doc));
  ASSERT_EQ(doc["rooms"].size(), 9u);
  for (const auto& room : doc["rooms"]) {
    for (const char* key : {"name", "storey", "area_m2", "Em_lx", "Emin_lx", "Emax_lx", "U0",
                            "target_Em_lx", "target_U0", "pass"})
      EXPECT_TRUE(room.contains(key)) << key;
    EXPECT_GT(room["Em_lx"].get<double>(), 0) << room["name"];
    EXPECT_LE(room["Emin_lx"].get<double>(), room["Em_lx"].get<double>());
    EXPECT_GE(room["Emax_lx"].get<double>(), room["Em_lx"].get<double>());
  }
  EXPECT_EQ(doc["settings"]["transport"], "direct + indirect (hierarchical radiosity)");
  EXPECT_DOUBLE_EQ(doc["settings"]["maintenance_factor"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(doc["settings"]["radiosity"]["patch_size_m"].get<double>(), 0.3);
  EXPECT_TRUE(doc["settings"]["radiosity"]["converged"].get<bool>());
  EXPECT_TRUE(fs::exists(dir / "out.csv"));

  // --direct-only: every room darker, never brighter, than with interreflections.
  const CliRun direct =
      luxplan("analyze " + kApartment + " --direct-only --json " + (dir / "direct.json").string());
  ASSERT_TRUE(finished(direct.exitCode)) << direct.output;
  EXPECT_THAT(direct.output, HasSubstr("direct only"));
  const nlohmann::json d = readJson(dir / "direct.json");
  EXPECT_EQ(direct.exitCode, verdictCode(d));
  EXPECT_TRUE(d["settings"]["radiosity"].is_null());
  for (std::size_t i = 0; i < d["rooms"].size(); ++i)
    EXPECT_LT(d["rooms"][i]["Em_lx"].get<double>(), doc["rooms"][i]["Em_lx"].get<double>())
        << doc["rooms"][i]["name"];
}

TEST(Cli, ProbesMatchTheInverseSquareLaw) {
  const fs::path dir = freshDir("probes");
  std::ofstream(dir / "lum.json") << R"({"luminaires": [{"id": "P", "position": [2, 2, 2.5],
      "photometry": "isotropic", "flux_lm": 12566.370614359172}]})";  // I = 1000 cd
  // The third's normal is the first's, at a length whose norm overflows (it became (0, 0, 0)).
  std::ofstream(dir / "probes.csv")
      << "x,y,z,nx,ny,nz\n2,2,0.5,0,0,1\n4,2,0.5,0,0,1\n2,2,0.5,0,1e-300,1e300\n";
  std::ofstream(dir / "room.obj") << "v 0 0 0\nv 6 0 0\nv 6 6 0\nv 0 6 0\nf 1 2 3 4\n";
  const CliRun run = luxplan(
      "analyze " + (dir / "room.obj").string() +
      " --up z --direct-only --maintenance-factor 1 -l " + (dir / "lum.json").string() +
      " --probes " + (dir / "probes.csv").string() + " --json " + (dir / "out.json").string());
  ASSERT_TRUE(finished(run.exitCode)) << run.output;
  const nlohmann::json doc = readJson(dir / "out.json");
  EXPECT_EQ(run.exitCode, verdictCode(doc));
  ASSERT_EQ(doc["probes"].size(), 3u);
  EXPECT_NEAR(doc["probes"][0]["E_lx"].get<double>(), 1000.0 / 4.0, 1e-9);  // r = 2 m, cos 1
  EXPECT_EQ(doc["probes"][2]["E_lx"].get<double>(), doc["probes"][0]["E_lx"].get<double>());
  const double r = std::sqrt(8.0);
  EXPECT_NEAR(doc["probes"][1]["E_lx"].get<double>(), 1000.0 * (2 / r) / (r * r), 1e-9);
  EXPECT_DOUBLE_EQ(doc["probes"][1]["E_indirect_lx"].get<double>(), 0.0);
}

TEST(Cli, BadInputExitsWithTwoAndWritesNothing) {
  const fs::path dir = freshDir("bad");
  std::ofstream(dir / "lum.json")
      << "{\"luminaires\": [{\"id\": \"L\", \"position\": [1, NaN, 2]}]}";
  const CliRun run = luxplan("analyze " + kApartment + " -l " + (dir / "lum.json").string() +
                             " --json " + (dir / "out.json").string());
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_THAT(run.output, HasSubstr("lum.json:1"));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);

  std::ofstream(dir / "probes.csv") << "x,y,z,nx,ny,nz\n1,2,3,0,0\n";
  const CliRun probes =
      luxplan("analyze " + kApartment + " --probes " + (dir / "probes.csv").string());
  EXPECT_EQ(probes.exitCode, 2);
  EXPECT_THAT(probes.output, HasSubstr("probes.csv:2"));

  // A probe Embree cannot trace.
  std::ofstream(dir / "probes.csv") << "x,y,z,nx,ny,nz\n2e6,2,3,0,0,1\n";
  const CliRun farProbe =
      luxplan("analyze " + kApartment + " --direct-only --probes " + (dir / "probes.csv").string() +
              " --json " + (dir / "out.json").string());
  EXPECT_EQ(farProbe.exitCode, 2) << farProbe.output;
  EXPECT_THAT(farProbe.output,
              HasSubstr("probes.csv:2: the point is more than 1e+06 m from the origin"));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  // A luminaire at 1e20 m: it aborted in Embree's ray check.
  std::ofstream(dir / "lum.json")
      << R"({"luminaires": [{"id": "L", "position": [1e20, 2, 2], "photometry": "isotropic", "flux_lm": 100}]})";
  const CliRun far =
      luxplan("analyze " + kApartment + " --direct-only -l " + (dir / "lum.json").string() +
              " --json " + (dir / "out.json").string());
  EXPECT_EQ(far.exitCode, 2) << far.output;
  EXPECT_THAT(far.output,
              HasSubstr("lum.json: /luminaires/0/position/0: number 1e+20 is implausibly large"));
  EXPECT_FALSE(fs::exists(dir / "out.json"));

  EXPECT_EQ(luxplan("analyze /nonexistent.obj").exitCode, 2);
  EXPECT_EQ(luxplan("analyze " + kApartment + " -l " + dir.string()).exitCode, 2);
}

// A write the machine refuses is not the input's fault: exit 4, the system's reason, and no
// output. /proc refuses new files even to root, who may write anywhere else.
TEST(Cli, FailedWriteExitsWithFourAndWritesNothing) {
  const fs::path dir = freshDir("unwritable");
  const CliRun run = luxplan("analyze " + kApartment + " --direct-only --csv " +
                             (dir / "rooms.csv").string() + " --json /proc/luxplan-out.json");
  EXPECT_EQ(run.exitCode, 4) << run.output;
  EXPECT_THAT(run.output, HasSubstr("/proc/luxplan-out.json: cannot write file"));
  EXPECT_FALSE(fs::exists(dir / "rooms.csv"));
  EXPECT_TRUE(fs::is_empty(dir));
}

// A manufacturer's Windows-1252 bytes ("Müller", "µ") killed the JSON writer (type_error.316):
// decoded on reading, they are written as UTF-8.
TEST(Cli, Windows1252PhotometryIsWrittenAsUtf8) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const fs::path dir = freshDir("latin1");
  std::ifstream in(std::string(LUXPLAN_SHARED_DATA_DIR) + "/ies/examp1.ies", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("Ledalite"), 8, "M\xfcller \xb5");
  std::ofstream(dir / "latin.ies", std::ios::binary) << text;
  const CliRun run =
      luxplan("luminaire " + (dir / "latin.ies").string() + " --json " + (dir / "l.json").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("M\u00fcller \u00b5 Architectural Products"));
  EXPECT_EQ(readJson(dir / "l.json")["manufacturer"],
            "M\u00fcller \u00b5 Architectural Products  604-888-6811");
}

TEST(Cli, LuminaireReportsTheFiguresAsJson) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const fs::path dir = freshDir("luminaire");
  const CliRun run = luxplan("luminaire " + std::string(LUXPLAN_SHARED_DATA_DIR) +
                             "/ldt/sample_05.ldt --json " + (dir / "l.json").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const nlohmann::json doc = readJson(dir / "l.json");
  for (const char* key : {"name", "manufacturer", "integrated_flux_lm", "declared_flux_lm",
                          "light_output_ratio", "input_power_w", "efficacy_lm_per_w",
                          "peak_intensity_cd", "beam_angle_deg", "field_angle_deg"})
    EXPECT_TRUE(doc.contains(key)) << key;
  EXPECT_NEAR(doc["input_power_w"].get<double>(), 12.1, 1e-9);
  EXPECT_NEAR(doc["declared_flux_lm"].get<double>(), 1014, 1e-9);
  EXPECT_NEAR(doc["efficacy_lm_per_w"].get<double>(),
              doc["integrated_flux_lm"].get<double>() / 12.1, 1e-9);
}

// The UGR table in the terminal as the programs lay it out, and in the JSON as numbers in the
// order of the reference CSVs; a file with no luminous area is refused with exit 2, naming it.
TEST(Cli, LuminaireUgrTableInTheTerminalAndTheJson) {
  const fs::path dir = freshDir("luminaire-ugr");
  const std::string file = std::string(LUXPLAN_SOURCE_DIR) + "/data/photometry/sample_01.ldt";
  const CliRun run =
      luxplan("luminaire " + file + " --ugr-table --json " + (dir / "l.json").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("UGR table (CIE 190), spacing 0.25 H, for 12334 lm"));
  EXPECT_THAT(run.output,
              HasSubstr("    2H   2H    17.2 18.2 17.5 18.5 18.8    20.0 21.0 20.3 21.3 21.6"));
  EXPECT_THAT(run.output, HasSubstr("reference 4H × 8H, 70/50/20: crosswise 17.9, endwise 20.0"));
  const nlohmann::json table = readJson(dir / "l.json")["ugr_table"];
  ASSERT_EQ(table["crosswise"].size(), 19u);
  ASSERT_EQ(table["endwise"].size(), 19u);
  for (const auto& row : table["crosswise"]) {
    ASSERT_EQ(row.size(), 5u);
    for (const auto& v : row) EXPECT_TRUE(v.is_number()) << v;
  }
  EXPECT_DOUBLE_EQ(table["spacing_to_height"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(table["flux_lm"].get<double>(), 12334);
  EXPECT_EQ(table["rooms"][10].get<std::string>(), "4Hx8H");
  EXPECT_EQ(table["reflectances_ceiling_walls_work_plane"][1], nlohmann::json::array({70, 30, 20}));
  EXPECT_DOUBLE_EQ(table["reference_4Hx8H"]["crosswise"].get<double>(),
                   table["crosswise"][10][0].get<double>());

  const fs::path point = dir / "point.ies";
  std::ofstream(point)
      << "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 90 180\n0\n100 50 0\n";
  const CliRun refused =
      luxplan("luminaire " + point.string() + " --ugr-table --json " + (dir / "p.json").string());
  EXPECT_EQ(refused.exitCode, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr(point.string() + ": the file gives no luminous area"));
  EXPECT_FALSE(fs::exists(dir / "p.json"));
}

TEST(Cli, HelpDocumentsExitCodes) {
  const CliRun run = luxplan("--help");
  EXPECT_EQ(run.exitCode, 0);
  EXPECT_THAT(run.output, HasSubstr("Exit codes"));
  EXPECT_THAT(run.output, HasSubstr("2 bad input"));
  EXPECT_THAT(run.output, HasSubstr("4 a read"));
}

}  // namespace

namespace {

// The operator of a small plan (the studio): a first run builds and caches it, a second loads it
// (the same sizes), a corrupted cache is reported and rebuilt.
TEST(Cli, OperatorBuildsThenLoadsItsCache) {
  const fs::path dir = freshDir("operator");
  const std::string studio = std::string(LUXPLAN_SOURCE_DIR) + "/data/studio/studio.luxplan.json";
  const std::string common =
      studio + " --spacing 0.5 --cache " + (dir / "cache").string() + " --json ";
  const CliRun first = luxplan("operator " + common + (dir / "first.json").string());
  ASSERT_EQ(first.exitCode, 0) << first.output;
  const CliRun second = luxplan("operator " + common + (dir / "second.json").string());
  ASSERT_EQ(second.exitCode, 0) << second.output;
  const auto a = nlohmann::json::parse(std::ifstream(dir / "first.json"));
  const auto b = nlohmann::json::parse(std::ifstream(dir / "second.json"));
  EXPECT_FALSE(a["cache"]["hit"].get<bool>());
  EXPECT_TRUE(b["cache"]["hit"].get<bool>()) << b["cache"]["state"];
  EXPECT_EQ(a["operator"]["stored_entries"], b["operator"]["stored_entries"]);
  EXPECT_GT(a["operator"]["candidates"].get<int>(), 0);
  EXPECT_GT(a["operator"]["samples"].get<int>(), 0);
  EXPECT_EQ(a["candidates"]["spacing_m"].get<double>(), 0.5);
  // Damage the cache: the next run says so, rebuilds it and succeeds.
  const fs::path cacheFile = b["cache"]["path"].get<std::string>();
  fs::resize_file(cacheFile, fs::file_size(cacheFile) / 2);
  const CliRun third = luxplan("operator " + common + (dir / "third.json").string());
  ASSERT_EQ(third.exitCode, 0) << third.output;
  EXPECT_NE(third.output.find("truncated"), std::string::npos) << third.output;
  const auto c = nlohmann::json::parse(std::ifstream(dir / "third.json"));
  EXPECT_FALSE(c["cache"]["hit"].get<bool>());
  EXPECT_EQ(c["operator"]["stored_entries"], a["operator"]["stored_entries"]);
}

TEST(Cli, OperatorRejectsABadMountModeWithExitTwo) {
  const fs::path dir = freshDir("operator-bad");
  const std::string studio = std::string(LUXPLAN_SOURCE_DIR) + "/data/studio/studio.luxplan.json";
  const CliRun run =
      luxplan("operator " + studio + " --mount wall --json " + (dir / "out.json").string());
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_NE(run.output.find("\"wall\""), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

}  // namespace

namespace {

// A design written as a layout: `analyze --luminaires layout.json` prints the very table the
// design printed, and the JSON's numbers agree.
TEST(Cli, DesignLayoutReanalysesToTheSameNumbers) {
  const fs::path dir = freshDir("design");
  const std::string studio = std::string(LUXPLAN_SOURCE_DIR) + "/data/studio/studio.luxplan.json";
  const CliRun design = luxplan(
      "design " + studio + " --lights 3 --spacing 0.5 --iterations 200 --chains 2 --cache " +
      (dir / "cache").string() + " --out " + (dir / "layout.json").string() + " --json " +
      (dir / "design.json").string() + " --report-json " + (dir / "report.json").string());
  ASSERT_TRUE(finished(design.exitCode)) << design.output;
  const CliRun check =
      luxplan("analyze " + studio + " --luminaires " + (dir / "layout.json").string() + " --json " +
              (dir / "analyze.json").string());
  ASSERT_TRUE(finished(check.exitCode)) << check.output;
  // The per-room tables are identical.
  ASSERT_FALSE(roomTable(design.output).empty()) << design.output;
  EXPECT_EQ(roomTable(design.output), roomTable(check.output));
  const auto d = readJson(dir / "design.json");
  const auto a = readJson(dir / "analyze.json");
  EXPECT_EQ(design.exitCode, verdictCode(d));
  EXPECT_EQ(check.exitCode, design.exitCode);
  // The design's report describes the designed layout as the re-check analysed it.
  const auto report = readJson(dir / "report.json");
  EXPECT_EQ(report["project"]["command"], "design");
  EXPECT_EQ(report["all_pass"].get<bool>(), design.exitCode == 0);
  ASSERT_EQ(report["rooms"].size(), d["rooms"].size());
  for (std::size_t r = 0; r < d["rooms"].size(); ++r)
    EXPECT_DOUBLE_EQ(report["rooms"][r]["Em_lx"].get<double>(),
                     d["rooms"][r]["Em_lx"].get<double>());
  EXPECT_EQ(report["luminaires"].size(), 3u);
  ASSERT_EQ(d["rooms"].size(), a["rooms"].size());
  for (std::size_t r = 0; r < a["rooms"].size(); ++r)
    EXPECT_DOUBLE_EQ(d["rooms"][r]["Em_lx"].get<double>(), a["rooms"][r]["Em_lx"].get<double>());
  EXPECT_EQ(d["lights"].get<int>(), 3);
  EXPECT_GE(d["normalized_error"].get<double>(), 0.0);
  EXPECT_TRUE(d["seconds"].contains("refinement"));
}

// Design respects glare. A 7 × 5 m office lit by a bright linear luminaire (sample_01, 12,334 lm,
// reference UGR 20.0 endwise): the count search meets Em and U0 with 9 lights, whose worst view
// the forward analysis rates UGR 18.7. Against UGR_L 15 the room is searched again with its
// designs rated for glare by that analysis's observers, and the design that lands has more lights
// and a forward UGR within the limit. Against UGR_L 13 no count the search gives reaches it: the
// design is kept, exits 3 and says the room fails on glare.
TEST(Cli, DesignSearchesAgainARoomThatFailsOnGlare) {
  const fs::path dir = freshDir("design-glare");
  const std::string photometry = std::string(LUXPLAN_SOURCE_DIR) + "/data/photometry/sample_01.ldt";
  auto designWith = [&](int limit) {
    const std::string name = "office-" + std::to_string(limit);
    const fs::path plan = dir / (name + ".plan.json");
    nlohmann::json room = {{"name", "Office"},
                           {"type", "office"},
                           {"target_UGR", limit},
                           {"polygon", {{0, 0}, {7, 0}, {7, 5}, {0, 5}}}};
    const nlohmann::json storey = {{"name", "Ground floor"},
                                   {"rooms", nlohmann::json::array({room})}};
    std::ofstream(plan) << nlohmann::json{{"format", "luxplan-plan"},
                                          {"version", 1},
                                          {"defaults", {{"room_height", 2.8}}},
                                          {"storeys", nlohmann::json::array({storey})}};
    return luxplan("design " + plan.string() + " --lights auto --no-cache --photometry " +
                   photometry + " --json " + (dir / (name + ".json")).string());
  };
  // The lights of each search of the room, as the log gives them ("  Office: 9 lights (passes;
  // ...").
  auto searched = [](const std::string& output) {
    std::vector<int> lights;
    for (std::size_t at = output.find("  Office: "); at != std::string::npos;
         at = output.find("  Office: ", at + 1))
      lights.push_back(std::stoi(output.substr(at + 10)));
    return lights;
  };

  const CliRun met = designWith(15);
  ASSERT_EQ(met.exitCode, 0) << met.output;
  EXPECT_THAT(met.output, HasSubstr("Forward analysis: 0 of 1 rooms pass; failing: Office (UGR"));
  EXPECT_THAT(met.output, HasSubstr("by the last analysis's observers"));
  const std::vector<int> counts = searched(met.output);
  ASSERT_EQ(counts.size(), 2u) << met.output;
  EXPECT_GT(counts[1], counts[0]) << "more lights, each dimmer, lower the glare";
  const auto d = readJson(dir / "office-15.json");
  const auto& office = d["rooms"][0];
  EXPECT_EQ(office["UGR_verdict"], "pass");
  EXPECT_LE(office["UGR_max"].get<double>(), 15.0);
  EXPECT_EQ(d["lights"].get<int>(), counts[1]);

  const CliRun unmet = designWith(13);
  EXPECT_EQ(unmet.exitCode, 3) << unmet.output;
  EXPECT_EQ(searched(unmet.output).front(), counts[0])
      << "glare is first rated by the forward analysis";
  EXPECT_THAT(unmet.output, HasSubstr("over 13; at the most lights"));
  EXPECT_THAT(unmet.output, HasSubstr("no design meets every room: Office (UGR"));
  EXPECT_EQ(readJson(dir / "office-13.json")["rooms"][0]["UGR_verdict"], "fail");
}

// A design sets its large arrays aside in the cache directory while it runs (the operator's
// importance during the forward analyses, their light cache during the search). Where it cannot
// make a file there it keeps them in memory, says so once for each, and designs the same layout.
TEST(Cli, DesignWithNowhereToSetArraysAsideWarnsAndDesignsTheSame) {
  const fs::path dir = freshDir("design-aside");
  const std::string studio = std::string(LUXPLAN_SOURCE_DIR) + "/data/studio/studio.luxplan.json";
  std::ofstream(dir / "a-file") << "x";
  auto designWith = [&](const fs::path& cache, const std::string& name) {
    return luxplan("design " + studio + " --lights auto --no-cache --cache " + cache.string() +
                   " --out " + (dir / (name + ".layout.json")).string());
  };
  const CliRun usual = designWith(dir / "cache", "usual");
  ASSERT_EQ(usual.exitCode, 0) << usual.output;
  EXPECT_THAT(usual.output, Not(HasSubstr("stays in memory")));
  EXPECT_TRUE(fs::is_empty(dir / "cache")) << "the files set aside have no names";
  const CliRun nowhere = designWith(dir / "a-file" / "below", "nowhere");
  ASSERT_EQ(nowhere.exitCode, 0) << nowhere.output;
  for (const char* what : {"the operator's importance stays in memory during the forward analyses: "
                           "cannot create a file in",
                           "the forward analyses' light cache stays in memory during the search: "
                           "cannot create a file in"}) {
    const std::size_t at = nowhere.output.find(what);
    EXPECT_NE(at, std::string::npos) << nowhere.output;
    EXPECT_EQ(nowhere.output.find(what, at + 1), std::string::npos) << "said once";
  }
  std::ifstream a(dir / "usual.layout.json"), b(dir / "nowhere.layout.json");
  const std::string usualLayout((std::istreambuf_iterator<char>(a)),
                                std::istreambuf_iterator<char>());
  const std::string nowhereLayout((std::istreambuf_iterator<char>(b)),
                                  std::istreambuf_iterator<char>());
  EXPECT_FALSE(usualLayout.empty());
  EXPECT_EQ(nowhereLayout, usualLayout);
}

TEST(Cli, DesignRejectsBadCountsAndMethodsWithExitTwo) {
  const std::string studio = std::string(LUXPLAN_SOURCE_DIR) + "/data/studio/studio.luxplan.json";
  const CliRun count = luxplan("design " + studio + " --lights many");
  EXPECT_EQ(count.exitCode, 2);
  EXPECT_NE(count.output.find("\"many\""), std::string::npos) << count.output;
  const CliRun method = luxplan("design " + studio + " --method lin2014");
  EXPECT_EQ(method.exitCode, 2);
  // optimize::parseMethod names the setting; the CLI puts its flag in front.
  EXPECT_THAT(method.output, HasSubstr("--method: \"lin2014\" is not a method: use coverage-sa"));
}

}  // namespace
