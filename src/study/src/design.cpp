// SPDX-License-Identifier: MIT
#include "luxplan/study/design.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <numeric>
#include <tuple>
#include <nlohmann/json.hpp>

#include "luxplan/compliance/statistics.h"
#include "luxplan/core/error.h"
#include "luxplan/io/json_file.h"
#include "luxplan/transport/direct_light.h"

namespace luxplan::study {
namespace {

using Clock = std::chrono::steady_clock;

// Weights of the annealing cost's room terms for room targets (DesignSettings). Power: a layout
// that needs 10 % more light than the lumen method's estimate costs 0.05 more, what the
// illumination difference of a ten-light design changes by with one light misplaced. U0: a room
// with a tenth of the grid 5 % short of its U0 costs 0.05, as much as saving a tenth of the
// power: uniformity is not traded for power.
constexpr double kPowerWeight = 0.5;
constexpr double kUniformityWeight = 10.0;
// What designs aim at, × the required U0 (operator against forward analysis: up to 0.02 apart
// at U0 ≈ 0.4 on FZK-Haus).
constexpr double kUniformityMargin = 1.05;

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
      // The operator's U0 can be a little above the forward analysis's (its links are not
      // refined for the layout's light): designs aim a few per cent above the required U0.
      settings.rooms.push_back({requirement.targetIlluminance, requirement.targetUniformity * kUniformityMargin});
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

  // The design; with --lights auto the fewest lights whose design meets every room.
  optimize::DesignResult result;
  std::vector<DesignAttempt>& tried = out.tried;
  const std::size_t rooms = std::max(settings.rooms.size(), scene.rooms.size());
  // The lumen method per room with a utilisation factor of 0.6 (high for small rooms, so it
  // seldom overshoots): n = Em A / (MF UF Φ) luminaires at full output, where the count search
  // starts; their sum is what the power term of the cost is measured against.
  constexpr double kUtilisation = 0.6;
  const double flux = std::max(study.luminaire.photometry->flux(), 1e-9);
  std::vector<double> lumen(rooms, 0.0);
  for (std::size_t g = 0; g < study.grids.size(); ++g) {
    if (study.grids[g].points.empty()) continue;
    const auto r = static_cast<std::size_t>(study.grids[g].room);
    const double area = std::abs(signedArea(scene.rooms[r].footprint));
    lumen[r] = settings.rooms[r].em * area / (mf * kUtilisation * flux);
  }
  // Room targets: the annealing cost weighs each room's uniformity shortfall (a room with its
  // Em and a dark corner fails) and the power the layout needs.
  if (roomTargets) {
    settings.uniformityWeight = kUniformityWeight;
    settings.powerWeight = kPowerWeight;
    settings.referenceEmittance = std::max(1e-9, std::accumulate(lumen.begin(), lumen.end(), 0.0));
  }
  // One design: whether every room passes (by the operator), and the design.
  struct Trial {
    bool all = false;
    optimize::DesignResult result;
    optimize::RoomCompliance compliance;
  };
  auto attempt = [&](const std::vector<int>& perRoom, bool refine) {
    settings.perRoom = perRoom;
    settings.lights = perRoom.empty() ? lights : std::accumulate(perRoom.begin(), perRoom.end(), 0);
    settings.refine = refine;
    Trial trial;
    trial.result = optimize::design(op, goal, settings, progress);
    if (roomTargets) optimize::scaleToTargets(op, trial.result, settings);
    trial.compliance = optimize::roomCompliance(op, trial.result.illuminance, settings);
    trial.all = trial.compliance.all;
    tried.push_back({settings.lights, refine, trial.result.error, trial.all, perRoom});
    return trial;
  };

  // The independent re-check: a forward analysis of the layout. The study's caster and model
  // are those of this scene and settings: reused (the luminaires differ, and analyze() reads
  // them from `check`).
  io::Project& check = out.check;
  check = project;
  AnalysisOptions analysisOptions;
  analysisOptions.radiosity = request.request.radiosity;
  analysisOptions.caster = study.caster.get();
  analysisOptions.model = study.model.get();
  double designSeconds = 0, checkSeconds = 0;
  auto forwardCheck = [&](optimize::DesignResult& r) {
    const auto started = Clock::now();
    study.model->buildLinks(progress);
    check.scene.luminaires = layoutOf(study, r);
    AnalysisResult analysis = analyze(check, {}, analysisOptions, progress, diagnostics);
    // The forward analysis refines the links for this layout's light, so a room's Em can differ
    // from the operator's estimate by a few per cent, and it checks walls and ceilings, which the
    // operator does not see. Each room's lights are scaled again so that the forward analysis
    // meets the room's requirement with no light to spare: by linearity a room needs its
    // operator Em × (what it needs / what the analysis gave); then checked again.
    for (int pass = 0; roomTargets && pass < 2; ++pass) {
      const optimize::RoomCompliance estimate = optimize::roomCompliance(op, r.illuminance, settings);
      optimize::DesignSettings calibrated = settings;
      bool change = false;
      for (const compliance::RoomResult& room : analysis.rooms) {
        const auto index = static_cast<std::size_t>(room.room);
        if (index >= estimate.em.size() || index >= calibrated.rooms.size() || !(room.average > 0)) continue;
        double need = room.targetIlluminance / room.average;
        if (room.wallsChecked && room.walls.average > 0)
          need = std::max(need, room.targetWallIlluminance / room.walls.average);
        if (room.ceilingChecked && room.ceiling.average > 0)
          need = std::max(need, room.targetCeilingIlluminance / room.ceiling.average);
        // A margin of 0.1 % for what the next analysis differs by.
        calibrated.rooms[index].em = estimate.em[index] * need * 1.001;
        change = change || std::abs(need - 1) > 0.002;
      }
      if (!change) break;
      optimize::scaleToTargets(op, r, calibrated);
      check.scene.luminaires = layoutOf(study, r);
      analysis = analyze(check, {}, analysisOptions, progress, diagnostics);
    }
    checkSeconds += since(started);
    return analysis;
  };

  bool met = false;
  optimize::RoomCompliance compliance;
  AnalysisResult analysis;
  if (!autoCount) {
    t = Clock::now();
    Trial trial = attempt({}, request.refine);
    designSeconds += since(t);
    met = trial.all;
    result = std::move(trial.result);
    compliance = std::move(trial.compliance);
    analysis = forwardCheck(result);
  } else {
    // Counts per room: from the lumen method, at least one in every room with grid points and
    // candidates. Annealing alone at each count (refinement only improves a design); rooms that
    // fail get more lights (1, 2, 4, ... more in a row), then rooms that pass give one back
    // while they still pass. Only the counts found are refined, and checked by a forward
    // analysis; a room that fails there gets one more light and the search goes on.
    const transport::CandidateSet& cs = op.candidates();
    std::vector<int> count(rooms, 0), most(rooms, 0);
    for (std::size_t g = 0; g < study.grids.size(); ++g) {
      if (study.grids[g].points.empty()) continue;
      const auto r = static_cast<std::size_t>(study.grids[g].room);
      const std::size_t cells = r + 1 < cs.roomStart.size() ? cs.roomStart[r + 1] - cs.roomStart[r] : 0;
      if (cells == 0) continue;  // no light can go there: the room keeps what its neighbours give
      count[r] = std::max(1, static_cast<int>(std::ceil(lumen[r])));
      most[r] = static_cast<int>(std::min<std::size_t>(cells, 4 * static_cast<std::size_t>(count[r]) + 8));
      count[r] = std::min(count[r], most[r]);
    }
    if (std::accumulate(count.begin(), count.end(), 0) == 0)
      throw Error(sceneArgument, "no room has both grid points and candidate cells: nothing to design");
    std::vector<char> keep(rooms, 0);  // rooms whose count the down pass leaves alone
    for (int round = 0;; ++round) {
      t = Clock::now();
      std::vector<int> step(rooms, 1);
      Trial best;
      // Up: more lights in the rooms that fail, until every room passes or none can grow.
      for (;;) {
        Trial trial = attempt(count, false);
        bool more = false;
        for (std::size_t room = 0; room < rooms; ++room)
          if (room < trial.compliance.pass.size() && !trial.compliance.pass[room] && count[room] > 0 &&
              count[room] < most[room]) {
            count[room] = std::min(most[room], count[room] + step[room]);
            step[room] *= 2;
            more = true;
          }
        if (trial.all || !more) {
          count = settings.perRoom;
          best = std::move(trial);
          break;
        }
      }
      // Down: a room that passes gives one light back while it still passes (all rooms at
      // once, each round one design; a room that fails at one fewer keeps its count from then).
      std::vector<char> settled = keep;
      for (int down = 0; best.all && down < 8; ++down) {
        std::vector<int> fewer = count;
        bool any = false;
        for (std::size_t room = 0; room < rooms; ++room)
          if (!settled[room] && fewer[room] > 1) {
            --fewer[room];
            any = true;
          }
        if (!any) break;
        Trial trial = attempt(fewer, false);
        if (!trial.all) {
          // The reductions of the rooms that still pass are kept, the others restored.
          bool kept = false;
          for (std::size_t room = 0; room < rooms; ++room)
            if (fewer[room] != count[room]) {
              if (room < trial.compliance.pass.size() && trial.compliance.pass[room]) {
                kept = true;
              } else {
                fewer[room] = count[room];
                settled[room] = 1;
              }
            }
          if (!kept) break;
          trial = attempt(fewer, false);
          if (!trial.all) break;
        }
        count = fewer;
        best = std::move(trial);
      }
      // The counts found, refined; refinement follows the illumination difference, so where it
      // costs a room its pass the annealed layout stands.
      Trial refined = attempt(count, request.refine);
      if (refined.all || !best.all) best = std::move(refined);
      met = best.all;
      result = std::move(best.result);
      compliance = std::move(best.compliance);
      designSeconds += since(t);
      analysis = forwardCheck(result);
      if (!met || round == 2) break;
      // The forward analysis can fail a room the operator passed (its U0 a little lower): one
      // more light there, and the search again from these counts.
      bool more = false;
      for (const compliance::RoomResult& room : analysis.rooms) {
        const auto r = static_cast<std::size_t>(room.room);
        if (!room.pass && r < rooms && count[r] > 0 && count[r] < most[r]) {
          ++count[r];
          keep[r] = 1;
          more = true;
        }
      }
      if (!more) break;
    }
  }
  out.met = met;
  out.designSeconds = designSeconds;
  out.checkSeconds = checkSeconds;
  if (autoCount && !met) {
    std::vector<std::string> names;
    for (std::size_t r = 0; r < compliance.pass.size() && r < scene.rooms.size(); ++r)
      if (!compliance.pass[r]) names.push_back(scene.rooms[r].name);
    diagnostics.warn(fmt::format("no design meets every room ({} {} short even with the most lights "
                                 "the search gives a room); the last one is kept",
                                 fmt::join(names, ", "), names.size() == 1 ? "is" : "are"));
  }
  std::vector<Luminaire> layout = check.scene.luminaires;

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
