// SPDX-License-Identifier: MIT
// Room-local importance against the whole-model solve: builds the transport operator of a model
// twice (ceiling candidates), once with every batch's importance solved on the whole building
// (neighbourhood bound 0) and once room by room at the given bounds, and compares their T entry
// by entry, relative to max(E, 1e-3 × the column's peak) as the operator tests do. Usage:
// locality_bench [MODEL] [--bound B]... [--resolution N] [--importance-tolerance τ] [--solid-angle
// sr]
// [--tolerance t] (the radiosity solves' relative tolerance: both operators carry its error).
// Prints a table and one JSON line.
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "bench_support.h"
#include "luxplan/io/project.h"
#include "luxplan/transport/operator.h"

using namespace luxplan;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Row {
  double bound = 0;
  double seconds = 0, importanceSeconds = 0;
  double worst = 0, mean = 0;  // relative entry differences against the whole-model operator
  std::size_t above = 0;       // entries more than 0.5 % off
  transport::OperatorStats stats;
};

}  // namespace

int main(int argc, char** argv) {
  std::string model = LUXPLAN_BENCH_DEFAULT_MODEL;
  std::vector<double> bounds;
  int resolution = 64;
  transport::OperatorSettings base;
  transport::RadiositySettings radiositySettings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bound" && i + 1 < argc)
      bounds.push_back(std::stod(argv[++i]));
    else if (a == "--importance-tolerance" && i + 1 < argc)
      base.importanceTolerance = std::stod(argv[++i]);
    else if (a == "--solid-angle" && i + 1 < argc)
      base.solidAngle = std::stod(argv[++i]);
    else if (a == "--tolerance" && i + 1 < argc)
      radiositySettings.tolerance = std::stod(argv[++i]);
    else if (a == "--resolution" && i + 1 < argc)
      resolution = std::stoi(argv[++i]);
    else
      model = a;
  }
  if (bounds.empty()) bounds = {transport::OperatorSettings{}.neighbourhoodBound};
  Diagnostics diagnostics;
  io::Project project = io::loadProject(model, io::LoadOptions{}, diagnostics);
  bench::ensureLuminaires(project.scene);
  const Scene& scene = project.scene;
  const transport::RayCaster caster(scene);
  const std::vector<transport::GatherPoint> samples =
      bench::gridSamples(project, caster, diagnostics);
  transport::CandidateLuminaire luminaire;
  luminaire.photometry = scene.luminaires.front().photometry;
  transport::CandidateSettings cs;
  cs.resolution = resolution;
  const transport::CandidateSet candidates =
      transport::makeCandidates(scene, caster, cs, Progress::none());
  const transport::RadiosityModel radiosity(scene, caster, radiositySettings, Progress::none());
  fmt::print(stderr, "locality: {} rooms, {} samples, {} candidates; whole-model operator ...\n",
             scene.rooms.size(), samples.size(), candidates.size());

  auto build = [&](double bound) {
    transport::OperatorSettings settings = base;
    settings.neighbourhoodBound = bound;
    return transport::TransportOperator(radiosity, samples, candidates, luminaire, settings,
                                        Progress::none());
  };
  auto t = Clock::now();
  const transport::TransportOperator whole = build(0);
  Row reference;
  reference.seconds = since(t);
  reference.importanceSeconds = whole.stats().importanceSeconds;
  reference.stats = whole.stats();
  const Eigen::MatrixXd exact = whole.matrix().dense();

  std::vector<Row> rows;
  for (double bound : bounds) {
    fmt::print(stderr, "locality: bound {:g} ...\n", bound);
    Row row;
    row.bound = bound;
    t = Clock::now();
    const transport::TransportOperator local = build(bound);
    row.seconds = since(t);
    row.importanceSeconds = local.stats().importanceSeconds;
    row.stats = local.stats();
    const Eigen::MatrixXd T = local.matrix().dense();
    double sum = 0;
    std::size_t count = 0;
    for (Eigen::Index c = 0; c < T.cols(); ++c) {
      const double peak = exact.col(c).cwiseAbs().maxCoeff();
      if (!(peak > 0)) continue;
      for (Eigen::Index s = 0; s < T.rows(); ++s) {
        if (exact(s, c) == 0 && T(s, c) == 0) continue;  // outside the stored blocks
        const double d =
            std::abs(T(s, c) - exact(s, c)) / std::max(std::abs(exact(s, c)), 1e-3 * peak);
        row.worst = std::max(row.worst, d);
        row.above += d > 5e-3 ? 1 : 0;
        sum += d;
        ++count;
      }
    }
    row.mean = count > 0 ? sum / static_cast<double>(count) : 0;
    rows.push_back(row);
  }

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  fmt::print("locality benchmark: {} ({} rooms, {} samples, {} candidates, {} nodes)\n", model,
             scene.rooms.size(), samples.size(), candidates.size(),
             radiosity.hierarchy().nodes().size());
  fmt::print("{:<12}{:>10}{:>10}{:>12}{:>12}{:>10}{:>12}{:>12}{:>12}\n", "bound", "total s",
             "imp s", "rooms mean", "rooms max", "left max", "worst rel", "mean rel", "> 0.5 %");
  fmt::print("{:<12}{:>10.2f}{:>10.2f}{:>12}{:>12}{:>10}{:>12}{:>12}{:>12}\n", "whole",
             reference.seconds, reference.importanceSeconds, "-", "-", "-", "-", "-", "-");
  for (const Row& r : rows)
    fmt::print("{:<12g}{:>10.2f}{:>10.2f}{:>12.1f}{:>12}{:>10.1e}{:>12.2e}{:>12.2e}{:>12}\n",
               r.bound, r.seconds, r.importanceSeconds, r.stats.neighbourhoodRoomsMean,
               r.stats.neighbourhoodRoomsMost, r.stats.leavingStoredMost, r.worst, r.mean, r.above);
  std::string json = fmt::format(
      "{{\"benchmark\":\"locality\",\"model\":\"{}\",\"rooms\":{},\"samples\":{},\"candidates\":{},"
      "\"whole_seconds\":{:.3f},\"whole_importance_seconds\":{:.3f},\"peak_mib\":{:.0f},\"bounds\":"
      "[",
      model, scene.rooms.size(), samples.size(), candidates.size(), reference.seconds,
      reference.importanceSeconds, static_cast<double>(usage.ru_maxrss) / 1024.0);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    json += fmt::format(
        "{}{{\"bound\":{},\"seconds\":{:.3f},\"importance_seconds\":{:.3f},\"rooms_mean\":{:.2f},"
        "\"rooms_max\":{},"
        "\"leaving_stored_max\":{:.3e},\"worst_relative\":{:.4e},\"mean_relative\":{:.4e},"
        "\"entries_above_0_5pct\":{}}}",
        i ? "," : "", r.bound, r.seconds, r.importanceSeconds, r.stats.neighbourhoodRoomsMean,
        r.stats.neighbourhoodRoomsMost, r.stats.leavingStoredMost, r.worst, r.mean, r.above);
  }
  fmt::print("{}]}}\n", json);
  return 0;
}
