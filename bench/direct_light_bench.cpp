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

#include "luxplan/compliance/grid.h"
#include "luxplan/io/project.h"
#include "luxplan/transport/direct_light.h"
#include "bench_support.h"

using namespace luxplan;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct BareEmbree {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = rtcNewScene(device);
  explicit BareEmbree(const Scene& s) {
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), s.vertices().size()));
    for (std::size_t i = 0; i < s.vertices().size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(s.vertices()[i][k]);
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), s.triangleCount()));
    for (std::size_t i = 0; i < s.triangleCount(); ++i)
      for (int k = 0; k < 3; ++k) t[3 * i + k] = s.triangles()[i][static_cast<std::size_t>(k)];
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
  }
  ~BareEmbree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  // Occlusion of precomputed rays; returns the number blocked.
  std::size_t run(const std::vector<RTCRay>& rays) const {
    std::vector<std::uint8_t> blocked(rays.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& range) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        RTCRay ray = rays[i];
        rtcOccluded1(scene, &context, &ray);
        blocked[i] = ray.tfar < 0;
      }
    });
    return static_cast<std::size_t>(std::count(blocked.begin(), blocked.end(), 1));
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string model = LUXPLAN_BENCH_DEFAULT_MODEL;
  int repeat = 7;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::stoi(argv[++i]));
    else model = a;
  }
  Diagnostics diagnostics;
  io::Project project = io::loadProject(model, io::LoadOptions{}, diagnostics);
  Scene& scene = project.scene;
  bench::ensureLuminaires(scene);
  std::vector<transport::SamplePoint> points;
  for (std::size_t r = 0; r < scene.rooms.size(); ++r)
    for (const Vec3& p : compliance::makeGrid(scene, static_cast<int>(r), project.settings, diagnostics).points)
      points.push_back({p, Vec3(0, 0, 1)});
  // Denser than the standard's grid so each run takes long enough to time.
  const std::size_t basePoints = points.size();
  for (std::size_t k = 0; k < basePoints; ++k)
    for (double dx : {-0.05, 0.05}) points.push_back({points[k].position + Vec3(dx, 0.03, 0), Vec3(0, 0, 1)});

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
  for (const transport::Segment& segment : transport::directLightSegments(scene.luminaires, points)) {
    const Vec3 d = segment.to - segment.from;
    const double r = d.norm();
    RTCRay ray{};
    ray.org_x = static_cast<float>(segment.from.x());
    ray.org_y = static_cast<float>(segment.from.y());
    ray.org_z = static_cast<float>(segment.from.z());
    ray.dir_x = static_cast<float>(d.x() / r);
    ray.dir_y = static_cast<float>(d.y() / r);
    ray.dir_z = static_cast<float>(d.z() / r);
    ray.tnear = static_cast<float>(transport::RayCaster::kEndOffset);
    ray.tfar = static_cast<float>(r - transport::RayCaster::kEndOffset);
    ray.mask = ~0u;
    bareRays.push_back(ray);
  }
  const BareEmbree bare(scene);
  std::size_t blocked = 0;
  for (int run = 0; run < repeat; ++run) {
    const auto start = Clock::now();
    blocked = bare.run(bareRays);
    bareRate.push_back(static_cast<double>(bareRays.size()) /
                       std::chrono::duration<double>(Clock::now() - start).count());
  }

  const double a = median(analysisRate), b = median(bareRate);
  fmt::print("direct light benchmark: {} ({} triangles, {} luminaires, {} points, {} runs)\n", model,
             scene.triangleCount(), scene.luminaires.size(), points.size(), repeat);
  fmt::print("{:<34}{:>14}{:>14}\n", "path", "rays", "Mrays/s (med)");
  fmt::print("{:<34}{:>14}{:>14.2f}\n", "luxplan directIlluminance", rays, a / 1e6);
  fmt::print("{:<34}{:>14}{:>14.2f}\n", "bare rtcOccluded1 + TBB", bareRays.size(), b / 1e6);
  fmt::print("{:<34}{:>28.3f}\n", "ratio analysis / bare", a / b);
  fmt::print("{:<34}{:>28.1f} %\n", "rays blocked", 100.0 * static_cast<double>(blocked) / bareRays.size());
  fmt::print(
      "{{\"benchmark\":\"direct_light\",\"model\":\"{}\",\"triangles\":{},\"luminaires\":{},\"points\":{},"
      "\"rays\":{},\"analysis_rays_per_s\":{:.0f},\"bare_embree_rays_per_s\":{:.0f},\"ratio\":{:.4f},\"runs\":{}}}\n",
      model, scene.triangleCount(), scene.luminaires.size(), points.size(), rays, a, b, a / b, repeat);
  return 0;
}
