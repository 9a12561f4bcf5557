// SPDX-License-Identifier: MIT
// `luxplan design`: places k luminaires and sets their output to meet a goal (a known layout's
// illuminance, or every room's EN 12464-1 target), then re-checks the layout by a forward
// analysis, exactly as `luxplan analyze --luminaires` would.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <charconv>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "export_ifc.h"
#include "luxplan/compliance/statistics.h"
#include "luxplan/core/error.h"
#include "luxplan/core/version.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/json_file.h"
#include "luxplan/io/luminaire_file.h"
#include "luxplan/optimize/design.h"
#include "luxplan/photometry/formats.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/report/exports.h"
#include "luxplan/study/design.h"
#include "luxplan/study/report_builder.h"
#include "luxplan/transport/direct_light.h"
#include "model_options.h"
#include "report_outputs.h"
#include "room_table.h"
#include "terminal.h"

namespace luxplan::cli {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct DesignOptions {
  std::string scene;
  ModelOptions model;
  study::RoomSelection part;
  std::string luminaires;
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
  std::string outIfc;
  std::string json;
  std::string curve;
  study::OperatorRequest request;
  bool quiet = false;
  ReportRequest report;
};

// The luminaire file of `layout` (the luminaires kept outside a designed part first, then the
// designed ones), as `--luminaires` reads it.
std::string layoutJson(const std::vector<Luminaire>& layout, const std::filesystem::path& outFile) {
  // Photometry paths are relative to the layout file, as `--luminaires` reads them.
  const auto dir = std::filesystem::absolute(outFile).parent_path();
  auto relative = [&](const std::string& source) {
    if (photometry::isBuiltIn(source)) return source;
    return std::filesystem::relative(std::filesystem::absolute(source), dir).generic_string();
  };
  nlohmann::json doc = {{"format", "luxplan-luminaires"}, {"luminaires", nlohmann::json::array()}};
  for (const Luminaire& l : layout)
    doc["luminaires"].push_back({{"id", l.id},
                                 {"position", {l.position.x(), l.position.y(), l.position.z()}},
                                 {"photometry", relative(l.photometrySource)},
                                 {"flux_lm", l.photometry->flux()},
                                 {"power_w", l.powerW},
                                 {"aim", {l.aim.x(), l.aim.y(), l.aim.z()}},
                                 {"spin_deg", l.spinDeg}});
  return doc.dump(2) + "\n";
}

int run(const DesignOptions& options) {
  const auto start = Clock::now();
  for (const std::string* target : {&options.out, &options.json, &options.curve})
    checkWritable(*target);
  checkReportTargets(options.report);
  if (static_cast<int>(!options.goalFrom.empty()) + static_cast<int>(!options.goalPaint.empty()) +
          static_cast<int>(!options.targets.empty()) >
      1)
    throw Error("--goal-from", "give one of --goal-from, --goal-paint and --targets");
  if (!options.targets.empty() && options.targets != "rooms")
    throw Error("--targets", "\"" + options.targets + "\" is not a target kind: use rooms");
  const bool autoCount = options.lights == "auto";
  int lights = 0;
  if (!autoCount) {
    const char* const end = options.lights.data() + options.lights.size();
    const auto [stop, failure] = std::from_chars(options.lights.data(), end, lights);
    if (failure != std::errc() || stop != end || options.lights.empty())
      throw Error("--lights", "\"" + options.lights + "\" is not a number of lights or auto");
    if (lights < 1 || lights > study::kMostLights)
      throw Error("--lights",
                  "the number of lights must be 1 to " + std::to_string(study::kMostLights));
  }
  const optimize::Method method = optimize::parseMethod(options.method);

  if (options.refinement != "hybrid" && options.refinement != "joint")
    throw Error("--refinement", "\"" + options.refinement + "\" is not hybrid or joint");

  Diagnostics diagnostics;
  io::Project project = io::loadProject(options.scene, loadOptionsOf(options.model), diagnostics);
  if (!options.outIfc.empty()) checkIfcExport(project, options.outIfc);
  if (!options.luminaires.empty())
    project.scene.luminaires = io::readLuminaireFile(options.luminaires, diagnostics);
  const std::vector<std::int32_t> part =
      study::selectRooms(project.scene, options.part, options.scene);
  const std::string partText =
      options.part.all() ? std::string() : study::describe(project.scene, options.part, part);
  study::DesignRequest request;
  if (!autoCount) request.lights = lights;
  if (!options.goalFrom.empty())
    request.goalLayout = io::readLuminaireFile(options.goalFrom, diagnostics);
  request.goalPaint = options.goalPaint;
  request.method = method;
  request.iterations = options.iterations;
  request.seed = options.seed;
  request.chains = options.chains;
  request.maxOutput = options.maxOutput;
  request.refine = !options.noRefine;
  request.hybridRefinement = options.refinement == "hybrid";
  request.request = options.request;
  request.request.rooms = part;
  ProgressBar bar(!options.quiet);
  if (!options.quiet) request.log = [&bar](const std::string& line) { bar.note(line); };
  Progress& progress = bar.progress();
  const std::unique_ptr<study::DesignOutcome> outcome =
      study::design(project, options.scene, request, progress, diagnostics);
  bar.finish();
  for (const std::string& w : diagnostics.warnings) spdlog::warn("{}", w);

  const study::OperatorStudy& study = outcome->study;
  const transport::TransportOperator& op = *study.op;
  const Scene& scene = project.scene;
  const double mf = project.settings.maintenanceFactor;
  const optimize::DesignSettings& settings = outcome->settings;
  const optimize::DesignResult& result = outcome->result;
  const std::vector<Luminaire>& layout = outcome->layout;
  const std::vector<Luminaire>& kept = outcome->kept;
  const io::Project& check = outcome->check;
  const study::AnalysisResult& analysis = outcome->analysis;
  const bool roomTargets = outcome->roomTargets;
  const double error = outcome->error;
  const double installedW = outcome->installedW;
  const std::size_t passing = outcome->roomsPassing;
  const double goalSeconds = outcome->goalSeconds, designSeconds = outcome->designSeconds,
               checkSeconds = outcome->checkSeconds;
  const double totalSeconds = since(start);
  std::vector<nlohmann::json> tried;
  for (const study::DesignAttempt& a : outcome->tried) {
    nlohmann::json entry{{"lights", a.lights},
                         {"refined", a.refined},
                         {"normalized_error", a.normalizedError},
                         {"all_rooms_pass", a.allRoomsPass}};
    if (!a.perRoom.empty()) entry["lights_per_room"] = a.perRoom;
    tried.push_back(std::move(entry));
  }

  io::AtomicOutputs outputs;
  if (!options.out.empty()) {
    std::vector<Luminaire> written = kept;
    written.insert(written.end(), layout.begin(), layout.end());
    outputs.stage(options.out, layoutJson(written, options.out));
  }
  if (!options.outIfc.empty()) {
    std::vector<Luminaire> written = kept;
    written.insert(written.end(), layout.begin(), layout.end());
    // Ceiling cells hang below the ceiling on its surface; pendants are suspended.
    const transport::MountMode mode = study.candidateSettings.mode;
    stageIfcExport(project, written,
                   mode == transport::MountMode::Ceiling   ? "SURFACE"
                   : mode == transport::MountMode::Pendant ? "SUSPENDED"
                                                           : "NOTKNOWN",
                   options.outIfc, outputs, options.quiet);
  }
  if (!options.curve.empty()) {
    std::string csv = "stage,step,best_normalized_error\n";
    for (std::size_t i = 0; i < result.curve.size(); ++i)
      csv += fmt::format("coarse,{},{:.6g}\n", i + 1, result.curve[i]);
    for (std::size_t i = 0; i < result.refineCurve.size(); ++i)
      csv += fmt::format("refinement,{},{:.6g}\n", i + 1, result.refineCurve[i]);
    outputs.stage(options.curve, csv);
  }
  // The report of the layout as the forward analysis checked it.
  const report::Report report = study::buildReport(
      check, analysis, {"design", true, options.request.radiosity, partText}, diagnostics);
  if (!options.json.empty()) {
    // The rooms as `analyze --json` and the compliance report write them: the same keys.
    nlohmann::json rooms = nlohmann::json::array();
    for (const report::RoomResult& r : report.rooms) rooms.push_back(report::roomJson(r, false));
    // The rooms outside the part whose light the new layout changes, as analysed with it.
    nlohmann::json outsideRooms = nlohmann::json::array();
    if (!outcome->outside.rooms.empty()) {
      const report::Report outside =
          study::buildReport(check, outcome->outside,
                             {"design", true, options.request.radiosity, partText}, diagnostics);
      for (std::size_t i = 0; i < outside.rooms.size() && i < outcome->outside.rooms.size(); ++i) {
        nlohmann::json entry = report::roomJson(outside.rooms[i], false);
        entry["label"] =
            scene.rooms[static_cast<std::size_t>(outcome->outside.rooms[i].room)].label();
        outsideRooms.push_back(std::move(entry));
      }
    }
    nlohmann::json lum = nlohmann::json::array();
    for (const Luminaire& l : layout)
      lum.push_back({{"id", l.id},
                     {"position", {l.position.x(), l.position.y(), l.position.z()}},
                     {"flux_lm", l.photometry->flux()},
                     {"power_w", l.powerW}});
    const nlohmann::json doc = {
        {"luxplan_version", luxplan::version()},
        {"model", project.file.string()},
        {"method", optimize::toString(method)},
        {"goal", roomTargets                  ? std::string("room targets (EN 12464-1 Em per room)")
                 : !options.goalPaint.empty() ? "painted: " + options.goalPaint
                                              : "illuminance of " + options.goalFrom},
        {"lights", layout.size()},
        {"lights_requested", options.lights},
        {"tried", tried},
        {"seed", options.seed},
        {"iterations", options.iterations},
        {"chains", options.chains},
        {"normalized_error", error},
        {"normalized_error_definition",
         "||sqrt(w)(E - g)||_2 / ||sqrt(w) g||_2, w = area per grid point"},
        {"normalized_error_operator", result.error},
        {"normalized_error_coarse", result.coarseError},
        {"installed_power_w", installedW},
        {"rooms_passing", passing},
        {"rooms", rooms},
        {"luminaires", lum},
        {"part",
         partText.empty()
             ? nlohmann::json(nullptr)
             : nlohmann::json{{"description", partText},
                              {"luminaires_kept", kept.size()},
                              {"light", "the kept luminaires' light counts towards the goal"},
                              {"rooms_outside_exchanging_light", outsideRooms}}},
        {"candidates",
         {{"mount", transport::toString(study.candidateSettings)},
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
  stageReports(outputs, options.report, report);
  outputs.commit();

  if (!options.quiet) {
    std::cout << fmt::format(
        "{} — design with {} ({} lights{}), {} candidates ({}, {:.3f} m cells), luminaire {}\n",
        project.name, optimize::toString(method), layout.size(), autoCount ? ", auto" : "",
        op.candidates().size(), transport::toString(study.candidateSettings),
        op.candidates().spacing, study.luminaire.source);
    if (!partText.empty()) {
      std::size_t outsidePassing = 0;
      for (const auto& r : outcome->outside.rooms) outsidePassing += r.pass ? 1 : 0;
      std::cout << fmt::format(
          "Part: {}; {} luminaires outside it kept as they are, their light counted; "
          "{} of the {} rooms outside it that exchange light with it still pass.\n",
          partText, kept.size(), outsidePassing, outcome->outside.rooms.size());
    }
    std::cout << fmt::format(
        "Goal: {}. Maintained illuminance (maintenance factor {:.2f}), checked by a forward "
        "analysis of the layout ({}).\n\n",
        roomTargets                  ? std::string("every room's target Em")
        : !options.goalPaint.empty() ? "the painted regions of " + options.goalPaint
                                     : "the illuminance of " + options.goalFrom,
        mf, analysis.transport);
    std::cout << roomTableText(scene, analysis);
    std::cout << fmt::format(
        "\n{} of {} rooms meet their target. Normalised illumination difference {:.2f} % "
        "(operator estimate {:.2f} %, coarse stage {:.2f} %). Installed power {:.0f} W.\n",
        passing, analysis.rooms.size(), 100 * error, 100 * result.error, 100 * result.coarseError,
        installedW);
    std::cout << fmt::format(
        "Time: operator {:.2f} s ({}), index {:.2f} s, coarse {:.2f} s, refinement {:.2f} s "
        "({} evaluations), check {:.2f} s; {:.2f} s in all.\n",
        study.totalSeconds, study.cacheHit() ? "from the cache" : "computed", result.indexSeconds,
        result.coarseSeconds, result.refineSeconds, result.refineEvaluations, checkSeconds,
        totalSeconds);
    if (!options.out.empty())
      std::cout << fmt::format(
          "Layout written to {}{}; re-check with: luxplan analyze {} --luminaires {}\n",
          options.out, kept.empty() ? "" : " (with the kept luminaires)", options.scene,
          options.out);
  }
  return report.allPass ? kExitOk : kExitNonCompliant;
}

}  // namespace

std::function<int()> addDesignCommand(CLI::App& app) {
  auto options = std::make_shared<DesignOptions>();
  CLI::App* cmd =
      app.add_subcommand("design", "Place luminaires and set their output to meet a lighting goal");
  cmd->footer(
      "Exit code 0 when every room of the designed layout meets its requirements, 3 when any room "
      "fails "
      "(all outputs are still written), 2 on bad input.");
  cmd->add_option("scene", options->scene, "Model: .obj, .ifc, .plan.json or .luxplan.json project")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--lights,-k", options->lights,
                  "Number of luminaires, or auto (the fewest that meet every room)");
  cmd->add_option("--goal-from", options->goalFrom,
                  "Goal: the illuminance of this luminaire layout (JSON)")
      ->check(CLI::ExistingFile);
  cmd->add_option(
         "--goal-paint", options->goalPaint,
         "Goal: regions painted with maintained lx (JSON {\"regions\": [{\"polygon\", \"E_lx\"}]})")
      ->check(CLI::ExistingFile);
  cmd->add_option("--targets", options->targets,
                  "Goal: rooms (each room's EN 12464-1 Em; the default)");
  cmd->add_option("--method", options->method,
                  "coverage-sa (default), random-sa, uniform or lin2013");
  cmd->add_option("--iterations", options->iterations,
                  "Annealing iterations per chain (default 1000)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", options->seed, "Random seed (default 1)");
  cmd->add_option("--chains", options->chains,
                  "Independent annealing chains, in parallel (default 8)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--max-output", options->maxOutput,
                  "Highest output of a luminaire, × its photometry's flux (default 1 for room "
                  "targets, else unbounded)")
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_flag("--no-refine", options->noRefine, "Skip the Nelder-Mead refinement of positions");
  cmd->add_option(
      "--refinement", options->refinement,
      "hybrid (positions by Nelder-Mead, outputs by NNLS; default) or joint (both by Nelder-Mead)");
  cmd->add_option("--out", options->out,
                  "Write the layout (luminaire file, as --luminaires reads)");
  cmd->add_option("--out-ifc", options->outIfc,
                  "Write the layout into a copy of the IFC model as light fixtures (export-ifc; "
                  "photometry beside it)");
  cmd->add_option("--json", options->json, "Write the result as JSON");
  addModelOptions(*cmd, options->model);
  addPartOptions(*cmd, options->part);
  cmd->add_option("--luminaires,-l", options->luminaires,
                  "Luminaire layout JSON (replaces the project's); with --storey or --rooms, those "
                  "outside the part "
                  "are kept and written to --out with the designed ones")
      ->check(CLI::ExistingFile);
  cmd->add_option("--curve", options->curve, "Write the convergence curve as CSV");
  study::OperatorRequest& r = options->request;
  cmd->add_option("--mount", r.mount, "Candidate cells: free, ceiling (default) or pendant:H");
  auto* resolution =
      cmd->add_option("--resolution", r.resolution,
                      "Cells along the longest side (default 64, cells at most 0.75 m)")
          ->check(CLI::Range(2, 4096));
  cmd->add_option("--spacing", r.spacing, "Cell size, m (instead of --resolution)")
      ->check(CLI::Range(0.01, 10.0))
      ->excludes(resolution);
  cmd->add_option("--clearance", r.clearance,
                  "Least distance of a luminaire from any surface, m (default 0.1)")
      ->check(CLI::Range(0.0, 5.0));
  cmd->add_option("--photometry", r.photometry,
                  "The luminaire to place: " + photometry::extensionsInWords() +
                      " (default: the project's first)")
      ->check(CLI::ExistingFile);
  cmd->add_option(
      "--cache", r.cache,
      "Operator cache directory, also where the design sets large arrays aside while it runs "
      "(default $XDG_CACHE_HOME/luxplan or ~/.cache/luxplan)");
  cmd->add_flag("--no-cache", r.noCache, "Neither read nor write the operator cache");
  addReportOptions(cmd, options->report);
  cmd->add_flag("--quiet,-q", options->quiet, "Print nothing but warnings and errors");
  return [options, cmd]() { return cmd->parsed() ? run(*options) : -1; };
}

}  // namespace luxplan::cli
