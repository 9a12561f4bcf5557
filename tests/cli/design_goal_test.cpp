// SPDX-License-Identifier: MIT
// The design's goals other than room targets, through the CLI on the studio: a painted goal
// (--goal-paint) lands each region on its lux, a goal layout's forward illuminance (--goal-from)
// is met by a layout of fewer lights, joint refinement improves on the coarse layout, and the
// convergence curve (--curve) is the run's own record.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"

namespace {

namespace fs = std::filesystem;

using namespace cli_support;

const std::string kStudio = std::string(LUXPLAN_SOURCE_DIR) + "/data/studio/";
// Free-hanging candidates every 0.5 m (746 cells) and short annealing: seconds, not minutes.
const std::string kSmallDesign =
    " --mount free --spacing 0.5 --iterations 300 --chains 2 --no-cache -q";

// The rows of a CSV file after its header, which must be `header`, each split at its commas.
std::vector<std::vector<std::string>> readCsv(const fs::path& file, const std::string& header) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, header) << file;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<std::string> row;
    for (std::string cell; std::getline(fields, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

struct CurveRow {
  std::string stage;
  int step = 0;
  double error = 0;
};

std::vector<CurveRow> readCurve(const fs::path& file) {
  std::vector<CurveRow> rows;
  for (const auto& cell : readCsv(file, "stage,step,best_normalized_error")) {
    EXPECT_EQ(cell.size(), 3u);
    rows.push_back({cell.at(0), std::stoi(cell.at(1)), std::stod(cell.at(2))});
  }
  return rows;
}

// The curve of a run: `iterations` coarse steps, then one per refinement evaluation, each
// stage numbered from 1 and never rising (each row is the best so far); the refinement starts
// from the coarse layout's error, and both stages end on the errors the JSON reports.
void expectCurveOfRun(const std::vector<CurveRow>& rows, const nlohmann::json& result) {
  const auto iterations = result["iterations"].get<std::size_t>();
  const auto evaluations = result["refine_evaluations"].get<std::size_t>();
  ASSERT_EQ(rows.size(), iterations + evaluations);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool coarse = i < iterations;
    EXPECT_EQ(rows[i].stage, coarse ? "coarse" : "refinement") << "row " << i;
    EXPECT_EQ(rows[i].step, static_cast<int>(coarse ? i + 1 : i - iterations + 1)) << "row " << i;
    if (i > 0 && i != iterations) {
      EXPECT_LE(rows[i].error, rows[i - 1].error) << "row " << i << " rises";
    }
  }
  const double coarseEnd = rows[iterations - 1].error;
  // Six significant digits in the CSV.
  EXPECT_NEAR(coarseEnd, result["normalized_error_coarse"].get<double>(), 1e-5 * coarseEnd);
  EXPECT_NEAR(rows[iterations].error, coarseEnd, 1e-5 * coarseEnd);
  EXPECT_LT(rows.back().error, coarseEnd) << "the refinement did not improve on the coarse layout";
}

// Each work-plane point of `points` (the CSV of analyze --report-points): room, x, y and lx.
struct Point {
  std::string room;
  double x = 0, y = 0, lx = 0;
};

std::vector<Point> readPoints(const fs::path& file) {
  std::vector<Point> points;
  for (const auto& cell : readCsv(file, "room,iu,iv,x_m,y_m,z_m,E_lx")) {
    EXPECT_EQ(cell.size(), 7u);
    points.push_back(
        {cell.at(0), std::stod(cell.at(3)), std::stod(cell.at(4)), std::stod(cell.at(6))});
  }
  return points;
}

// data/studio/studio.paint.json asks for 100 lx in the sleeping area and 200 lx in the living
// area and ignores the rest. Two free-hanging lights: the forward analysis of the layout the
// design writes gives each painted area its lux on average (measured: 98.1 and 202.1 lx).
TEST(DesignGoal, PaintedRegionsGetTheirLuxAndTheCurveRecordsTheRun) {
  const fs::path dir = freshDir("design-goal-paint");
  const CliRun design = luxplan(
      "design " + kStudio + "studio.luxplan.json --goal-paint " + kStudio +
      "studio.paint.json --lights 2" + kSmallDesign + " --out " + (dir / "layout.json").string() +
      " --json " + (dir / "design.json").string() + " --curve " + (dir / "curve.csv").string());
  // The rooms' own targets are not the goal: they may fail (exit 3), and every output is written.
  ASSERT_TRUE(design.exitCode == 0 || design.exitCode == 3) << design.output;
  const nlohmann::json result = readJson(dir / "design.json");
  EXPECT_EQ(result["goal"], "painted: " + kStudio + "studio.paint.json");
  EXPECT_EQ(result["luminaires"].size(), 2u);
  expectCurveOfRun(readCurve(dir / "curve.csv"), result);

  const CliRun check = luxplan("analyze " + kStudio + "studio.luxplan.json --luminaires " +
                               (dir / "layout.json").string() + " -q --report-points " +
                               (dir / "points.csv").string());
  ASSERT_TRUE(check.exitCode == 0 || check.exitCode == 3) << check.output;
  struct Region {
    double x0, y0, x1, y1, lx;
    double sum = 0;
    int points = 0;
  };
  std::vector<Region> regions = {{0.0, 2.4, 2.7, 6.0, 100}, {3.3, 0.0, 7.5, 3.4, 200}};
  for (const Point& p : readPoints(dir / "points.csv"))
    for (Region& r : regions)
      if (p.room == "\"Studio\"" && p.x >= r.x0 && p.x <= r.x1 && p.y >= r.y0 && p.y <= r.y1) {
        r.sum += p.lx;
        ++r.points;
      }
  for (const Region& r : regions) {
    ASSERT_GE(r.points, 10) << "the region of " << r.lx << " lx holds too few grid points";
    EXPECT_NEAR(r.sum / r.points, r.lx, 0.05 * r.lx) << "the region painted " << r.lx << " lx";
  }
}

// The goal is the forward illuminance of the studio's own six-light layout; three lights,
// refined jointly (positions and outputs by Nelder-Mead), give each room the goal layout's Em
// (measured: 271.0 vs 270.3 lx in the studio, 501.6 vs 518.4 lx in the bathroom).
TEST(DesignGoal, GoalLayoutIsMetByFewerLightsRefinedJointly) {
  const fs::path dir = freshDir("design-goal-from");
  const CliRun design =
      luxplan("design " + kStudio + "studio.luxplan.json --goal-from " + kStudio +
              "studio.luminaires.json --lights 3 --refinement joint" + kSmallDesign + " --out " +
              (dir / "layout.json").string() + " --json " + (dir / "design.json").string() +
              " --curve " + (dir / "curve.csv").string());
  ASSERT_TRUE(design.exitCode == 0 || design.exitCode == 3) << design.output;
  const nlohmann::json result = readJson(dir / "design.json");
  EXPECT_EQ(result["refinement"], "joint");
  EXPECT_EQ(result["goal"], "illuminance of " + kStudio + "studio.luminaires.json");
  EXPECT_EQ(result["luminaires"].size(), 3u);
  expectCurveOfRun(readCurve(dir / "curve.csv"), result);

  const auto roomEm = [&](const std::string& luminaires, const std::string& name) {
    const fs::path json = dir / (name + ".json");
    const CliRun run = luxplan("analyze " + kStudio + "studio.luxplan.json --luminaires " +
                               luminaires + " -q --json " + json.string());
    EXPECT_TRUE(run.exitCode == 0 || run.exitCode == 3) << run.output;
    std::map<std::string, double> em;
    const nlohmann::json doc = readJson(json);
    for (const auto& room : doc["rooms"])
      em[room["name"].get<std::string>()] = room["Em_lx"].get<double>();
    return em;
  };
  const auto goal = roomEm(kStudio + "studio.luminaires.json", "goal");
  const auto designed = roomEm((dir / "layout.json").string(), "designed");
  ASSERT_EQ(goal.size(), 2u);
  ASSERT_EQ(designed.size(), 2u);
  for (const auto& [room, em] : goal) EXPECT_NEAR(designed.at(room), em, 0.05 * em) << room;
}

}  // namespace
