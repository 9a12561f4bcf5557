// SPDX-License-Identifier: MIT
// `luxplan design`: places k luminaires and sets their output to meet a goal (a known layout's
// illuminance, or every room's EN 12464-1 target), then re-checks the layout by a forward
// analysis, exactly as `luxplan analyze --luminaires` would.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "analysis.h"
#include "commands.h"
#include "luxplan/compliance/statistics.h"
#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/json_file.h"
#include "luxplan/io/luminaire_file.h"
#include "luxplan/optimize/design.h"
#include "luxplan/transport/direct_light.h"
#include "operator_study.h"
#include "report_builder.h"
#include "report_outputs.h"
#include "terminal.h"

namespace luxplan::cli {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct DesignOptions {
  std::string scene;
  std::string lights = "auto";
  std::string goalFrom;
  std::string goalPaint;
  std::string targets;
  std::string method = "coverage-sa";
  int iterations = 1000;
  std::uint64_t seed = 1;
  int chains = 8;
  std::optional<double> maxOutput;
  bool noRefine = false;
  std::string refinement = "hybrid";
  std::string out;
  std::string json;
  std::string curve;
  OperatorRequest request;
  bool quiet = false;
  ReportRequest report;
};

// Computed illuminance (no maintenance factor) of `luminaires` at the samples: direct plus
// interreflections on the study's radiosity model, as `analyze` computes them.
Eigen::VectorXd forwardIlluminance(OperatorStudy& study, const std::vector<Luminaire>& luminaires, Progress& progress) {
  std::vector<transport::SamplePoint> points;
  for (const auto& s : study.samples) points.push_back({s.position, s.normal});
  const std::vector<double> direct = transport::directIlluminance(luminaires, points, *study.caster, progress);
  study.model->buildLinks(progress);
  const std::vector<double> indirect =
      transport::solveAndGatherForLight(*study.model, transport::patchDirectIrradiance(*study.model, luminaires, progress),
                                        study.samples, direct, progress)
          .irradiance;
  Eigen::VectorXd e(static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) e[static_cast<Eigen::Index>(k)] = direct[k] + indirect[k];
  return e;
}

// A painted goal: {"regions": [{"polygon": [[x, y], ...], "E_lx": maintained lx}], "outside":
// "ignore" | "dark"}. Samples inside a region take its value (the last region listed wins);
// outside them they are left out of the cost ("ignore", the default) or asked to be dark.
void paintGoal(const std::filesystem::path& file, const OperatorStudy& study, double mf, optimize::Goal& goal,
               Diagnostics& diagnostics) {
  const nlohmann::json root = io::readJsonFile(file);
  const io::JsonObject doc(root, file.string(), "");
  const std::string outside = doc.optionalString("outside").value_or("ignore");
  doc.optionalString("format");  // "luxplan-goal-paint", informative
  if (const auto unit = doc.optionalString("unit"); unit && *unit != "m")
    throw Error(file.string(), doc.pointer("unit") + ": \"" + *unit + "\": painted regions are in m");
  if (outside != "ignore" && outside != "dark")
    throw Error(file.string(), doc.pointer("outside") + ": \"" + outside + "\" is not ignore or dark");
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
    l.photometry = std::make_shared<const photometry::Photometry>(study.luminaire.photometry->scaled(scale));
    l.powerW = l.photometry->metadata().inputPowerW;
    layout.push_back(l);
  }
  return layout;
}

std::string layoutJson(const std::vector<Luminaire>& layout, const std::filesystem::path& outFile,
                       const std::string& photometrySource) {
  // Photometry paths are relative to the layout file, as `--luminaires` reads them.
  std::string photometry = photometrySource;
  if (photometry != "isotropic" && photometry != "lambertian") {
    const auto dir = std::filesystem::absolute(outFile).parent_path();
    photometry = std::filesystem::relative(std::filesystem::absolute(photometrySource), dir).generic_string();
  }
  nlohmann::json doc = {{"format", "luxplan-luminaires"}, {"luminaires", nlohmann::json::array()}};
  for (const Luminaire& l : layout)
    doc["luminaires"].push_back({{"id", l.id},
                                 {"position", {l.position.x(), l.position.y(), l.position.z()}},
                                 {"photometry", photometry},
                                 {"flux_lm", l.photometry->flux()},
                                 {"aim", {l.aim.x(), l.aim.y(), l.aim.z()}},
                                 {"spin_deg", l.spinDeg}});
  return doc.dump(2) + "\n";
}

int run(const DesignOptions& options) {
  const auto start = Clock::now();
  for (const std::string* target : {&options.out, &options.json, &options.curve}) {
    const auto parent = std::filesystem::path(*target).parent_path();
    if (!target->empty() && !parent.empty() && !std::filesystem::is_directory(parent))
      throw Error(*target, "cannot write: directory " + parent.string() + " does not exist");
  }
  checkReportTargets(options.report);
  if (static_cast<int>(!options.goalFrom.empty()) + static_cast<int>(!options.goalPaint.empty()) +
          static_cast<int>(!options.targets.empty()) > 1)
    throw Error("--goal-from", "give one of --goal-from, --goal-paint and --targets");
  if (!options.targets.empty() && options.targets != "rooms")
    throw Error("--targets", "\"" + options.targets + "\" is not a target kind: use rooms");
  const bool autoCount = options.lights == "auto";
  int lights = 0;
  if (!autoCount) {
    try {
      std::size_t used = 0;
      lights = std::stoi(options.lights, &used);
      if (used != options.lights.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw Error("--lights", "\"" + options.lights + "\" is not a number of lights or auto");
    }
    if (lights < 1 || lights > 1000) throw Error("--lights", "the number of lights must be 1 to 1000");
  }
  const optimize::Method method = optimize::parseMethod(options.method);

  Diagnostics diagnostics;
  io::Project project = io::loadProject(options.scene, io::LoadOptions{}, diagnostics);
  std::vector<Luminaire> goalLayout;
  if (!options.goalFrom.empty()) goalLayout = io::readLuminaireFile(options.goalFrom, diagnostics);
  ProgressBar bar(!options.quiet && stderrIsTerminal());
  Progress& progress = bar.progress();
  OperatorStudy study = buildOperatorStudy(project, options.scene, options.request, progress, diagnostics);
  const transport::TransportOperator& op = *study.op;
  const Scene& scene = project.scene;
  const double mf = project.settings.maintenanceFactor;

  // Sample weights: the area each grid point stands for. Room requirements from the table.
  optimize::Goal goal;
  goal.weight.resize(static_cast<Eigen::Index>(study.samples.size()));
  goal.target.resize(goal.weight.size());
  optimize::DesignSettings settings;
  settings.maintenanceFactor = mf;
  {
    std::size_t k = 0;
    for (const compliance::CalcGrid& grid : study.grids) {
      const std::vector<double> none(grid.points.size(), 0.0);
      const compliance::RoomResult requirement = compliance::evaluateRoom(scene, grid, none, project.settings);
      settings.rooms.push_back({requirement.targetIlluminance, requirement.targetUniformity});
      for (std::size_t p = 0; p < grid.points.size(); ++p, ++k) {
        goal.weight[static_cast<Eigen::Index>(k)] = grid.spacingU * grid.spacingV;
        goal.target[static_cast<Eigen::Index>(k)] = requirement.targetIlluminance / mf;
      }
    }
  }
  const bool roomTargets = goalLayout.empty() && options.goalPaint.empty();
  auto t = Clock::now();
  if (!goalLayout.empty()) goal.target = forwardIlluminance(study, goalLayout, progress);
  if (!options.goalPaint.empty()) paintGoal(options.goalPaint, study, mf, goal, diagnostics);
  const double goalSeconds = since(t);

  settings.method = method;
  settings.iterations = options.iterations;
  settings.seed = options.seed;
  settings.chains = options.chains;
  settings.refine = !options.noRefine;
  if (options.refinement != "hybrid" && options.refinement != "joint")
    throw Error("--refinement", "\"" + options.refinement + "\" is not hybrid or joint");
  settings.hybridRefinement = options.refinement == "hybrid";
  // Room targets are met with real luminaires: none above its rated output unless asked. A goal
  // from another layout may need other fluxes than the photometry's: unbounded by default.
  if (options.maxOutput) settings.maxEmittance = *options.maxOutput;
  else if (roomTargets) settings.maxEmittance = 1.0;
  const double clearance = options.request.clearance;
  settings.allowed = [&](const Vec3& p, std::int32_t room) {
    if (room < 0) return false;
    const Room& r = scene.rooms[static_cast<std::size_t>(room)];
    return contains(r.footprint, p.head<2>()) && p.z() > r.floorZ && p.z() < r.floorZ + r.height &&
           !study.caster->surfaceWithin(p, clearance * (1 - 1e-6));
  };

  // The design; with --lights auto the smallest count whose design meets every room.
  t = Clock::now();
  optimize::DesignResult result;
  std::vector<nlohmann::json> tried;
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
      const double area = std::abs(signedArea(scene.rooms[static_cast<std::size_t>(study.grids[r].room)].footprint));
      const double n = settings.rooms[r].em * area / (mf * kUtilisation * std::max(flux, 1e-9));
      lumenCount += std::max(1, static_cast<int>(std::ceil(n)));
    }
  }
  const int fewest = std::max<int>(1, static_cast<int>(roomsWithSamples));
  const int first = autoCount ? std::max(fewest, lumenCount) : lights;
  const int last = autoCount ? std::min<int>(static_cast<int>(op.candidates().size()), 4 * first + 8) : lights;
  bool met = false;
  // One design at k lights: whether every room passes (by the operator), and the design.
  auto attempt = [&](int k, bool refine) {
    settings.lights = k;
    settings.refine = refine;
    optimize::DesignResult r = optimize::design(op, goal, settings, progress);
    if (roomTargets) optimize::scaleToTargets(op, r, settings);
    const optimize::RoomCompliance c = optimize::roomCompliance(op, r.illuminance, settings);
    tried.push_back({{"lights", k}, {"refined", refine}, {"normalized_error", r.error}, {"all_rooms_pass", c.all}});
    return std::pair{c.all, std::move(r)};
  };
  if (!autoCount) {
    std::tie(met, result) = attempt(lights, !options.noRefine);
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
      if (attempt(k, false).first) passing = k;
      else failing = k;
    }
    const int k = passing > 0 ? passing : last;
    std::tie(met, result) = attempt(k, !options.noRefine);
    // Refinement moves lights within a cell, so a count that passed before refinement passes
    // after it in all but rare cases; one more light if not.
    if (!met && k < last) std::tie(met, result) = attempt(k + 1, !options.noRefine);
  }
  const double designSeconds = since(t);
  if (autoCount && !met)
    diagnostics.warn(fmt::format("no design with up to {} lights meets every room; the last one is kept", last));

  // The independent re-check: a forward analysis of the layout.
  std::vector<Luminaire> layout = layoutOf(study, result);
  t = Clock::now();
  io::Project check = project;
  check.scene.luminaires = layout;
  AnalysisOptions analysisOptions;
  analysisOptions.radiosity = options.request.radiosity;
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
      if (r.average > 0 && r.average < r.targetIlluminance) factor = std::max(factor, r.targetIlluminance / r.average);
    const double highest = result.emittance.size() > 0 ? result.emittance.maxCoeff() : 0.0;
    if (factor > 1 && factor <= 1.05 && highest * factor <= settings.maxEmittance * (1 + 1e-12)) {
      result.emittance *= factor * (1 + 1e-6);
      layout = layoutOf(study, result);
      check.scene.luminaires = layout;
      analysis = analyze(check, {}, analysisOptions, progress, diagnostics);
    }
  }
  const double checkSeconds = since(t);
  bar.finish();
  for (const std::string& w : diagnostics.warnings) spdlog::warn("{}", w);

  Eigen::VectorXd forward(goal.target.size());
  {
    std::size_t k = 0;
    for (const auto& values : analysis.gridIlluminance)
      for (double e : values) forward[static_cast<Eigen::Index>(k++)] = e / mf;
  }
  const double error = optimize::normalizedError(forward, goal);
  double installedW = 0;
  for (const Luminaire& l : layout) installedW += l.powerW;
  std::size_t passing = 0;
  for (const auto& r : analysis.rooms) passing += r.pass ? 1 : 0;
  const double totalSeconds = since(start);

  io::AtomicOutputs outputs;
  if (!options.out.empty()) outputs.stage(options.out, layoutJson(layout, options.out, study.luminaire.source));
  if (!options.curve.empty()) {
    std::string csv = "stage,step,best_normalized_error\n";
    for (std::size_t i = 0; i < result.curve.size(); ++i) csv += fmt::format("coarse,{},{:.6g}\n", i + 1, result.curve[i]);
    for (std::size_t i = 0; i < result.refineCurve.size(); ++i)
      csv += fmt::format("refinement,{},{:.6g}\n", i + 1, result.refineCurve[i]);
    outputs.stage(options.curve, csv);
  }
  if (!options.json.empty()) {
    nlohmann::json rooms = nlohmann::json::array();
    for (const auto& r : analysis.rooms)
      rooms.push_back({{"name", scene.rooms[static_cast<std::size_t>(r.room)].name},
                       {"Em_lx", r.average},
                       {"U0", r.uniformity},
                       {"target_Em_lx", r.targetIlluminance},
                       {"target_U0", r.targetUniformity},
                       {"pass", r.pass}});
    nlohmann::json lum = nlohmann::json::array();
    for (const Luminaire& l : layout)
      lum.push_back({{"id", l.id}, {"position", {l.position.x(), l.position.y(), l.position.z()}},
                     {"flux_lm", l.photometry->flux()}, {"power_w", l.powerW}});
    const nlohmann::json doc = {
        {"luxplan_version", LUXPLAN_VERSION},
        {"model", project.file.string()},
        {"method", optimize::toString(method)},
        {"goal", roomTargets ? std::string("room targets (EN 12464-1 Em per room)")
                             : !options.goalPaint.empty() ? "painted: " + options.goalPaint
                                                          : "illuminance of " + options.goalFrom},
        {"lights", layout.size()},
        {"lights_requested", options.lights},
        {"tried", tried},
        {"seed", options.seed},
        {"iterations", options.iterations},
        {"chains", options.chains},
        {"normalized_error", error},
        {"normalized_error_definition", "||sqrt(w)(E - g)||_2 / ||sqrt(w) g||_2, w = area per grid point"},
        {"normalized_error_operator", result.error},
        {"normalized_error_coarse", result.coarseError},
        {"installed_power_w", installedW},
        {"rooms_passing", passing},
        {"rooms", rooms},
        {"luminaires", lum},
        {"candidates", {{"mount", transport::toString(study.candidateSettings)},
                        {"spacing_m", op.candidates().spacing},
                        {"count", op.candidates().size()}}},
        {"photometry", study.luminaire.source},
        {"seconds",
         {{"operator", study.totalSeconds},
          {"operator_cache", study.cacheState},
          {"goal", goalSeconds},
          {"index", result.indexSeconds},
          {"coarse", result.coarseSeconds},
          {"refinement", result.refineSeconds},
          {"design_all_counts", designSeconds},
          {"check", checkSeconds},
          {"total", totalSeconds}}},
        {"refine_evaluations", result.refineEvaluations},
        {"refinement", settings.refine ? options.refinement : "none"},
        {"warnings", diagnostics.warnings}};
    outputs.stage(options.json, doc.dump(2) + "\n");
  }
  // The report of the layout as the forward analysis checked it.
  const report::Report report =
      buildReport(check, analysis, {"design", true, options.request.radiosity}, diagnostics);
  stageReports(outputs, options.report, report);
  outputs.commit();

  if (!options.quiet) {
    std::cout << fmt::format("{} — design with {} ({} lights{}), {} candidates ({}, {:.3f} m cells), luminaire {}\n",
                             project.name, optimize::toString(method), layout.size(), autoCount ? ", auto" : "",
                             op.candidates().size(), transport::toString(study.candidateSettings),
                             op.candidates().spacing, study.luminaire.source);
    std::cout << fmt::format("Goal: {}. Maintained illuminance (maintenance factor {:.2f}), checked by a forward "
                             "analysis of the layout ({}).\n\n",
                             roomTargets                   ? std::string("every room's target Em")
                             : !options.goalPaint.empty() ? "the painted regions of " + options.goalPaint
                                                          : "the illuminance of " + options.goalFrom,
                             mf,
                             analysis.transport);
    std::cout << roomTableText(scene, analysis);
    std::cout << fmt::format("\n{} of {} rooms meet their target. Normalised illumination difference {:.2f} % "
                             "(operator estimate {:.2f} %, coarse stage {:.2f} %). Installed power {:.0f} W.\n",
                             passing, analysis.rooms.size(), 100 * error, 100 * result.error, 100 * result.coarseError,
                             installedW);
    std::cout << fmt::format("Time: operator {:.2f} s ({}), index {:.2f} s, coarse {:.2f} s, refinement {:.2f} s "
                             "({} evaluations), check {:.2f} s; {:.2f} s in all.\n",
                             study.totalSeconds, study.cacheHit() ? "from the cache" : "computed", result.indexSeconds,
                             result.coarseSeconds, result.refineSeconds, result.refineEvaluations, checkSeconds,
                             totalSeconds);
    if (!options.out.empty())
      std::cout << fmt::format("Layout written to {}; re-check with: luxplan analyze {} --luminaires {}\n", options.out,
                               options.scene, options.out);
  }
  return report.allPass ? kExitOk : kExitNonCompliant;
}

}  // namespace

std::function<int()> addDesignCommand(CLI::App& app) {
  auto options = std::make_shared<DesignOptions>();
  CLI::App* cmd = app.add_subcommand("design", "Place luminaires and set their output to meet a lighting goal");
  cmd->footer("Exit code 0 when every room of the designed layout meets its requirements, 3 when any room fails "
              "(all outputs are still written), 2 on bad input.");
  cmd->add_option("scene", options->scene, "Model: .obj, .ifc, .plan.json or .luxplan.json project")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--lights,-k", options->lights, "Number of luminaires, or auto (the fewest that meet every room)");
  cmd->add_option("--goal-from", options->goalFrom, "Goal: the illuminance of this luminaire layout (JSON)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--goal-paint", options->goalPaint,
                  "Goal: regions painted with maintained lx (JSON {\"regions\": [{\"polygon\", \"E_lx\"}]})")
      ->check(CLI::ExistingFile);
  cmd->add_option("--targets", options->targets, "Goal: rooms (each room's EN 12464-1 Em; the default)");
  cmd->add_option("--method", options->method, "coverage-sa (default), random-sa, uniform or lin2013");
  cmd->add_option("--iterations", options->iterations, "Annealing iterations per chain (default 1000)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", options->seed, "Random seed (default 1)");
  cmd->add_option("--chains", options->chains, "Independent annealing chains, in parallel (default 8)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--max-output", options->maxOutput,
                  "Highest output of a luminaire, × its photometry's flux (default 1 for room targets, else unbounded)")
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_flag("--no-refine", options->noRefine, "Skip the Nelder-Mead refinement of positions");
  cmd->add_option("--refinement", options->refinement,
                  "hybrid (positions by Nelder-Mead, outputs by NNLS; default) or joint (both by Nelder-Mead)");
  cmd->add_option("--out", options->out, "Write the layout (luminaire file, as --luminaires reads)");
  cmd->add_option("--json", options->json, "Write the result as JSON");
  cmd->add_option("--curve", options->curve, "Write the convergence curve as CSV");
  OperatorRequest& r = options->request;
  cmd->add_option("--mount", r.mount, "Candidate cells: free, ceiling (default) or pendant:H");
  auto* resolution = cmd->add_option("--resolution", r.resolution, "Cells along the longest side (default 64)")
                         ->check(CLI::Range(2, 4096));
  cmd->add_option("--spacing", r.spacing, "Cell size, m (instead of --resolution)")
      ->check(CLI::Range(0.01, 10.0))
      ->excludes(resolution);
  cmd->add_option("--clearance", r.clearance, "Least distance of a luminaire from any surface, m (default 0.1)")
      ->check(CLI::Range(0.0, 5.0));
  cmd->add_option("--photometry", r.photometry, "The luminaire to place: .ies or .ldt (default: the project's first)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--cache", r.cache, "Operator cache directory");
  cmd->add_flag("--no-cache", r.noCache, "Neither read nor write the operator cache");
  addReportOptions(cmd, options->report);
  cmd->add_flag("--quiet,-q", options->quiet, "Print nothing but warnings and errors");
  return [options, cmd]() { return cmd->parsed() ? run(*options) : -1; };
}

}  // namespace luxplan::cli
