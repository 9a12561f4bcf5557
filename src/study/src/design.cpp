// SPDX-License-Identifier: MIT
#include "luxplan/study/design.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "luxplan/compliance/statistics.h"
#include "luxplan/core/error.h"
#include "luxplan/io/json_file.h"
#include "luxplan/transport/direct_light.h"

namespace luxplan::study {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Computed illuminance (no maintenance factor) of `luminaires` at the samples: direct plus
// interreflections on the study's radiosity model, as `analyze` computes them.
Eigen::VectorXd forwardIlluminance(OperatorStudy& study, const std::vector<Luminaire>& luminaires,
                                   Progress& progress) {
  std::vector<transport::SamplePoint> points;
  for (const auto& s : study.samples) points.push_back({s.position, s.normal});
  const std::vector<double> direct =
      transport::directIlluminance(luminaires, points, *study.caster, progress);
  study.model->buildLinks(progress);
  const std::vector<double> indirect =
      transport::solveAndGatherForLight(
          *study.model, transport::patchDirectIrradiance(*study.model, luminaires, progress),
          study.samples, direct, progress)
          .irradiance;
  Eigen::VectorXd e(static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k)
    e[static_cast<Eigen::Index>(k)] = direct[k] + indirect[k];
  return e;
}

// A painted goal: {"regions": [{"polygon": [[x, y], ...], "E_lx": maintained lx}], "outside":
// "ignore" | "dark"}. Samples inside a region take its value (the last region listed wins);
// outside them they are left out of the cost ("ignore", the default) or asked to be dark.
void paintGoal(const std::filesystem::path& file, const OperatorStudy& study, double mf,
               optimize::Goal& goal, Diagnostics& diagnostics) {
  const nlohmann::json root = io::readJsonFile(file);
  const io::JsonObject doc(root, file.string(), "");
  const std::string outside = doc.optionalString("outside").value_or("ignore");
  doc.optionalString("format");  // "luxplan-goal-paint", informative
  if (const auto unit = doc.optionalString("unit"); unit && *unit != "m")
    throw Error(file.string(),
                doc.pointer("unit") + ": \"" + *unit + "\": painted regions are in m");
  if (outside != "ignore" && outside != "dark")
    throw Error(file.string(),
                doc.pointer("outside") + ": \"" + outside + "\" is not ignore or dark");
  std::vector<std::pair<Polygon2, double>> regions;
  doc.forEachObject("regions", [&](const io::JsonObject& region) {
    region.optionalString("name");
    const Polygon2 polygon = region.polygon("polygon");
    const double e = region.numberIn("E_lx", 0.0, 1e6);
    regions.emplace_back(polygon, e);
    region.finish(diagnostics);
  });
  doc.finish(diagnostics);
  if (regions.empty()) throw Error(file.string(), "/regions: no region to paint");
  std::size_t painted = 0;
  for (std::size_t s = 0; s < study.samples.size(); ++s) {
    const auto k = static_cast<Eigen::Index>(s);
    std::optional<double> value;
    for (const auto& [polygon, e] : regions)
      if (contains(polygon, study.samples[s].position.head<2>())) value = e;
    if (value) {
      goal.target[k] = *value / mf;
      ++painted;
    } else {
      goal.target[k] = 0;
      if (outside == "ignore") goal.weight[k] = 0;
    }
  }
  if (painted == 0) throw Error(file.string(), "/regions: no grid point lies inside any region");
}

// The layout: the candidate luminaire at every designed position, at its designed output.
std::vector<Luminaire> layoutOf(const OperatorStudy& study, const optimize::DesignResult& d) {
  std::vector<Luminaire> layout;
  for (std::size_t j = 0; j < d.positions.size(); ++j) {
    const double scale = d.emittance[static_cast<Eigen::Index>(j)];
    if (!(scale > 0)) continue;  // NNLS switched it off
    Luminaire l = study.luminaire.at(d.positions[j]);
    l.id = fmt::format("D{:02}", layout.size() + 1);
    l.photometry =
        std::make_shared<const photometry::Photometry>(study.luminaire.photometry->scaled(scale));
    l.powerW = l.photometry->metadata().inputPowerW;
    layout.push_back(l);
  }
  return layout;
}

}  // namespace

std::unique_ptr<DesignOutcome> design(const io::Project& project, const std::string& sceneArgument,
                                      const DesignRequest& request, Progress& progress,
                                      Diagnostics& diagnostics) {
  const auto start = Clock::now();
  if (request.lights && (*request.lights < 1 || *request.lights > 1000))
    throw Error("--lights", "the number of lights must be 1 to 1000");
  auto outcome = std::make_unique<DesignOutcome>();
  DesignOutcome& out = *outcome;
  out.autoCount = !request.lights;
  const bool autoCount = out.autoCount;
  const int lights = request.lights.value_or(0);
  out.study = buildOperatorStudy(project, sceneArgument, request.request, progress, diagnostics);
  OperatorStudy& study = out.study;
  const transport::TransportOperator& op = *study.op;
  const Scene& scene = project.scene;
  const double mf = project.settings.maintenanceFactor;

  // Sample weights: the area each grid point stands for. Room requirements from the table.
  optimize::Goal& goal = out.goal;
  goal.weight.resize(static_cast<Eigen::Index>(study.samples.size()));
  goal.target.resize(goal.weight.size());
  optimize::DesignSettings& settings = out.settings;
  settings.maintenanceFactor = mf;
  {
    std::size_t k = 0;
    for (const compliance::CalcGrid& grid : study.grids) {
      const std::vector<double> none(grid.points.size(), 0.0);
      const compliance::RoomResult requirement =
          compliance::evaluateRoom(scene, grid, none, project.settings);
      settings.rooms.push_back({requirement.targetIlluminance, requirement.targetUniformity});
      for (std::size_t p = 0; p < grid.points.size(); ++p, ++k) {
        goal.weight[static_cast<Eigen::Index>(k)] = grid.spacingU * grid.spacingV;
        goal.target[static_cast<Eigen::Index>(k)] = requirement.targetIlluminance / mf;
      }
    }
  }
  out.roomTargets = request.goalLayout.empty() && request.goalPaint.empty();
  const bool roomTargets = out.roomTargets;
  auto t = Clock::now();
  if (!request.goalLayout.empty())
    goal.target = forwardIlluminance(study, request.goalLayout, progress);
  if (!request.goalPaint.empty()) paintGoal(request.goalPaint, study, mf, goal, diagnostics);
  out.goalSeconds = since(t);

  settings.method = request.method;
  settings.iterations = request.iterations;
  settings.seed = request.seed;
  settings.chains = request.chains;
  settings.refine = request.refine;
  settings.hybridRefinement = request.hybridRefinement;
  // Room targets are met with real luminaires: none above its rated output unless asked. A goal
  // from another layout may need other fluxes than the photometry's: unbounded by default.
  if (request.maxOutput)
    settings.maxEmittance = *request.maxOutput;
  else if (roomTargets)
    settings.maxEmittance = 1.0;
  const double clearance = request.request.clearance;
  const transport::RayCaster* caster = study.caster.get();
  settings.allowed = [&scene, caster, clearance](const Vec3& p, std::int32_t room) {
    if (room < 0) return false;
    const Room& r = scene.rooms[static_cast<std::size_t>(room)];
    return contains(r.footprint, p.head<2>()) && p.z() > r.floorZ && p.z() < r.floorZ + r.height &&
           !caster->surfaceWithin(p, clearance * (1 - 1e-6));
  };

  // The design; with --lights auto the smallest count whose design meets every room.
  t = Clock::now();
  optimize::DesignResult result;
  std::vector<DesignAttempt>& tried = out.tried;
  std::size_t roomsWithSamples = 0;
  for (const auto& g : study.grids) roomsWithSamples += g.points.empty() ? 0 : 1;
  // Where the count search starts: the lumen method with a utilisation factor of 0.6 (high for
  // small rooms, so it seldom overshoots), n = Em A / (MF UF Φ) per room, at least one per room.
  int lumenCount = 0;
  if (autoCount) {
    constexpr double kUtilisation = 0.6;
    const double flux = study.luminaire.photometry->flux();
    for (std::size_t r = 0; r < study.grids.size(); ++r) {
      if (study.grids[r].points.empty()) continue;
      const double area = std::abs(
          signedArea(scene.rooms[static_cast<std::size_t>(study.grids[r].room)].footprint));
      const double n = settings.rooms[r].em * area / (mf * kUtilisation * std::max(flux, 1e-9));
      lumenCount += std::max(1, static_cast<int>(std::ceil(n)));
    }
  }
  const int fewest = std::max<int>(1, static_cast<int>(roomsWithSamples));
  const int first = autoCount ? std::max(fewest, lumenCount) : lights;
  const int last =
      autoCount ? std::min<int>(static_cast<int>(op.candidates().size()), 4 * first + 8) : lights;
  bool met = false;
  // One design at k lights: whether every room passes (by the operator), and the design.
  auto attempt = [&](int k, bool refine) {
    settings.lights = k;
    settings.refine = refine;
    optimize::DesignResult r = optimize::design(op, goal, settings, progress);
    if (roomTargets) optimize::scaleToTargets(op, r, settings);
    const optimize::RoomCompliance c = optimize::roomCompliance(op, r.illuminance, settings);
    tried.push_back({k, refine, r.error, c.all});
    return std::pair{c.all, std::move(r)};
  };
  if (!autoCount) {
    std::tie(met, result) = attempt(lights, request.refine);
  } else {
    // The smallest count that passes, searched with annealing alone (refinement only improves
    // a design): from the lumen-method count, + 1, 2, 4, ... until one passes, then bisection
    // between the last that failed (or one per room) and it. Only the count found is refined.
    int failing = fewest - 1, passing = -1;
    for (int step = 0;; step = step == 0 ? 1 : 2 * step) {
      const int k = std::min(last, first + step);
      if (attempt(k, false).first) {
        passing = k;
        break;
      }
      failing = k;
      if (k == last) break;
    }
    while (passing > 0 && passing - failing > 1) {
      const int k = failing + (passing - failing) / 2;
      if (attempt(k, false).first)
        passing = k;
      else
        failing = k;
    }
    const int k = passing > 0 ? passing : last;
    std::tie(met, result) = attempt(k, request.refine);
    // Refinement moves lights within a cell, so a count that passed before refinement passes
    // after it in all but rare cases; one more light if not.
    if (!met && k < last) std::tie(met, result) = attempt(k + 1, request.refine);
  }
  out.met = met;
  out.designSeconds = since(t);
  if (autoCount && !met)
    diagnostics.warn(
        fmt::format("no design with up to {} lights meets every room; the last one is kept", last));

  // The independent re-check: a forward analysis of the layout.
  std::vector<Luminaire> layout = layoutOf(study, result);
  t = Clock::now();
  io::Project& check = out.check;
  check = project;
  check.scene.luminaires = layout;
  AnalysisOptions analysisOptions;
  analysisOptions.radiosity = request.request.radiosity;
  // The study's caster and model are those of this scene and settings: reuse them (the
  // luminaires differ, and analyze() reads them from `check`).
  study.model->buildLinks(progress);
  analysisOptions.caster = study.caster.get();
  analysisOptions.model = study.model.get();
  AnalysisResult analysis = analyze(check, {}, analysisOptions, progress, diagnostics);
  if (roomTargets) {
    // The operator's estimate of a room can fall short of the forward analysis by a little; a
    // room short of its Em by at most 5 % is brought up by scaling all outputs once more, within
    // the rated output, and checked again.
    double factor = 1;
    for (const auto& r : analysis.rooms)
      if (r.average > 0 && r.average < r.targetIlluminance)
        factor = std::max(factor, r.targetIlluminance / r.average);
    const double highest = result.emittance.size() > 0 ? result.emittance.maxCoeff() : 0.0;
    if (factor > 1 && factor <= 1.05 && highest * factor <= settings.maxEmittance * (1 + 1e-12)) {
      result.emittance *= factor * (1 + 1e-6);
      layout = layoutOf(study, result);
      check.scene.luminaires = layout;
      analysis = analyze(check, {}, analysisOptions, progress, diagnostics);
    }
  }
  out.checkSeconds = since(t);

  Eigen::VectorXd forward(goal.target.size());
  {
    std::size_t k = 0;
    for (const auto& values : analysis.gridIlluminance)
      for (double e : values) forward[static_cast<Eigen::Index>(k++)] = e / mf;
  }
  out.error = optimize::normalizedError(forward, goal);
  for (const Luminaire& l : layout) out.installedW += l.powerW;
  for (const auto& r : analysis.rooms) out.roomsPassing += r.pass ? 1 : 0;
  out.result = std::move(result);
  out.layout = std::move(layout);
  out.analysis = std::move(analysis);
  out.totalSeconds = since(start);
  return outcome;
}

}  // namespace luxplan::study
