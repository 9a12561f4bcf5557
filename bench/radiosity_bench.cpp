// SPDX-License-Identifier: MIT
// Hierarchical radiosity cost against patch size: patches, nodes, links, rays, memory and the
// time of each stage, with the growth of links against patches, beside what the dense
// reference solver would cost on the same patches.
// Usage: radiosity_bench [MODEL] [--sizes 0.6,0.3,0.15]. Prints a table and one JSON line.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "luxplan/compliance/grid.h"
#include "luxplan/io/project.h"
#include "luxplan/transport/radiosity.h"
#include "luxplan/transport/reference_radiosity.h"

using namespace luxplan;
using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Row {
  double patchSize = 0;
  transport::RadiosityStats stats;
  double directSeconds = 0, solveSeconds = 0, gatherSeconds = 0;
  int iterations = 0;
  bool converged = false;
  std::uint64_t gatherRays = 0;
  transport::ReferenceCost dense;
  double denseSeconds = 0;  // dense rays at the measured ray rate (a lower bound), s
};

// Occlusion rays per second (batched, in parallel) between random patch-centroid pairs, the
// rays the dense reference would cast.
double measureRayRate(const transport::RadiosityModel& model) {
  const transport::PatchMesh& mesh = model.mesh();
  const std::size_t n = mesh.patchCount();
  if (n < 2) return 1.0;
  std::vector<transport::Segment> segments(1u << 20);
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  auto next = [&]() {  // splitmix64
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<std::size_t>((z ^ (z >> 31)) % n);
  };
  for (transport::Segment& s : segments) {
    const std::size_t a = next(), b = next();
    s = {mesh.centroid(a) + 1e-4 * mesh.normal(a), mesh.centroid(b) + 1e-4 * mesh.normal(b)};
  }
  std::vector<std::uint8_t> blocked(segments.size());
  const auto start = Clock::now();
  model.caster().occluded(segments, blocked);
  return static_cast<double>(segments.size()) / std::max(1e-9, secondsSince(start));
}

// Slope of the least-squares line through (log x, log y).
double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double d = n * sxx - sx * sx;
  return d != 0 ? (n * sxy - sx * sy) / d : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string model = LUXPLAN_BENCH_DEFAULT_MODEL;
  std::vector<double> sizes{0.6, 0.3, 0.15};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sizes" && i + 1 < argc) {
      sizes.clear();
      std::stringstream list(argv[++i]);
      for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::stod(item));
    } else {
      model = a;
    }
  }
  try {
    Diagnostics diagnostics;
    io::Project project = io::loadProject(model, io::LoadOptions{}, diagnostics);
    Scene& scene = project.scene;
    bench::ensureLuminaires(scene);
    std::vector<transport::GatherPoint> points;
    for (std::size_t r = 0; r < scene.rooms.size(); ++r)
      for (const Vec3& p :
           compliance::makeGrid(scene, static_cast<int>(r), project.settings, diagnostics).points) {
        transport::GatherPoint g;
        g.position = p;
        g.room = static_cast<std::int32_t>(r);
        points.push_back(g);
      }

    const transport::RayCaster caster(scene);
    const transport::RadiositySettings defaults;
    constexpr int kDensePairs = 16;  // the reference's outer samples per patch pair in the tests
    std::vector<Row> rows;
    double rayRate = 0;  // rays/s of patch-to-patch segments, measured on the first model
    for (double size : sizes) {
      transport::RadiositySettings settings = defaults;
      settings.patchSize = size;
      Row row;
      row.patchSize = size;
      const transport::RadiosityModel hr(scene, caster, settings, Progress::none());
      row.stats = hr.stats();
      auto start = Clock::now();
      std::vector<double> direct =
          transport::patchDirectIrradiance(hr, scene.luminaires, Progress::none());
      row.directSeconds = secondsSince(start);
      const transport::RadiositySolution solution =
          transport::solveRadiosity(hr, std::move(direct), Progress::none());
      row.solveSeconds = solution.seconds;
      row.iterations = solution.iterations;
      row.converged = solution.converged;
      start = Clock::now();
      transport::gatherIrradiance(hr, solution, points, Progress::none(), &row.gatherRays);
      row.gatherSeconds = secondsSince(start);
      row.dense = transport::referenceCost(row.stats.patches, kDensePairs);
      if (rayRate <= 0) rayRate = measureRayRate(hr);
      row.denseSeconds = static_cast<double>(row.dense.maxRays) / rayRate;
      rows.push_back(row);
    }
    std::vector<double> patches, links;
    for (const Row& r : rows) {
      patches.push_back(static_cast<double>(r.stats.patches));
      links.push_back(static_cast<double>(std::max<std::size_t>(1, r.stats.links)));
    }
    const double slope = rows.size() >= 2 ? logLogSlope(patches, links) : 0.0;

    constexpr double kMiB = 1024.0 * 1024.0;
    fmt::print("radiosity benchmark: {} ({} triangles, {} rooms, {} luminaires, {} grid points)\n",
               model, scene.triangleCount(), scene.rooms.size(), scene.luminaires.size(),
               points.size());
    fmt::print(
        "settings: default RadiositySettings (epsilon {}, minArea {}, visibilityRays {}, tolerance "
        "{}) but patch size\n",
        defaults.epsilon, defaults.minArea, defaults.visibilityRays, defaults.tolerance);
    fmt::print(
        "{:>6} {:>9} {:>9} {:>10} {:>11} {:>8} {:>8} {:>8} {:>8} {:>5} {:>8} {:>8} | {:>14} {:>10} "
        "{:>10}\n",
        "patch", "patches", "nodes", "links", "link rays", "MiB", "mesh s", "link s", "solve s",
        "iter", "gather s", "direct s", "dense pairs", "dense MiB", "dense ~s");
    for (const Row& r : rows)
      fmt::print(
          "{:>6.2f} {:>9} {:>9} {:>10} {:>11} {:>8.1f} {:>8.2f} {:>8.2f} {:>8.3f} {:>4}{} {:>8.3f} "
          "{:>8.3f} | {:>14} {:>10.0f} {:>10.0f}\n",
          r.patchSize, r.stats.patches, r.stats.nodes, r.stats.links, r.stats.visibilityRays,
          static_cast<double>(r.stats.memoryBytes) / kMiB, r.stats.meshSeconds, r.stats.linkSeconds,
          r.solveSeconds, r.iterations, r.converged ? ' ' : '!', r.gatherSeconds, r.directSeconds,
          r.dense.pairs, static_cast<double>(r.dense.matrixBytes) / kMiB, r.denseSeconds);
    fmt::print("slope of log(links) against log(patches): {:.3f} (dense: 2)\n", slope);
    fmt::print(
        "dense reference: {} rays per patch pair (before back-face culling), at most {} patches; "
        "~s: its rays\n"
        "at {:.1f} Mrays/s (measured, patch-to-patch segments), a lower bound. \"!\" after iter: "
        "not converged\n",
        kDensePairs, transport::ReferenceRadiosity::kMaxPatches, rayRate / 1e6);

    std::string json = fmt::format(
        "{{\"benchmark\":\"radiosity\",\"model\":\"{}\",\"triangles\":{},\"rooms\":{},"
        "\"luminaires\":{},"
        "\"grid_points\":{},\"ray_rate\":{:.0f},\"epsilon\":{},\"min_area\":{},\"visibility_rays\":"
        "{},\"links_patches_slope\":{:.4f},\"rows\":[",
        model, scene.triangleCount(), scene.rooms.size(), scene.luminaires.size(), points.size(),
        rayRate, defaults.epsilon, defaults.minArea, defaults.visibilityRays, slope);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      json += fmt::format(
          "{}{{\"patch_size\":{},\"patches\":{},\"nodes\":{},\"regions\":{},\"links\":{},\"link_"
          "rays\":{},"
          "\"candidate_pairs\":{},\"memory_bytes\":{},\"mesh_s\":{:.4f},\"link_s\":{:.4f},\"direct_"
          "s\":{:.4f},"
          "\"solve_s\":{:.4f},\"iterations\":{},\"converged\":{},\"gather_s\":{:.4f},\"gather_"
          "rays\":{},"
          "\"dense_pairs\":{},\"dense_max_rays\":{},\"dense_matrix_bytes\":{},\"dense_estimate_s\":"
          "{:.1f}}}",
          i ? "," : "", r.patchSize, r.stats.patches, r.stats.nodes, r.stats.regions, r.stats.links,
          r.stats.visibilityRays, r.stats.candidatePairs, r.stats.memoryBytes, r.stats.meshSeconds,
          r.stats.linkSeconds, r.directSeconds, r.solveSeconds, r.iterations, r.converged,
          r.gatherSeconds, r.gatherRays, r.dense.pairs, r.dense.maxRays, r.dense.matrixBytes,
          r.denseSeconds);
    }
    json += "]}";
    fmt::print("{}\n", json);
  } catch (const std::exception& e) {
    fmt::print(stderr, "radiosity_bench: {}\n", e.what());
    return 1;
  }
  return 0;
}
