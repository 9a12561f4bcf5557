// SPDX-License-Identifier: MIT
// The compliance report from the command line: PDF text layer = JSON = CSV, exit codes 0 and 3,
// and the wall and ceiling illuminance against closed form.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "cli_support.h"

namespace {

namespace fs = std::filesystem;

using namespace cli_support;

std::string fixed(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        field += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field), field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

const std::string kData = std::string(LUXPLAN_SOURCE_DIR) + "/data/apartment/";
const char* const kApartmentRooms[] = {"Living room",     "Kitchen", "Main bedroom", "Hallway",
                                       "Children's room", "Study",   "Bathroom",     "WC",
                                       "Utility room"};

// The shipped apartment with every room's targets overridden: `failing` (if any) asks for far
// more light than it gets, the others for almost none.
fs::path apartmentProject(const fs::path& dir, const std::string& failing) {
  nlohmann::json rooms = nlohmann::json::array();
  for (const char* name : kApartmentRooms)
    rooms.push_back({{"name", name},
                     {"target_Em", name == failing ? 50000.0 : 1.0},
                     {"target_U0", 0.0},
                     {"target_UGR", 40.0}});
  const nlohmann::json project = {{"format", "luxplan-project"},
                                  {"version", 1},
                                  {"name", "Apartment (overrides)"},
                                  {"geometry", {{"file", kData + "apartment.plan.json"}}},
                                  {"luminaires", kData + "apartment.luminaires.json"},
                                  {"rooms", rooms},
                                  {"settings", {{"maintenance_factor", 0.8}}}};
  const fs::path file = dir / (failing.empty() ? "pass.luxplan.json" : "fail.luxplan.json");
  std::ofstream(file) << project.dump(2);
  return file;
}

// The summary table of the PDF's text layer: for each room, the words after its type column.
std::map<std::string, std::vector<std::string>> summaryRows(const std::string& text,
                                                            const nlohmann::json& rooms) {
  const std::size_t from = text.find("Summary");
  const std::size_t to = text.find('\f', from);
  std::istringstream in(text.substr(from, to - from));
  std::map<std::string, std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);)
    for (const auto& room : rooms) {
      const std::string name = room["name"], type = " " + room["type"].get<std::string>() + " ";
      if (line.rfind(name + " ", 0) == 0 && line.find(type) != std::string::npos)
        rows[name] = words(line.substr(line.find(type) + type.size()));
    }
  return rows;
}

TEST(ReportCli, PdfCsvAndJsonAgreeAndAPassingProjectExitsZero) {
  if (std::string(LUXPLAN_PDFTOTEXT).empty())
    GTEST_SKIP() << "pdftotext (poppler-utils) is not installed";
  const fs::path dir = freshDir("pass");
  const fs::path project = apartmentProject(dir, "");
  const CliRun run = luxplan(
      "analyze " + project.string() + " --json " + (dir / "analyze.json").string() + " --report " +
      (dir / "r.pdf").string() + " --report-json " + (dir / "r.json").string() + " --report-csv " +
      (dir / "r.csv").string() + " --report-points " + (dir / "points.csv").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const nlohmann::json doc = readJson(dir / "r.json");
  const nlohmann::json& rooms = doc["rooms"];
  ASSERT_EQ(rooms.size(), 9u);
  EXPECT_TRUE(doc["all_pass"].get<bool>());
  EXPECT_EQ(doc["project"]["edition"], "EN 12464-1:2021");

  // The report's rooms carry every key `analyze --json` writes, with the same values.
  const nlohmann::json analyzed = readJson(dir / "analyze.json")["rooms"];
  ASSERT_EQ(analyzed.size(), rooms.size());
  for (std::size_t r = 0; r < rooms.size(); ++r)
    for (const auto& [key, value] : analyzed[r].items()) {
      ASSERT_TRUE(rooms[r].contains(key)) << key;
      if (key != "grid") {
        EXPECT_EQ(rooms[r][key], value) << key;
      }
    }
  for (const auto& room : rooms) {
    EXPECT_TRUE(room["requirement"].contains("source"));
    EXPECT_EQ(room["grid"]["points_xyz_E"].size(), room["points"].get<std::size_t>());
  }

  // The PDF's summary prints each room's numbers rounded: area 0.1 m², lx to 1, U0 to 0.01.
  const CliRun text =
      shell(std::string(LUXPLAN_PDFTOTEXT) + " -layout " + (dir / "r.pdf").string() + " -");
  ASSERT_EQ(text.exitCode, 0) << text.output;
  const auto rows = summaryRows(text.output, rooms);
  ASSERT_EQ(rows.size(), rooms.size()) << text.output.substr(0, 3000);
  for (const auto& room : rooms) {
    const std::vector<std::string>& w = rows.at(room["name"]);
    ASSERT_GE(w.size(), 8u) << room["name"];
    EXPECT_EQ(w[0], fixed(room["area_m2"], 1)) << room["name"];
    EXPECT_EQ(w[1], fixed(room["target_Em_lx"], 0)) << room["name"];
    EXPECT_EQ(w[2], fixed(room["target_U0"], 2)) << room["name"];
    EXPECT_EQ(w[3], fixed(room["Em_lx"], 0)) << room["name"];
    EXPECT_EQ(w[4], fixed(room["Emin_lx"], 0)) << room["name"];
    EXPECT_EQ(w[5], fixed(room["U0"], 2)) << room["name"];
    EXPECT_EQ(w.back(), room["pass"].get<bool>() ? "pass" : "FAIL") << room["name"];
  }
  // Each room's own page gives its Em and Emax too.
  for (const auto& room : rooms)
    EXPECT_NE(text.output.find("Em " + fixed(room["Em_lx"], 0) + " lx (pass), Emin " +
                               fixed(room["Emin_lx"], 0) + " lx, Emax " +
                               fixed(room["Emax_lx"], 0) + " lx"),
              std::string::npos)
        << room["name"];

  // The CSV rows carry the JSON's numbers exactly (shortest round-trip text).
  std::ifstream csv(dir / "r.csv");
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = csvFields(line);
  for (const auto& room : rooms) {
    ASSERT_TRUE(std::getline(csv, line));
    const std::vector<std::string> f = csvFields(line);
    ASSERT_EQ(f.size(), header.size());
    std::map<std::string, std::string> field;
    for (std::size_t k = 0; k < f.size(); ++k) field[header[k]] = f[k];
    EXPECT_EQ(field["room"], room["name"].get<std::string>());
    for (const char* key :
         {"area_m2", "Em_lx", "Emin_lx", "Emax_lx", "U0", "target_Em_lx", "target_U0"})
      EXPECT_EQ(std::stod(field[key]), room[key].get<double>()) << key << " of " << room["name"];
    EXPECT_EQ(field["pass"], "true");
  }
  // UGR by the observer method: every room rated (L_b from the interreflections), within the
  // 40 the project asks for, its worst observer at eye height (1.2 m above the room's floor,
  // which lies the work-plane height below the work plane) inside the room's grid.
  for (const auto& room : rooms) {
    SCOPED_TRACE(room["name"].get<std::string>());
    EXPECT_EQ(room["UGR_verdict"], "pass");
    EXPECT_DOUBLE_EQ(room["UGR_limit"].get<double>(), 40);
    const double ugr = room["UGR_max"].get<double>();
    EXPECT_TRUE(std::isfinite(ugr) && ugr >= 0 && ugr < 40) << ugr;
    EXPECT_GE(room["UGR_observers"].get<int>(), 4);
    const auto& eye = room["UGR_observer"]["eye_m"];
    const double floor = room["grid"]["workplane_z_m"].get<double>() -
                         room["grid"]["workplane_height_m"].get<double>();
    EXPECT_NEAR(eye[2].get<double>() - floor, 1.2, 1e-9);
    double xMin = 1e9, xMax = -1e9, yMin = 1e9, yMax = -1e9;
    for (const auto& p : room["grid"]["points_xyz_E"]) {
      xMin = std::min(xMin, p[0].get<double>()), xMax = std::max(xMax, p[0].get<double>());
      yMin = std::min(yMin, p[1].get<double>()), yMax = std::max(yMax, p[1].get<double>());
    }
    EXPECT_TRUE(eye[0].get<double>() >= xMin && eye[0].get<double>() <= xMax &&
                eye[1].get<double>() >= yMin && eye[1].get<double>() <= yMax);
    // Cylindrical illuminance at the same eyes (one per four views), lit, with its ratio to the
    // horizontal illuminance there; no room asks for an Ēz, so none is judged.
    EXPECT_EQ(room["Ez_points"].get<std::size_t>() * 4, room["UGR_observers"].get<std::size_t>());
    EXPECT_GT(room["Ez_lx"].get<double>(), 0);
    EXPECT_NEAR(room["modelling"].get<double>(),
                room["Ez_lx"].get<double>() / room["Eh_eye_lx"].get<double>(), 1e-12);
    EXPECT_EQ(room["Ez_verdict"], "not required");
  }
  // One row per grid point in --report-points.
  std::size_t points = 0;
  for (const auto& room : rooms) points += room["points"].get<std::size_t>();
  std::ifstream pointsCsv(dir / "points.csv");
  std::size_t lines = 0;
  for (std::string l; std::getline(pointsCsv, l);) ++lines;
  EXPECT_EQ(lines, points + 1);
}

TEST(ReportCli, AFailingRoomExitsThreeAndIsMarkedFail) {
  if (std::string(LUXPLAN_PDFTOTEXT).empty())
    GTEST_SKIP() << "pdftotext (poppler-utils) is not installed";
  const fs::path dir = freshDir("fail");
  const fs::path project = apartmentProject(dir, "Kitchen");
  const CliRun run =
      luxplan("analyze " + project.string() + " --direct-only --report " +
              (dir / "r.pdf").string() + " --report-json " + (dir / "r.json").string());
  ASSERT_EQ(run.exitCode, 3) << run.output;
  const nlohmann::json doc = readJson(dir / "r.json");
  EXPECT_FALSE(doc["all_pass"].get<bool>());
  for (const auto& room : doc["rooms"]) {
    EXPECT_EQ(room["pass"].get<bool>(), room["name"] != "Kitchen") << room["name"];
    // Direct light only: no L_b, so no rating; unknown, with the reason, and not a failure.
    EXPECT_EQ(room["UGR_verdict"], "unknown");
    EXPECT_FALSE(room.contains("UGR_max"));
    EXPECT_NE(room["UGR_note"].get<std::string>().find("analyse with interreflections"),
              std::string::npos);
  }
  const CliRun text =
      shell(std::string(LUXPLAN_PDFTOTEXT) + " -layout " + (dir / "r.pdf").string() + " -");
  const auto rows = summaryRows(text.output, doc["rooms"]);
  ASSERT_EQ(rows.size(), 9u);
  for (const auto& [name, w] : rows)
    EXPECT_EQ(w.back(), name == "Kitchen" ? "FAIL" : "pass") << name;
  EXPECT_NE(text.output.find("Verdict: FAIL"), std::string::npos);
}

TEST(ReportCli, BadInputWritesNoReport) {
  const fs::path dir = freshDir("bad");
  std::ofstream(dir / "lum.json") << "{\"luminaires\": [{\"id\": \"L\", \"position\": [1, 2]}]}";
  const CliRun run = luxplan("analyze " + kData + "apartment.luxplan.json -l " +
                             (dir / "lum.json").string() + " --report " + (dir / "r.pdf").string() +
                             " --report-json " + (dir / "r.json").string());
  EXPECT_EQ(run.exitCode, 2) << run.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  const CliRun missing = luxplan("analyze " + kData + "apartment.luxplan.json --report " +
                                 (dir / "no/r.pdf").string());
  EXPECT_EQ(missing.exitCode, 2);
}

TEST(ReportCli, HelpDocumentsExitCodeThree) {
  const CliRun help = luxplan("--help");
  EXPECT_NE(help.output.find("3 analyze or design"), std::string::npos) << help.output;
  const CliRun analyze = luxplan("analyze --help");
  EXPECT_NE(analyze.output.find("--report-json"), std::string::npos);
  EXPECT_NE(analyze.output.find("3 when any room fails"), std::string::npos);
}

// An isotropic source of flux Φ at the centre of a closed 4 m × 3 m × 2.5 m office. A face sees
// the source under the solid angle Ω, so it receives the direct flux Φ Ω / 4π: the ceiling
// (half-sides a, b at distance d on its axis) Ω = 4 asin(ab / sqrt((a² + d²)(b² + d²))), the
// four walls together 4π − 2 Ω_ceiling.
struct Box {
  static constexpr double kFlux = 10000, kA = 2.0, kB = 1.5, kD = 1.25;
  static double ceilingSolidAngle() {
    return 4 * std::asin(kA * kB / std::sqrt((kA * kA + kD * kD) * (kB * kB + kD * kD)));
  }
  static double wallDirect() {
    return kFlux * (4 * std::numbers::pi - 2 * ceilingSolidAngle()) / (4 * std::numbers::pi) /
           (2 * (4 + 3) * 2.5);
  }
  static double ceilingDirect() {
    return kFlux * ceilingSolidAngle() / (4 * std::numbers::pi) / 12.0;
  }
};

void writeBox(const fs::path& dir, double reflectance, const std::string& extraRoomKeys) {
  std::ofstream(dir / "box.plan.json") << R"({"format": "luxplan-plan", "version": 1, "unit": "m",
    "materials": {"paint": {"reflectance": )"
                                       << reflectance << R"(}},
    "defaults": {"room_height": 2.5, "materials": {"floor": "paint", "walls": "paint", "ceiling": "paint"}},
    "storeys": [{"name": "Ground", "elevation": 0, "rooms": [
      {"name": "Box", "type": "office", "polygon": [[0, 0], [4, 0], [4, 3], [0, 3]])"
                                       << extraRoomKeys << R"(}]}]})";
  std::ofstream(dir / "lum.json") << R"({"luminaires": [{"id": "P", "position": [2, 1.5, 1.25],
      "photometry": "isotropic", "flux_lm": 10000}]})";
}

TEST(ReportCli, WallAndCeilingIlluminanceMatchTheFluxFractionOfAPointSource) {
  const fs::path dir = freshDir("box");
  writeBox(dir, 0.02, "");
  const std::string common = "analyze " + (dir / "box.plan.json").string() + " -l " +
                             (dir / "lum.json").string() + " --maintenance-factor 1 --report-json ";
  // Direct light only: points on the faces; the midpoint rule over pieces of ≤ 0.53 m is within
  // 0.2 % for this smooth field, so 0.5 % is the tolerance.
  const CliRun direct = luxplan(common + (dir / "direct.json").string() + " --direct-only");
  ASSERT_TRUE(direct.exitCode == 0 || direct.exitCode == 3) << direct.output;
  const nlohmann::json d = readJson(dir / "direct.json")["rooms"][0];
  EXPECT_NEAR(d["walls"]["E_lx"].get<double>(), Box::wallDirect(), 5e-3 * Box::wallDirect());
  EXPECT_NEAR(d["ceiling"]["E_lx"].get<double>(), Box::ceilingDirect(),
              5e-3 * Box::ceilingDirect());
  EXPECT_NEAR(d["walls"]["area_m2"].get<double>(), 35.0, 1e-9);
  EXPECT_NEAR(d["ceiling"]["area_m2"].get<double>(), 12.0, 1e-9);
  EXPECT_TRUE(d["walls"]["checked"].get<bool>());

  // With interreflections (ρ = 0.02): radiosity patches, direct part plus the integrating-sphere
  // estimate ρΦ / (A (1 − ρ)) of the reflected light, A = 59 m² (2 % of the total; the estimate
  // is itself uncertain by a few tens of % in a box, hence 1.5 %).
  const CliRun full = luxplan(common + (dir / "full.json").string());
  ASSERT_TRUE(full.exitCode == 0 || full.exitCode == 3) << full.output;
  const nlohmann::json f = readJson(dir / "full.json")["rooms"][0];
  const double indirect = 0.02 * Box::kFlux / (59.0 * 0.98);
  EXPECT_NEAR(f["walls"]["E_lx"].get<double>(), Box::wallDirect() + indirect,
              0.015 * Box::wallDirect());
  EXPECT_NEAR(f["ceiling"]["E_lx"].get<double>(), Box::ceilingDirect() + indirect,
              0.015 * Box::ceilingDirect());
  EXPECT_NEAR(f["walls"]["area_m2"].get<double>(), 35.0, 1e-6);
}

TEST(ReportCli, TooDarkWallsFailTheRoomWithThe2021EditionOnly) {
  const fs::path dir = freshDir("box-walls");
  // Work-plane targets met by any light; the walls asked for far more than they get.
  writeBox(dir, 0.5, R"(, "target_Em": 1, "target_U0": 0.01, "target_E_wall": 5000)");
  const std::string common = "analyze " + (dir / "box.plan.json").string() + " -l " +
                             (dir / "lum.json").string() + " --direct-only --report-json ";
  const CliRun y2021 = luxplan(common + (dir / "2021.json").string());
  EXPECT_EQ(y2021.exitCode, 3) << y2021.output;
  const nlohmann::json a = readJson(dir / "2021.json")["rooms"][0];
  EXPECT_TRUE(a["pass_Em"].get<bool>());
  EXPECT_FALSE(a["walls"]["pass"].get<bool>());
  EXPECT_TRUE(a["ceiling"]["pass"].get<bool>());
  EXPECT_FALSE(a["pass"].get<bool>());
  const CliRun y2011 =
      luxplan(common + (dir / "2011.json").string() + " --grid-rule EN12464-1:2011");
  EXPECT_EQ(y2011.exitCode, 0) << y2011.output;
  EXPECT_FALSE(readJson(dir / "2011.json")["rooms"][0]["walls"]["checked"].get<bool>());
}

}  // namespace
