// SPDX-License-Identifier: MIT
// `luxplan analyze`: per-room illuminance and compliance of a luminaire layout.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "luxplan/core/error.h"
#include "luxplan/core/version.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/luminaire_file.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/report/exports.h"
#include "luxplan/study/analysis.h"
#include "luxplan/study/report_builder.h"
#include "model_options.h"
#include "report_outputs.h"
#include "room_table.h"
#include "terminal.h"

namespace luxplan::cli {
namespace {

struct AnalyzeOptions {
  std::string scene;
  std::string luminaires;
  std::string probes;
  std::string json;
  std::string csv;
  ModelOptions model;
  study::RoomSelection part;
  std::optional<double> maintenanceFactor;
  std::string gridRule;
  std::optional<double> border;
  std::optional<double> workPlaneHeight;
  std::optional<double> gridSpacing;
  bool directOnly = false;
  transport::RadiositySettings radiosity;
  bool gridPoints = false;
  bool quiet = false;
  ReportRequest report;
};

nlohmann::json settingsJson(const io::Project& project, const study::AnalysisResult& result,
                            const AnalyzeOptions& options) {
  const compliance::Settings& s = project.settings;
  const transport::RadiositySettings& rs = options.radiosity;
  nlohmann::json radiosity = nullptr;
  if (!options.directOnly)
    radiosity = {{"method", "hierarchical radiosity, gather + push-pull"},
                 {"patch_size_m", rs.patchSize},
                 {"epsilon_m2", rs.epsilon},
                 {"min_area_m2", rs.minArea},
                 {"visibility_rays", rs.visibilityRays},
                 {"tolerance", rs.tolerance},
                 {"light_refinement_passes", rs.lightPasses},
                 {"light_epsilon_m2", rs.lightEpsilon},
                 {"links_after_light_refinement", result.lightRefinement.links},
                 {"solver", rs.gaussSeidel ? "Gauss-Seidel" : "Jacobi"},
                 {"direct_samples_per_patch", rs.directSamples},
                 {"iterations", result.solveIterations},
                 {"residual", result.solveResidual},
                 {"converged", result.solveConverged}};
  return {{"radiosity", radiosity},
          {"maintenance_factor", s.maintenanceFactor},
          {"grid_rule", compliance::toString(s.gridRule)},
          {"grid_points", "cell centres, d/p rounded as the rule says, p = 0.2*5^log10(d) <= 10 m"},
          {"border_m", s.borderZone},
          {"workplane_height_m", s.workPlaneHeight},
          {"grid_spacing_m",
           s.gridSpacing ? nlohmann::json(*s.gridSpacing) : nlohmann::json("EN 12464-1 rule")},
          {"transport", result.transport},
          {"values", "maintained illuminance = computed x maintenance factor"},
          {"visibility", "one Embree occlusion ray per luminaire and point"},
          {"furniture", "grid points inside closed furniture are excluded"}};
}

std::string csvText(const Scene& scene, const study::AnalysisResult& result,
                    double maintenanceFactor) {
  std::string out =
      "room,storey,type,area_m2,points,Em_lx,Emin_lx,Emax_lx,U0,target_Em_lx,target_U0,target_Ra,"
      "Ra_min,Ra_verdict,"
      "pass,maintenance_factor,transport\n";
  auto quote = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (const auto& r : result.rooms) {
    const Room& room = scene.rooms[static_cast<std::size_t>(r.room)];
    const compliance::ColourRendering& ra = r.colourRendering;
    out += fmt::format(
        "{},{},{},{:.3f},{},{:.2f},{:.2f},{:.2f},{:.4f},{:.1f},{:.2f},{},{},{},{},{:.3f},{}\n",
        quote(room.name), quote(room.storey), quote(room.type), r.areaM2, r.pointCount, r.average,
        r.minimum, r.maximum, r.uniformity, r.targetIlluminance, r.targetUniformity,
        ra.required ? fmt::format("{:g}", *ra.required) : "",
        ra.lowest ? fmt::format("{:g}", *ra.lowest) : "", compliance::toString(ra.verdict),
        r.pass ? "true" : "false", maintenanceFactor, quote(result.transport));
  }
  if (!result.probes.empty()) {
    out += "\nprobe,x,y,z,nx,ny,nz,E_lx,E_direct_lx,E_indirect_lx\n";
    for (std::size_t i = 0; i < result.probes.size(); ++i) {
      const study::ProbeResult& p = result.probes[i];
      out += fmt::format("{},{},{},{},{},{},{},{:.4f},{:.4f},{:.4f}\n", i + 1, p.point.position.x(),
                         p.point.position.y(), p.point.position.z(), p.point.normal.x(),
                         p.point.normal.y(), p.point.normal.z(), p.total, p.direct, p.indirect);
    }
  }
  return out;
}

int run(const AnalyzeOptions& options) {
  checkWritable(options.json);
  checkWritable(options.csv);
  checkReportTargets(options.report);
  Diagnostics diagnostics;
  io::Project project = io::loadProject(options.scene, loadOptionsOf(options.model), diagnostics);
  const std::vector<std::int32_t> part =
      study::selectRooms(project.scene, options.part, options.scene);
  const std::string partText =
      options.part.all() ? std::string() : study::describe(project.scene, options.part, part);
  if (!options.luminaires.empty())
    project.scene.luminaires = io::readLuminaireFile(options.luminaires, diagnostics);
  if (options.maintenanceFactor) project.settings.maintenanceFactor = *options.maintenanceFactor;
  if (!options.gridRule.empty())
    project.settings.gridRule = *compliance::parseGridRule(options.gridRule);
  if (options.border) project.settings.borderZone = *options.border;
  if (options.workPlaneHeight) project.settings.workPlaneHeight = *options.workPlaneHeight;
  if (options.gridSpacing) project.settings.gridSpacing = *options.gridSpacing;
  std::vector<transport::SamplePoint> probes;
  if (!options.probes.empty()) probes = study::readProbes(options.probes);
  if (project.scene.luminaires.empty())
    diagnostics.warn(options.scene +
                     ": no luminaires (give --luminaires L.json or list them in the project)");

  ProgressBar bar(!options.quiet);
  study::AnalysisOptions analysisOptions;
  analysisOptions.interreflections = !options.directOnly;
  analysisOptions.radiosity = options.radiosity;
  analysisOptions.rooms = part;
  study::AnalysisResult result =
      study::analyze(project, probes, analysisOptions, bar.progress(), diagnostics);
  bar.finish();
  for (const std::string& w : diagnostics.warnings) spdlog::warn("{}", w);

  const Scene& scene = project.scene;
  const report::Report report = study::buildReport(
      project, result, {"analyze", !options.directOnly, options.radiosity, partText}, diagnostics);
  // Every output is staged before any is committed: an error leaves nothing half-written.
  io::AtomicOutputs outputs;
  if (!options.json.empty()) {
    nlohmann::json doc;
    doc["luxplan_version"] = luxplan::version();
    doc["model"] = project.file.string();
    doc["transport"] = result.transport;
    doc["settings"] = settingsJson(project, result, options);
    doc["part"] = nullptr;  // the whole building
    if (!partText.empty()) {
      nlohmann::json names = nlohmann::json::array();
      for (std::int32_t r : part) names.push_back(scene.rooms[static_cast<std::size_t>(r)].name);
      doc["part"] = {
          {"description", partText},
          {"storeys", options.part.storeys},
          {"rooms_named", options.part.rooms},
          {"rooms", names},
          {"light", "every luminaire of the model and the whole model's interreflections count"}};
    }
    doc["rooms"] = nlohmann::json::array();
    // The rooms as the compliance report writes them, so both carry the same keys and numbers.
    for (const report::RoomResult& room : report.rooms)
      doc["rooms"].push_back(report::roomJson(room, options.gridPoints));
    doc["luminaires"] = nlohmann::json::array();
    for (const Luminaire& l : scene.luminaires)
      doc["luminaires"].push_back({{"id", l.id},
                                   {"position", {l.position.x(), l.position.y(), l.position.z()}},
                                   {"aim", {l.aim.x(), l.aim.y(), l.aim.z()}},
                                   {"spin_deg", l.spinDeg},
                                   {"photometry", l.photometrySource},
                                   {"flux_lm", l.photometry->flux()},
                                   {"power_w", l.powerW}});
    doc["probes"] = nlohmann::json::array();
    for (const study::ProbeResult& p : result.probes)
      doc["probes"].push_back(
          {{"position", {p.point.position.x(), p.point.position.y(), p.point.position.z()}},
           {"normal", {p.point.normal.x(), p.point.normal.y(), p.point.normal.z()}},
           {"E_lx", p.total},
           {"E_direct_lx", p.direct},
           {"E_indirect_lx", p.indirect}});
    doc["warnings"] = diagnostics.warnings;
    doc["statistics"] = {{"triangles", scene.triangleCount()},
                         {"rays", result.direct.rays},
                         {"direct_seconds", result.direct.seconds},
                         {"build_seconds", result.buildSeconds},
                         {"patches", result.radiosity.patches},
                         {"nodes", result.radiosity.nodes},
                         {"links", result.radiosity.links},
                         {"link_rays", result.radiosity.visibilityRays},
                         {"gather_rays", result.gatherRays},
                         {"mesh_seconds", result.radiosity.meshSeconds},
                         {"link_seconds", result.radiosity.linkSeconds},
                         {"light_links", result.lightRefinement.links},
                         {"light_link_rays", result.lightRefinement.visibilityRays},
                         {"light_refinement_seconds", result.lightRefinement.seconds},
                         {"solve_seconds", result.solveSeconds},
                         {"gather_seconds", result.gatherSeconds},
                         {"radiosity_memory_bytes", result.radiosity.memoryBytes},
                         {"faces_facing_no_room", result.radiosity.outsideFaces},
                         {"faces_facing_no_room_area_m2", result.radiosity.outsideArea},
                         {"small_regions_left_out", result.radiosity.smallRegions},
                         {"small_regions_left_out_area_m2", result.radiosity.smallArea},
                         {"total_seconds", result.totalSeconds}};
    outputs.stage(options.json, doc.dump(2) + "\n");
  }
  if (!options.csv.empty())
    outputs.stage(options.csv, csvText(scene, result, project.settings.maintenanceFactor));
  const double pdfSeconds = stageReports(outputs, options.report, report);
  outputs.commit();

  if (!options.quiet) {
    std::cout << fmt::format("{} — {} rooms, {} luminaires, {} triangles\n", project.name,
                             scene.rooms.size(), scene.luminaires.size(), scene.triangleCount());
    if (!partText.empty())
      std::cout << fmt::format(
          "Part: {}; the light of every luminaire and the whole model counts.\n", partText);
    std::cout << fmt::format(
        "Light transport: {}. Maintained illuminance (maintenance factor {:.2f}) on the "
        "work plane, {} grid.\n\n",
        result.transport, project.settings.maintenanceFactor,
        compliance::toString(project.settings.gridRule));
    std::cout << roomTableText(scene, result);
    std::size_t failing = 0;
    for (const auto& r : result.rooms) failing += r.pass ? 0 : 1;
    std::cout << fmt::format("\n{} of {} rooms meet their target. {:.2f} s in all.\n",
                             result.rooms.size() - failing, result.rooms.size(),
                             result.totalSeconds);
    if (!options.directOnly)
      std::cout << fmt::format(
          "Radiosity: {} patches, {} links ({} after refinement for this light), {} iterations "
          "(change {:.1e}); patch size {} m, epsilon {} m² (for this light {} m²), {} rays per "
          "link.\n",
          result.radiosity.patches, result.radiosity.links, result.lightRefinement.links,
          result.solveIterations, result.solveResidual, options.radiosity.patchSize,
          options.radiosity.epsilon, options.radiosity.lightEpsilon,
          options.radiosity.visibilityRays);
    if (!options.directOnly &&
        (result.radiosity.outsideFaces > 0 || result.radiosity.smallRegions > 0))
      std::cout << fmt::format(
          "Not patches (they block light, reflect none): {:.1f} m² of faces facing no room, "
          "{:.2f} m² of parts under the minimum patch area.\n",
          result.radiosity.outsideArea, result.radiosity.smallArea);
    std::size_t excluded = 0;
    for (const auto& g : result.grids) excluded += g.excludedInsideFurniture;
    if (excluded > 0)
      std::cout << fmt::format(
          "{} grid points inside furniture were left out (listed per room in --json).\n", excluded);
    if (!options.report.pdf.empty())
      std::cout << fmt::format("Report written to {} ({:.2f} s).\n", options.report.pdf,
                               pdfSeconds);
    if (!result.probes.empty()) {
      Table probeTable({"probe", "x", "y", "z", "E lx", "E direct lx", "E indirect lx"});
      for (std::size_t i = 0; i < result.probes.size(); ++i) {
        const study::ProbeResult& p = result.probes[i];
        probeTable.addRow({std::to_string(i + 1), fmt::format("{:.3f}", p.point.position.x()),
                           fmt::format("{:.3f}", p.point.position.y()),
                           fmt::format("{:.3f}", p.point.position.z()),
                           fmt::format("{:.2f}", p.total), fmt::format("{:.2f}", p.direct),
                           fmt::format("{:.2f}", p.indirect)});
      }
      std::cout << "\n" << probeTable.render();
    }
  }
  return report.allPass ? kExitOk : kExitNonCompliant;
}

}  // namespace

std::function<int()> addAnalyzeCommand(CLI::App& app) {
  auto options = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd =
      app.add_subcommand("analyze", "Illuminance per room and compliance of a luminaire layout");
  cmd->footer(
      "Exit code 0 when every room meets its requirements, 3 when any room fails (all outputs are "
      "still written), 2 on bad input.");
  cmd->add_option("scene", options->scene, "Model: .obj, .ifc, .plan.json or .luxplan.json project")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--luminaires,-l", options->luminaires,
                  "Luminaire layout JSON (replaces the project's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--probes", options->probes, "CSV of probe points with header x,y,z,nx,ny,nz (m)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", options->json, "Write results as JSON to this file");
  cmd->add_option("--csv", options->csv, "Write per-room results (and probes) as CSV to this file");
  addModelOptions(*cmd, options->model);
  addPartOptions(*cmd, options->part);
  cmd->add_option("--maintenance-factor", options->maintenanceFactor,
                  "Maintenance factor (default 0.80)")
      ->check(CLI::Range(0.01, 1.0));
  cmd->add_option("--grid-rule", options->gridRule, "Grid point rule (default EN12464-1:2021)")
      ->check(CLI::IsMember({"EN12464-1:2021", "EN12464-1:2011", "2021", "2011"}));
  cmd->add_option("--border", options->border, "Border zone excluded along walls, m (default 0.5)")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--workplane-height", options->workPlaneHeight,
                  "Work-plane height above floor, m (default 0.80)")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--grid-spacing", options->gridSpacing,
                  "Force this grid spacing in every room, m (default: the EN 12464-1 rule)")
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_flag("--direct-only", options->directOnly,
                "Compute direct light only (no interreflections)");
  cmd->add_option("--patch-size", options->radiosity.patchSize,
                  "Radiosity patch edge length, m (default 0.3)")
      ->check(CLI::Range(0.02, 5.0));
  cmd->add_option("--epsilon", options->radiosity.epsilon,
                  "Radiosity refinement threshold on A_i F_ij, m² (default 0.01)")
      ->check(CLI::Range(1e-6, 10.0));
  cmd->add_option("--light-epsilon", options->radiosity.lightEpsilon,
                  "Refinement of links and gather for this layout's light: A_i F_ij bound, m², "
                  "scaled by the "
                  "share of interreflected light (default 0.0015)")
      ->check(CLI::Range(1e-6, 10.0));
  cmd->add_option("--light-passes", options->radiosity.lightPasses,
                  "Passes of refinement for this layout's light; 0: light-independent links only "
                  "(default 1)")
      ->check(CLI::Range(0, 4));
  cmd->add_option("--visibility-rays", options->radiosity.visibilityRays,
                  "Rays per radiosity link (default 8)")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--tolerance", options->radiosity.tolerance,
                  "Radiosity stop: relative change of total radiosity (default 1e-4)")
      ->check(CLI::Range(1e-9, 0.1));
  cmd->add_flag("--grid-points", options->gridPoints,
                "Include every grid point [x, y, z, E_lx] in the --json output");
  addReportOptions(cmd, options->report);
  cmd->add_flag("--quiet,-q", options->quiet, "Print nothing but warnings and errors");
  return [options, cmd]() { return cmd->parsed() ? run(*options) : -1; };
}

}  // namespace luxplan::cli
