// SPDX-License-Identifier: MIT
#include "analysis.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "luxplan/core/error.h"
#include "luxplan/transport/solids.h"
#include "terminal.h"

namespace luxplan::cli {

std::vector<compliance::CalcGrid> roomGrids(const io::Project& project,
                                            const transport::RayCaster& caster,
                                            Diagnostics& diagnostics) {
  std::vector<compliance::CalcGrid> grids;
  for (std::size_t r = 0; r < project.scene.rooms.size(); ++r) {
    compliance::CalcGrid grid =
        compliance::makeGrid(project.scene, static_cast<int>(r), project.settings, diagnostics);
    // Grid points inside cupboards, counters or beds measure nothing a person sees: drop them.
    grid.excludeInsideFurniture(transport::insideFurniture(project.scene, caster, grid.points));
    grids.push_back(std::move(grid));
  }
  return grids;
}

std::vector<transport::GatherPoint> gridSamples(const std::vector<compliance::CalcGrid>& grids) {
  std::vector<transport::GatherPoint> samples;
  for (const compliance::CalcGrid& grid : grids)
    for (const Vec3& p : grid.points) samples.push_back({p, Vec3(0, 0, 1), 1.0, grid.room});
  return samples;
}

AnalysisResult analyze(const io::Project& project,
                       const std::vector<transport::SamplePoint>& probes,
                       const AnalysisOptions& options, Progress& progress,
                       Diagnostics& diagnostics) {
  const auto start = std::chrono::steady_clock::now();
  const Scene& scene = project.scene;
  AnalysisResult result;

  progress.report("building ray-casting structure", 0);
  const auto buildStart = std::chrono::steady_clock::now();
  std::unique_ptr<transport::RayCaster> ownCaster;
  if (!options.caster) ownCaster = std::make_unique<transport::RayCaster>(scene);
  const transport::RayCaster& caster = options.caster ? *options.caster : *ownCaster;
  result.buildSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - buildStart).count();

  // All grid points and the probes go through one parallel direct-light pass.
  result.grids = roomGrids(project, caster, diagnostics);
  std::vector<transport::SamplePoint> samples;
  for (const compliance::CalcGrid& grid : result.grids)
    for (const Vec3& p : grid.points) samples.push_back({p, Vec3(0, 0, 1)});
  const std::size_t gridSampleCount = samples.size();
  samples.insert(samples.end(), probes.begin(), probes.end());

  const std::vector<double> direct =
      transport::directIlluminance(scene.luminaires, samples, caster, progress, &result.direct);

  // Interreflections: hierarchical radiosity over the scene, gathered at the same points.
  std::vector<double> indirect(samples.size(), 0.0);
  if (options.interreflections) {
    result.transport = "direct + indirect (hierarchical radiosity)";
    std::unique_ptr<transport::RadiosityModel> ownModel;
    if (!options.model)
      ownModel =
          std::make_unique<transport::RadiosityModel>(scene, caster, options.radiosity, progress);
    const transport::RadiosityModel& model = options.model ? *options.model : *ownModel;
    result.radiosity = model.stats();
    if (model.mesh().fallbackRegions > 0)
      diagnostics.warn(
          fmt::format("patch mesh: {} of {} planar regions could not be remeshed within their "
                      "patch budget (slivers, "
                      "sub-millimetre edges or T-junctions); their faces were bisected to the "
                      "patch size instead",
                      model.mesh().fallbackRegions, model.mesh().regions.size()));
    const transport::RadiositySolution solution = transport::solveRadiosity(
        model, transport::patchDirectIrradiance(model, scene.luminaires, progress), progress);
    result.solveIterations = solution.iterations;
    result.solveResidual = solution.residual;
    result.solveConverged = solution.converged;
    result.solveSeconds = solution.seconds;
    if (!solution.converged)
      diagnostics.warn(
          fmt::format("radiosity did not converge in {} iterations (last relative change {:.2e})",
                      solution.iterations, solution.residual));
    std::vector<transport::GatherPoint> gather = gridSamples(result.grids);
    for (const auto& probe : probes) gather.push_back({probe.position, probe.normal, 1.0, -1});
    const auto gatherStart = std::chrono::steady_clock::now();
    indirect = transport::gatherIrradiance(model, solution, gather, progress, &result.gatherRays);
    result.gatherSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - gatherStart).count();
  }

  const double mf = project.settings.maintenanceFactor;
  std::size_t offset = 0;
  for (const compliance::CalcGrid& grid : result.grids) {
    std::vector<double> values(grid.points.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      values[k] = direct[offset + k] + indirect[offset + k];
    result.rooms.push_back(compliance::evaluateRoom(scene, grid, values, project.settings));
    std::vector<double> maintained = values;
    for (double& e : maintained) e *= mf;
    result.gridIlluminance.push_back(std::move(maintained));
    offset += grid.points.size();
  }
  for (std::size_t i = 0; i < probes.size(); ++i) {
    ProbeResult probe;
    probe.point = probes[i];
    probe.direct = mf * direct[gridSampleCount + i];
    probe.indirect = mf * indirect[gridSampleCount + i];
    probe.total = probe.direct + probe.indirect;
    result.probes.push_back(probe);
  }
  result.totalSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string roomTableText(const Scene& scene, const AnalysisResult& result) {
  Table table({"room", "area m²", "Em lx", "Emin lx", "Emax lx", "U0", "target Em", "target U0",
               "verdict"});
  for (const auto& r : result.rooms) {
    const Room& room = scene.rooms[static_cast<std::size_t>(r.room)];
    table.addRow({room.name, fmt::format("{:.1f}", r.areaM2), fmt::format("{:.0f}", r.average),
                  fmt::format("{:.0f}", r.minimum), fmt::format("{:.0f}", r.maximum),
                  fmt::format("{:.2f}", r.uniformity), fmt::format("{:.0f}", r.targetIlluminance),
                  fmt::format("{:.2f}", r.targetUniformity), r.pass ? "pass" : "FAIL"});
  }
  return table.render();
}

std::vector<transport::SamplePoint> readProbes(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string(), "cannot open file");
  std::string line;
  int lineNumber = 0;
  std::vector<transport::SamplePoint> probes;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) {
      const auto b = field.find_first_not_of(" \t");
      const auto e = field.find_last_not_of(" \t");
      fields.push_back(b == std::string::npos ? std::string() : field.substr(b, e - b + 1));
    }
    if (!header) {
      if (fields != std::vector<std::string>{"x", "y", "z", "nx", "ny", "nz"})
        throw Error(file.string(), lineNumber, "expected the header x,y,z,nx,ny,nz");
      header = true;
      continue;
    }
    if (fields.size() != 6)
      throw Error(file.string(), lineNumber,
                  "expected 6 values, found " + std::to_string(fields.size()));
    double v[6];
    for (int k = 0; k < 6; ++k) {
      std::size_t used = 0;
      try {
        v[k] = std::stod(fields[static_cast<std::size_t>(k)], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != fields[static_cast<std::size_t>(k)].size() || !std::isfinite(v[k]))
        throw Error(file.string(), lineNumber,
                    "value " + std::to_string(k + 1) + " (\"" +
                        fields[static_cast<std::size_t>(k)] + "\") is not a finite number");
    }
    const Vec3 normal(v[3], v[4], v[5]);
    if (normal.norm() < 1e-12)
      throw Error(file.string(), lineNumber, "the normal is the zero vector");
    probes.push_back({Vec3(v[0], v[1], v[2]), normal.normalized()});
  }
  if (!header) throw Error(file.string(), "empty file: expected the header x,y,z,nx,ny,nz");
  return probes;
}

}  // namespace luxplan::cli
