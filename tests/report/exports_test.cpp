// SPDX-License-Identifier: MIT
#include "luxplan/report/exports.h"

#include <gtest/gtest.h>

#include <sstream>

#include "report_fixture.h"

namespace luxplan::report {
namespace {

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
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

TEST(Exports, CsvRowsCarryTheJsonNumbersExactly) {
  Report report = testing::sampleReport();
  report.rooms[1].name = "Store \"B\", north";  // quoting
  const nlohmann::json doc = reportJson(report);
  std::istringstream csv(roomsCsv(report));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = csvFields(line);
  std::size_t row = 0;
  while (std::getline(csv, line)) {
    const auto fields = csvFields(line);
    ASSERT_EQ(fields.size(), header.size());
    const nlohmann::json& room = doc["rooms"][row++];
    auto column = [&](const std::string& name) {
      const auto it = std::find(header.begin(), header.end(), name);
      EXPECT_NE(it, header.end()) << name;
      return fields[static_cast<std::size_t>(it - header.begin())];
    };
    EXPECT_EQ(column("room"), room["name"].get<std::string>());
    for (const char* key :
         {"area_m2", "Em_lx", "Emin_lx", "Emax_lx", "U0", "target_Em_lx", "target_U0"})
      EXPECT_EQ(std::stod(column(key)), room[key].get<double>()) << key;
    EXPECT_EQ(std::stod(column("E_wall_lx")), room["walls"]["E_lx"].get<double>());
    EXPECT_EQ(std::stod(column("U0_ceiling")), room["ceiling"]["U0"].get<double>());
    EXPECT_EQ(column("pass"), room["pass"].get<bool>() ? "true" : "false");
    EXPECT_EQ(column("requirement_source"), room["requirement"]["source"].get<std::string>());
  }
  EXPECT_EQ(row, 2u);
  EXPECT_FALSE(doc["all_pass"].get<bool>());
}

TEST(Exports, JsonRoomsHaveTheKeysOfAnalyzeAndThePoints) {
  const Report report = testing::sampleReport();
  const nlohmann::json room = roomJson(report.rooms[0], false);
  for (const char* key :
       {"name", "storey", "type", "area_m2", "points", "Em_lx", "Emin_lx", "Emax_lx", "U0",
        "target_Em_lx", "target_U0", "pass", "requirement", "grid"})
    EXPECT_TRUE(room.contains(key)) << key;
  EXPECT_FALSE(room["grid"].contains("points_xyz_E"));
  const nlohmann::json full = reportJson(report)["rooms"][0];
  ASSERT_EQ(full["grid"]["points_xyz_E"].size(), 60u);
  EXPECT_DOUBLE_EQ(full["grid"]["points_xyz_E"][0][3].get<double>(),
                   report.rooms[0].grid.points[0].illuminance);
}

// Each type carries its CIE 190 reference UGR as numbers, or a note where the table does not
// apply: never a null.
TEST(Exports, LuminaireTypesCarryTheirReferenceUgr) {
  const nlohmann::json types = reportJson(testing::sampleReport())["luminaire_types"];
  ASSERT_EQ(types.size(), 2u);
  EXPECT_DOUBLE_EQ(types[0]["ugr_4Hx8H"]["crosswise"].get<double>(), 22.4);
  EXPECT_DOUBLE_EQ(types[0]["ugr_4Hx8H"]["endwise"].get<double>(), 22.4);
  EXPECT_FALSE(types[0].contains("ugr_note"));
  EXPECT_FALSE(types[1].contains("ugr_4Hx8H"));
  EXPECT_EQ(types[1]["ugr_note"].get<std::string>(), "the file gives no luminous area");
}

// Ra in the JSON (the verdict always, the numbers where known) and in the CSV.
TEST(Exports, RoomsCarryTheirColourRendering) {
  Report report = testing::sampleReport();
  report.rooms[0].colourRenderingRequired = 80;
  report.rooms[0].colourRenderingLowest = 82;
  report.rooms[0].colourRenderingVerdict = "pass";
  report.rooms[1].colourRenderingRequired = 80;
  report.rooms[1].colourRenderingUnknown = 2;
  report.rooms[1].colourRenderingVerdict = "unknown";
  const nlohmann::json rooms = reportJson(report)["rooms"];
  EXPECT_EQ(rooms[0]["Ra_verdict"], "pass");
  EXPECT_DOUBLE_EQ(rooms[0]["Ra_min"].get<double>(), 82);
  EXPECT_DOUBLE_EQ(rooms[0]["Ra_required"].get<double>(), 80);
  EXPECT_EQ(rooms[1]["Ra_verdict"], "unknown");
  EXPECT_FALSE(rooms[1].contains("Ra_min"));
  EXPECT_EQ(rooms[1]["Ra_unknown_luminaires"], 2);
  const std::string csv = roomsCsv(report);
  EXPECT_NE(
      csv.find(
          ",target_Ra,Ra_min,Ra_verdict,UGR_limit,UGR_max,UGR_verdict,Ez_lx,Ez_U0,modelling,pass,"),
      std::string::npos);
  EXPECT_NE(csv.find(",80,82,pass,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",80,,unknown,"), std::string::npos) << csv;
}

TEST(Exports, PointsCsvHasOneRowPerGridPoint) {
  const Report report = testing::sampleReport();
  const std::string csv = pointsCsv(report);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 120);
  EXPECT_EQ(csv.rfind("room,iu,iv,x_m,y_m,z_m,E_lx\n", 0), 0u);
}

}  // namespace
}  // namespace luxplan::report
