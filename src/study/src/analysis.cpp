// SPDX-License-Identifier: MIT
#include "luxplan/study/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <span>
#include <sstream>

#include "glare_estimate.h"
#include "luxplan/compliance/glare.h"
#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/core/text.h"
#include "luxplan/transport/solids.h"

namespace luxplan::study {

std::vector<compliance::CalcGrid> roomGrids(const io::Project& project,
                                            const transport::RayCaster& caster,
                                            Diagnostics& diagnostics,
                                            const std::vector<std::int32_t>& rooms) {
  std::vector<compliance::CalcGrid> grids;
  for (std::size_t r = 0; r < project.scene.rooms.size(); ++r) {
    if (!rooms.empty() &&
        !std::binary_search(rooms.begin(), rooms.end(), static_cast<std::int32_t>(r)))
      continue;
    compliance::CalcGrid grid =
        compliance::makeGrid(project.scene, static_cast<int>(r), project.settings, diagnostics);
    // Grid points inside cupboards, counters or beds measure nothing a person sees: drop them.
    grid.excludeInsideFurniture(transport::insideFurniture(project.scene, caster, grid.points));
    grids.push_back(std::move(grid));
  }
  return grids;
}

double surfaceSpacing(const compliance::CalcGrid& grid) {
  return std::clamp(grid.maxSpacing, 0.25, 1.0);
}

std::vector<transport::GatherPoint> gridSamples(const std::vector<compliance::CalcGrid>& grids) {
  std::vector<transport::GatherPoint> samples;
  for (const compliance::CalcGrid& grid : grids)
    for (const Vec3& p : grid.points) samples.push_back({p, Vec3(0, 0, 1), 1.0, grid.room});
  return samples;
}

namespace {

// Wall and ceiling points lying inside furniture (a wardrobe against a wall) are left out.
void dropCovered(const Scene& scene, const transport::RayCaster& caster,
                 std::vector<compliance::SurfaceSample>& samples, std::vector<double>* values) {
  std::vector<Vec3> positions;
  for (const auto& p : samples) positions.push_back(p.position);
  const std::vector<std::uint8_t> covered = transport::insideFurniture(scene, caster, positions);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (covered[k]) continue;
    samples[kept] = samples[k];
    if (values) (*values)[kept] = (*values)[k];
    ++kept;
  }
  samples.resize(kept);
  if (values) values->resize(kept);
}

// With interreflections the radiosity solution already holds the irradiance of every patch:
// B = ρ (E_direct + E_gathered), so E = B / ρ at each leaf (its direct part alone where ρ = 0).
// Gathering at thousands of wall points instead (near-field links at every corner) took 217 s
// against 11 s for the whole analysis of the apartment.
std::vector<RoomSurfaces> surfacesFromRadiosity(const Scene& scene,
                                                const std::vector<compliance::CalcGrid>& grids,
                                                const transport::RadiosityModel& model,
                                                const transport::RadiositySolution& solution,
                                                const transport::RayCaster& caster) {
  const transport::PatchMesh& mesh = model.mesh();
  const auto& leafOf = model.hierarchy().leafOfPatch();
  std::vector<RoomSurfaces> surfaces(grids.size());
  std::vector<int> roomSlot(scene.rooms.size(), -1);
  for (std::size_t r = 0; r < grids.size(); ++r) {
    roomSlot[static_cast<std::size_t>(grids[r].room)] = static_cast<int>(r);
    surfaces[r].spacing = model.settings().patchSize;
  }
  for (std::size_t p = 0; p < mesh.patchCount(); ++p) {
    const transport::PatchRegion& region = mesh.regions[mesh.patchRegion[p]];
    if (region.room < 0 ||
        (region.role != SurfaceRole::Wall && region.role != SurfaceRole::Ceiling))
      continue;
    const int slot = roomSlot[static_cast<std::size_t>(region.room)];
    if (slot < 0) continue;
    RoomSurfaces& s = surfaces[static_cast<std::size_t>(slot)];
    const double rho = region.reflectance;
    const double e = rho > 0 ? solution.radiosity[leafOf[p]] / rho : solution.leafDirect[p];
    const compliance::SurfaceSample sample{mesh.centroid(p) + 1e-4 * region.normal, region.normal,
                                           mesh.area(p)};
    if (region.role == SurfaceRole::Wall) {
      s.walls.push_back(sample);
      s.wallIlluminance.push_back(e);
    } else {
      s.ceiling.push_back(sample);
      s.ceilingIlluminance.push_back(e);
    }
  }
  for (RoomSurfaces& s : surfaces) {
    dropCovered(scene, caster, s.walls, &s.wallIlluminance);
    dropCovered(scene, caster, s.ceiling, &s.ceilingIlluminance);
  }
  return surfaces;
}

// Direct light only: points on the walls and ceiling, computed like the work-plane points.
std::vector<RoomSurfaces> surfacesFromPoints(const Scene& scene,
                                             const std::vector<compliance::CalcGrid>& grids,
                                             const transport::RayCaster& caster,
                                             Progress& progress) {
  std::vector<RoomSurfaces> surfaces;
  for (const compliance::CalcGrid& grid : grids) {
    RoomSurfaces s;
    s.spacing = surfaceSpacing(grid);
    s.walls = compliance::surfaceSamples(scene, grid.room, SurfaceRole::Wall, s.spacing);
    s.ceiling = compliance::surfaceSamples(scene, grid.room, SurfaceRole::Ceiling, s.spacing);
    dropCovered(scene, caster, s.walls, nullptr);
    dropCovered(scene, caster, s.ceiling, nullptr);
    for (auto [samples, values] :
         {std::pair{&s.walls, &s.wallIlluminance}, std::pair{&s.ceiling, &s.ceilingIlluminance}}) {
      std::vector<transport::SamplePoint> points;
      for (const auto& p : *samples) points.push_back({p.position, p.normal});
      *values = transport::directIlluminance(scene.luminaires, points, caster, progress);
    }
    surfaces.push_back(std::move(s));
  }
  return surfaces;
}

// What a room's observers see. Glare by the CIE 117 observer method: each observer's luminaires
// in view (one occlusion ray from the eye to each luminaire's photometric centre, as its direct
// light), their luminance and solid angle, and L_b = E_indirect / π at the eye facing the view;
// computed (initial) values, as L: the maintenance factor would lower both. Cylindrical
// illuminance at the same eyes: the direct part exact, the interreflected part the mean of the
// vertical illuminances gathered there for the eye's views; maintained, as every illuminance
// reported.
struct RoomViews {
  compliance::RoomGlare glare;
  compliance::CylindricalIlluminance cylindrical;
};
RoomViews roomViews(const Scene& scene, const transport::RayCaster& caster,
                    const std::vector<compliance::GlareObserver>& observers,
                    const compliance::RoomResult& room, std::span<const double> observerIndirect,
                    std::span<const double> eyeDirect, std::span<const double> eyeIndirect,
                    double maintenanceFactor, bool interreflections) {
  const std::size_t n = scene.luminaires.size(), eyes = eyeDirect.size();
  const std::vector<std::uint8_t> blocked =
      detail::hiddenFromEyes(caster, observers, scene.luminaires);
  auto visibleFrom = [&](std::size_t eye) {
    std::vector<std::uint8_t> visible(n);
    for (std::size_t i = 0; i < n; ++i) visible[i] = !blocked[eye * n + i];
    return visible;
  };

  RoomViews views;
  // Ez on the lattice's eyes (the positions the project names are for glare): each looks around
  // evenly, so the mean of its views' indirect vertical illuminances is a quadrature of Ez's.
  std::vector<double> indirectSum(eyes, 0.0);
  std::vector<int> viewCount(eyes, 0);
  std::vector<char> lattice(eyes, 1);
  for (std::size_t o = 0; o < observers.size(); ++o) {
    indirectSum[observers[o].eyeIndex] += observerIndirect[o];
    ++viewCount[observers[o].eyeIndex];
    if (!observers[o].name.empty()) lattice[observers[o].eyeIndex] = 0;
  }
  const std::vector<Vec3> eyeAt = compliance::eyesOf(observers);
  std::vector<double> cylindrical, horizontal;
  for (std::size_t e = 0; e < eyes; ++e) {
    if (!lattice[e]) continue;
    cylindrical.push_back(maintenanceFactor * (compliance::directCylindricalIlluminance(
                                                   scene.luminaires, eyeAt[e], visibleFrom(e)) +
                                               indirectSum[e] / viewCount[e]));
    horizontal.push_back(maintenanceFactor * (eyeDirect[e] + eyeIndirect[e]));
  }
  views.cylindrical = compliance::cylindricalStatistics(
      cylindrical, horizontal,
      scene.rooms[static_cast<std::size_t>(room.room)].calculation.targetCylindrical);

  std::vector<double> sums(observers.size(), 0.0), backgrounds(observers.size(), 0.0);
  if (!interreflections) {
    views.glare = compliance::judgeGlare(
        room.targetUgrLimit, observers, sums, backgrounds,
        "UGR needs the interreflected light for its background luminance: analyse "
        "with interreflections (on by default)");
    return views;
  }
  std::string unrated;
  for (std::size_t o = 0; o < observers.size(); ++o) {
    const compliance::ObserverGlare seen = compliance::observerGlare(
        scene.luminaires, observers[o], visibleFrom(observers[o].eyeIndex));
    if (!seen.withoutArea.empty() && unrated.empty())
      unrated =
          fmt::format("luminaire {} is in view but its photometry ({}) gives no luminous area",
                      scene.luminaires[seen.withoutArea.front()].id,
                      scene.luminaires[seen.withoutArea.front()].photometrySource);
    sums[o] = seen.ugrSum;
    backgrounds[o] = observerIndirect[o] / std::numbers::pi;
  }
  views.glare = compliance::judgeGlare(room.targetUgrLimit, observers, sums, backgrounds, unrated);
  return views;
}

}  // namespace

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
  result.grids = roomGrids(project, caster, diagnostics, options.rooms);
  for (std::size_t r = 0; r < options.unlitPoints.size() && r < result.grids.size(); ++r)
    if (!options.unlitPoints[r].empty()) result.grids[r].excludeUnlit(options.unlitPoints[r]);
  std::vector<transport::SamplePoint> samples;
  for (const compliance::CalcGrid& grid : result.grids)
    for (const Vec3& p : grid.points) samples.push_back({p, Vec3(0, 0, 1)});
  const std::size_t gridSampleCount = samples.size();
  samples.insert(samples.end(), probes.begin(), probes.end());
  // The glare observers of each room, after the probes: their eyes, facing the view, receive
  // the indirect vertical illuminance that gives L_b (CIE 117). Then each eye once more, facing
  // up: the horizontal illuminance of the modelling ratio.
  std::vector<std::vector<compliance::GlareObserver>> observers;
  for (const compliance::CalcGrid& grid : result.grids) {
    observers.push_back(compliance::glareObservers(scene, grid, project.settings.glare));
    for (const auto& o : observers.back()) samples.push_back({o.eye, o.direction});
  }
  std::size_t observerOffset = gridSampleCount + probes.size();
  std::size_t eyeOffset = samples.size();
  for (const auto& room : observers)
    for (const Vec3& eye : compliance::eyesOf(room)) samples.push_back({eye, Vec3(0, 0, 1)});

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
      diagnostics.warn(fmt::format(
          "patch mesh: {} of {} planar regions could not be remeshed within their patch "
          "budget (slivers, sub-millimetre edges or T-junctions); their faces were "
          "bisected to the patch size instead",
          model.mesh().fallbackRegions, model.mesh().regions.size()));
    std::vector<transport::GatherPoint> gather = gridSamples(result.grids);
    for (const auto& probe : probes) gather.push_back({probe.position, probe.normal, 1.0, -1});
    // The eyes are no work-plane points: left out of the light's share probe, so that the work
    // plane's numbers do not depend on where observers stand.
    for (std::size_t r = 0; r < observers.size(); ++r)
      for (const auto& o : observers[r])
        gather.push_back({o.eye, o.direction, 1.0, result.grids[r].room, false});
    for (std::size_t r = 0; r < observers.size(); ++r)
      for (const Vec3& eye : compliance::eyesOf(observers[r]))
        gather.push_back({eye, Vec3(0, 0, 1), 1.0, result.grids[r].room, false});
    LUXPLAN_CHECK(!options.lightCache || !options.lightCache->isAside());
    transport::LightAdaptiveResult adaptive = transport::solveAndGatherForLight(
        model,
        transport::patchDirectIrradiance(
            model, scene.luminaires, progress,
            options.lightCache ? &options.lightCache->direct : nullptr),
        gather, direct, progress, options.lightCache);
    const transport::RadiositySolution& solution = adaptive.solution;
    result.lightRefinement = adaptive.refinement;
    result.solveIterations = solution.iterations;
    result.solveResidual = solution.residual;
    result.solveConverged = solution.converged;
    result.solveSeconds = solution.seconds;
    if (!solution.converged)
      diagnostics.warn(
          fmt::format("radiosity did not converge in {} iterations (last relative change {:.2e})",
                      solution.iterations, solution.residual));
    indirect = std::move(adaptive.irradiance);
    result.gatherRays = adaptive.gatherRays;
    result.gatherSeconds = adaptive.gatherSeconds;
    if (options.surfaces)
      result.surfaces = surfacesFromRadiosity(scene, result.grids, model, solution, caster);
  } else if (options.surfaces) {
    result.surfaces = surfacesFromPoints(scene, result.grids, caster, progress);
  }

  const double mf = project.settings.maintenanceFactor;
  std::size_t offset = 0;
  for (std::size_t r = 0; r < result.grids.size(); ++r) {
    const compliance::CalcGrid& grid = result.grids[r];
    std::vector<double> values(grid.points.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      values[k] = direct[offset + k] + indirect[offset + k];
    compliance::RoomResult room = compliance::evaluateRoom(scene, grid, values, project.settings);
    if (options.surfaces) {
      RoomSurfaces& s = result.surfaces[r];
      std::vector<double>& wall = s.wallIlluminance;
      std::vector<double>& ceiling = s.ceilingIlluminance;
      compliance::applySurfaceResults(room, compliance::surfaceStatistics(s.walls, wall, mf),
                                      compliance::surfaceStatistics(s.ceiling, ceiling, mf),
                                      project.settings);
      for (double& e : wall) e *= mf;
      for (double& e : ceiling) e *= mf;
    }
    const std::size_t eyes = compliance::eyesOf(observers[r]).size();
    const RoomViews views =
        roomViews(scene, caster, observers[r], room,
                  std::span(indirect).subspan(observerOffset, observers[r].size()),
                  std::span(direct).subspan(eyeOffset, eyes),
                  std::span(indirect).subspan(eyeOffset, eyes), mf, options.interreflections);
    compliance::applyGlare(room, views.glare, views.cylindrical);
    observerOffset += observers[r].size();
    eyeOffset += eyes;
    result.rooms.push_back(std::move(room));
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

std::vector<transport::SamplePoint> readProbes(const std::filesystem::path& file) {
  std::ifstream in = openInputFile(file);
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
    const Vec3 position(v[0], v[1], v[2]);
    if (position.cwiseAbs().maxCoeff() > limits::kCoordinateM)
      throw Error(
          file.string(), lineNumber,
          fmt::format("the point is more than {:g} m from the origin", limits::kCoordinateM));
    // Scaled first: the norm of (1e200, 1e200, 1e200) overflows.
    const Vec3 normal = Vec3(v[3], v[4], v[5]).stableNormalized();
    if (!(normal.squaredNorm() > 0.5))
      throw Error(file.string(), lineNumber, "the normal is the zero vector");
    probes.push_back({position, normal});
  }
  if (!header) throw Error(file.string(), "empty file: expected the header x,y,z,nx,ny,nz");
  return probes;
}

}  // namespace luxplan::study
