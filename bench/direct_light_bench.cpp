// SPDX-License-Identifier: MIT
// Direct-illuminance throughput: rays per second of luxplan's analysis path against a bare
// Embree occlusion loop (rtcOccluded1 in a TBB loop) over the very same segments.
// Usage: direct_light_bench [MODEL] [--repeat N]. Prints a table and one JSON line.
#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "bare_embree.h"
#include "bench_support.h"
#include "luxplan/compliance/grid.h"
#include "luxplan/io/project.h"
#include "luxplan/transport/direct_light.h"

using namespace luxplan;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string model = LUXPLAN_BENCH_DEFAULT_MODEL;
  int repeat = 7;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::stoi(argv[++i]));
    else
      model = a;
  }
  Diagnostics diagnostics;
  io::Project project = io::loadProject(model, io::LoadOptions{}, diagnostics);
  Scene& scene = project.scene;
  bench::ensureLuminaires(scene);
  std::vector<transport::SamplePoint> points;
  for (std::size_t r = 0; r < scene.rooms.size(); ++r)
    for (const Vec3& p :
         compliance::makeGrid(scene, static_cast<int>(r), project.settings, diagnostics).points)
      points.push_back({p, Vec3(0, 0, 1)});
  // Denser than the standard's grid so each run takes long enough to time.
  const std::size_t basePoints = points.size();
  for (std::size_t k = 0; k < basePoints; ++k)
    for (double dx : {-0.05, 0.05})
      points.push_back({points[k].position + Vec3(dx, 0.03, 0), Vec3(0, 0, 1)});

  const transport::RayCaster caster(scene);
  std::vector<double> analysisRate, bareRate;
  std::uint64_t rays = 0;
  for (int run = 0; run < repeat; ++run) {
    transport::DirectStats stats;
    transport::directIlluminance(scene.luminaires, points, caster, Progress::none(), &stats);
    rays = stats.rays;
    analysisRate.push_back(static_cast<double>(stats.rays) / stats.seconds);
  }

  // The same segments, as the analysis casts them, for the bare loop.
  std::vector<RTCRay> bareRays;
  for (const transport::Segment& segment : transport::directLightSegments(scene.luminaires, points))
    bareRays.push_back(bench::segmentRay(segment.from, segment.to));
  const bench::BareEmbree bare(scene);
  std::size_t blocked = 0;
  for (int run = 0; run < repeat; ++run) {
    const auto start = Clock::now();
    blocked = bare.run(bareRays);
    bareRate.push_back(static_cast<double>(bareRays.size()) /
                       std::chrono::duration<double>(Clock::now() - start).count());
  }

  const double a = median(analysisRate), b = median(bareRate);
  fmt::print("direct light benchmark: {} ({} triangles, {} luminaires, {} points, {} runs)\n",
             model, scene.triangleCount(), scene.luminaires.size(), points.size(), repeat);
  fmt::print("{:<34}{:>14}{:>14}\n", "path", "rays", "Mrays/s (med)");
  fmt::print("{:<34}{:>14}{:>14.2f}\n", "luxplan directIlluminance", rays, a / 1e6);
  fmt::print("{:<34}{:>14}{:>14.2f}\n", "bare rtcOccluded1 + TBB", bareRays.size(), b / 1e6);
  fmt::print("{:<34}{:>28.3f}\n", "ratio analysis / bare", a / b);
  fmt::print("{:<34}{:>28.1f} %\n", "rays blocked",
             100.0 * static_cast<double>(blocked) / bareRays.size());
  fmt::print(
      "{{\"benchmark\":\"direct_light\",\"model\":\"{}\",\"triangles\":{},\"luminaires\":{},"
      "\"points\":{},"
      "\"rays\":{},\"analysis_rays_per_s\":{:.0f},\"bare_embree_rays_per_s\":{:.0f},\"ratio\":{:."
      "4f},\"runs\":{}}}\n",
      model, scene.triangleCount(), scene.luminaires.size(), points.size(), rays, a, b, a / b,
      repeat);
  return 0;
}
