// SPDX-License-Identifier: MIT
// `luxplan operator`: builds (or loads from the cache) the transport operator of a model's
// candidate luminaire cells, and reports its size and cost.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "luxplan/core/error.h"
#include "luxplan/core/version.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/photometry/formats.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/study/analysis.h"
#include "luxplan/study/operator_study.h"
#include "luxplan/transport/operator.h"
#include "model_options.h"
#include "report_outputs.h"
#include "terminal.h"

namespace luxplan::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct OperatorOptions {
  std::string scene;
  ModelOptions model;
  study::RoomSelection part;
  study::OperatorRequest request;
  std::string json;
  bool quiet = false;
};

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string bytesText(double bytes) {
  if (bytes >= 1 << 30) return fmt::format("{:.2f} GiB", bytes / (1 << 30));
  if (bytes >= 1 << 20) return fmt::format("{:.1f} MiB", bytes / (1 << 20));
  return fmt::format("{:.1f} KiB", bytes / 1024);
}

int run(const OperatorOptions& options) {
  const auto start = Clock::now();
  checkWritable(options.json);
  Diagnostics diagnostics;
  const io::Project project =
      io::loadProject(options.scene, loadOptionsOf(options.model), diagnostics);
  const Scene& scene = project.scene;
  study::OperatorRequest request = options.request;
  request.rooms = study::selectRooms(scene, options.part, options.scene);
  const std::vector<char> inPart = study::roomMask(scene, request.rooms);
  ProgressBar bar(!options.quiet);
  const study::OperatorStudy study =
      study::buildOperatorStudy(project, options.scene, request, bar.progress(), diagnostics);
  const transport::CandidateSet& candidates = study.op->candidates();
  const transport::CandidateSettings& candidateSettings = study.candidateSettings;
  const transport::CandidateLuminaire& luminaire = study.luminaire;
  const std::vector<transport::GatherPoint>& samples = study.samples;
  const std::string& cacheState = study.cacheState;
  const std::filesystem::path& cacheFile = study.cacheFile;
  const double candidateSeconds = study.candidateSeconds, meshSeconds = study.meshSeconds,
               linkSeconds = study.linkSeconds, loadSeconds = study.loadSeconds;
  bar.finish();
  for (const std::string& w : diagnostics.warnings) spdlog::warn("{}", w);
  const transport::OperatorStats& st = study.op->stats();
  const double totalSeconds = since(start);

  // Per room: samples and candidates.
  std::vector<std::size_t> samplesPerRoom(scene.rooms.size(), 0);
  for (const auto& s : samples)
    if (s.room >= 0) ++samplesPerRoom[static_cast<std::size_t>(s.room)];
  if (!options.json.empty()) {
    nlohmann::json rooms = nlohmann::json::array();
    for (std::size_t r = 0; r < scene.rooms.size(); ++r)
      if (inPart[r])
        rooms.push_back({{"name", scene.rooms[r].name},
                         {"samples", samplesPerRoom[r]},
                         {"candidates", candidates.roomStart[r + 1] - candidates.roomStart[r]}});
    nlohmann::json doc = {
        {"luxplan_version", luxplan::version()},
        {"model", project.file.string()},
        {"candidates",
         {{"mount", transport::toString(candidateSettings)},
          {"spacing_m", candidates.spacing},
          {"clearance_m", candidateSettings.clearance},
          {"cells_visited", candidates.cellsVisited},
          {"count", candidates.size()}}},
        {"luminaire",
         {{"photometry", luminaire.source},
          {"flux_lm", luminaire.photometry->flux()},
          {"aim", {luminaire.aim.x(), luminaire.aim.y(), luminaire.aim.z()}}}},
        {"rooms", rooms},
        {"part", options.part.all()
                     ? nlohmann::json(nullptr)
                     : nlohmann::json(study::describe(scene, options.part, request.rooms))},
        {"operator",
         {{"samples", st.samples},
          {"candidates", st.candidates},
          {"nodes", st.nodes},
          {"stored_entries", st.storedEntries},
          {"dense_entries", st.samples * st.candidates},
          {"importance_entries", st.importanceEntries},
          {"importance_dense_entries", st.denseImportanceEntries},
          {"importance_tolerance", st.importanceTolerance},
          {"importance_low_rank",
           {{"blocks", st.lowRankBlocks},
            {"rank_sum", st.lowRankTotal},
            {"rank_max", st.lowRankMost},
            {"entries", st.importanceEntries - st.denseImportanceEntries},
            {"dense_entries", st.lowRankFullEntries}}},
          {"memory_bytes", st.memoryBytes},
          {"dropped_importance_share", st.droppedImportance},
          {"neighbourhood",
           {{"bound", st.neighbourhoodBound},
            {"leaving_importance_share", st.leavingImportance},
            {"leaving_importance_share_max", st.leavingImportanceMost},
            {"leaving_stored_room_share_max", st.leavingStoredMost},
            {"rooms_mean", st.neighbourhoodRoomsMean},
            {"rooms_max", st.neighbourhoodRoomsMost}}},
          {"light_links", st.lightLinks},
          {"importance_iterations", st.importanceIterations},
          {"solid_angle_sr", options.request.op.solidAngle}}},
        {"rays",
         {{"direct", st.directRays}, {"light_links", st.lightLinkRays}, {"gather", st.gatherRays}}},
        {"seconds",
         {{"candidates", candidateSeconds},
          {"mesh", meshSeconds},
          {"links", linkSeconds},
          {"gather_weights", st.gatherSeconds},
          {"importance", st.importanceSeconds},
          {"light_links", st.lightLinkSeconds},
          {"products", st.productSeconds},
          {"direct", st.directSeconds},
          {"cache_load", loadSeconds},
          {"total", totalSeconds}}},
        {"cache",
         {{"path",
           options.request.noCache ? nlohmann::json(nullptr) : nlohmann::json(cacheFile.string())},
          {"state", cacheState},
          {"hit", cacheState == "hit"}}},
        {"warnings", diagnostics.warnings}};
    io::AtomicOutputs outputs;
    outputs.stage(options.json, doc.dump(2) + "\n");
    outputs.commit();
  }
  if (!options.quiet) {
    std::cout << fmt::format(
        "{} — {} rooms; candidates: {} ({} m cells, clearance {} m); luminaire {} ({:.0f} lm)\n\n",
        project.name, scene.rooms.size(), transport::toString(candidateSettings),
        candidates.spacing, candidateSettings.clearance, luminaire.source,
        luminaire.photometry->flux());
    Table table({"room", "samples", "candidates"});
    if (!options.part.all())
      std::cout << fmt::format(
          "Part: {}; samples and candidates in these rooms, light carried by the whole "
          "model.\n",
          study::describe(scene, options.part, request.rooms));
    for (std::size_t r = 0; r < scene.rooms.size(); ++r)
      if (inPart[r])
        table.addRow({scene.rooms[r].name, std::to_string(samplesPerRoom[r]),
                      std::to_string(candidates.roomStart[r + 1] - candidates.roomStart[r])});
    std::cout << table.render();
    std::cout << fmt::format(
        "\nOperator: {} samples × {} candidates; {} stored entries of {} ({:.1f} %), T and W {}; "
        "importance outside stored blocks {:.2e}.\n"
        "Importance solved room by room: {:.1f} rooms per neighbourhood on average (at most {}); "
        "at most {:.2e} of a "
        "stored room's importance left it (bound {:g}); {:.2e} of all left, {:.2e} of one sample's "
        "at most.\n"
        "Importance between rooms: {} blocks at relative tolerance {:g}, ranks {} in all (at most "
        "{}), {} entries "
        "instead of {}.\n",
        st.samples, st.candidates, st.storedEntries, st.samples * st.candidates,
        100.0 * static_cast<double>(st.storedEntries) /
            static_cast<double>(std::max<std::size_t>(1, st.samples * st.candidates)),
        bytesText(static_cast<double>(st.memoryBytes)), st.droppedImportance,
        st.neighbourhoodRoomsMean, st.neighbourhoodRoomsMost, st.leavingStoredMost,
        st.neighbourhoodBound, st.leavingImportance, st.leavingImportanceMost, st.lowRankBlocks,
        st.importanceTolerance, st.lowRankTotal, st.lowRankMost,
        st.importanceEntries - st.denseImportanceEntries, st.lowRankFullEntries);
    if (cacheState == "hit") {
      std::cout << fmt::format("Loaded from the cache {} in {:.2f} s; {:.2f} s in all.\n",
                               cacheFile.string(), loadSeconds, totalSeconds);
    } else {
      std::cout << fmt::format(
          "Built in {:.2f} s: candidates {:.2f}, patches {:.2f}, links {:.2f}, gather weights "
          "{:.2f}, importance "
          "{:.2f} ({} sweeps), light links {:.2f}, products {:.2f}, direct {:.2f} s.\n",
          totalSeconds, candidateSeconds, meshSeconds, linkSeconds, st.gatherSeconds,
          st.importanceSeconds, st.importanceIterations, st.lightLinkSeconds, st.productSeconds,
          st.directSeconds);
      std::cout << fmt::format(
          "Rays: {} direct, {} light links, {} gather. Cache: {}.\n", st.directRays,
          st.lightLinkRays, st.gatherRays,
          options.request.noCache ? std::string("disabled") : "written to " + cacheFile.string());
    }
  }
  return kExitOk;
}

}  // namespace

std::function<int()> addOperatorCommand(CLI::App& app) {
  auto options = std::make_shared<OperatorOptions>();
  CLI::App* cmd =
      app.add_subcommand("operator", "Build the transport operator of candidate luminaire cells");
  cmd->add_option("scene", options->scene, "Model: .obj, .ifc, .plan.json or .luxplan.json project")
      ->required()
      ->check(CLI::ExistingFile);
  study::OperatorRequest& r = options->request;
  cmd->add_option("--mount", r.mount,
                  "Candidate cells: free, ceiling (default) or pendant:H (m above floor)");
  auto* resolution =
      cmd->add_option(
             "--resolution", r.resolution,
             "Cells along the longest side of the model (default 64, cells at most 0.75 m)")
          ->check(CLI::Range(2, 4096));
  cmd->add_option("--spacing", r.spacing, "Cell size, m (instead of --resolution)")
      ->check(CLI::Range(0.01, 10.0))
      ->excludes(resolution);
  cmd->add_option("--clearance", r.clearance,
                  "Least distance of a cell from any surface, m (default 0.1)")
      ->check(CLI::Range(0.0, 5.0));
  cmd->add_option("--photometry", r.photometry,
                  "Luminaire at every candidate: " + photometry::extensionsInWords() +
                      " (default: the project's first luminaire)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--cache", r.cache,
                  "Cache directory (default $XDG_CACHE_HOME/luxplan or ~/.cache/luxplan)");
  cmd->add_flag("--no-cache", r.noCache, "Neither read nor write the cache");
  cmd->add_option("--json", options->json, "Write sizes, rays and timings as JSON to this file");
  addModelOptions(*cmd, options->model);
  addPartOptions(*cmd, options->part);
  cmd->add_option("--patch-size", r.radiosity.patchSize,
                  "Radiosity patch edge length, m (default 0.3)")
      ->check(CLI::Range(0.02, 5.0));
  cmd->add_option("--epsilon", r.radiosity.epsilon,
                  "Radiosity refinement threshold, m² (default 0.01)")
      ->check(CLI::Range(1e-6, 10.0));
  cmd->add_option("--solid-angle", r.op.solidAngle,
                  "Light-to-node links: largest solid angle of an accepted node, sr (default 0.02)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option(
         "--importance-tolerance", r.op.importanceTolerance,
         "Importance between rooms: relative tolerance of its low-rank blocks, 0 keeps them dense "
         "(default 3e-4)")
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--neighbourhood-bound", r.op.neighbourhoodBound,
                  "Importance of each room's samples solved on the rooms it reaches, grown until "
                  "at most this share "
                  "leaves a stored room; 0 solves on the whole building (default 3e-5)")
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_flag("--quiet,-q", options->quiet, "Print nothing but warnings and errors");
  return [options, cmd]() { return cmd->parsed() ? run(*options) : -1; };
}

}  // namespace luxplan::cli
