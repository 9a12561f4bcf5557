// SPDX-License-Identifier: MIT
#include "luxplan/transport/direct_light.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>

namespace luxplan::transport {
namespace {

// Unoccluded contribution and whether a ray must decide visibility.
double unoccluded(const Luminaire& luminaire, const Mat3& worldToLocal, const SamplePoint& point) {
  const Vec3 d = point.position - luminaire.position;
  const double r2 = d.squaredNorm();
  if (r2 <= 0) return 0;
  const Vec3 omega = d / std::sqrt(r2);
  const double cosine = -point.normal.dot(omega);
  if (cosine <= 0) return 0;
  const double intensity = luminaire.photometry->intensity(worldToLocal * omega);
  return intensity * cosine / r2;
}

}  // namespace

double directIlluminance(const Luminaire& luminaire, const SamplePoint& point, const RayCaster& caster) {
  const double e = unoccluded(luminaire, luminaire.localToWorld().transpose(), point);
  if (e <= 0) return 0;
  return caster.occluded(luminaire.position, point.position) ? 0 : e;
}

std::vector<double> directIlluminance(std::span<const Luminaire> luminaires,
                                      std::span<const SamplePoint> points, const RayCaster& caster,
                                      Progress& progress, DirectStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Mat3> worldToLocal;
  for (const Luminaire& l : luminaires) worldToLocal.push_back(l.localToWorld().transpose());
  std::vector<double> illuminance(points.size(), 0.0);
  std::atomic<std::uint64_t> rays{0};
  std::atomic<std::size_t> done{0};
  constexpr std::size_t kGrain = 64;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), kGrain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      progress.check();
                      std::uint64_t localRays = 0;
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        double sum = 0;
                        for (std::size_t j = 0; j < luminaires.size(); ++j) {
                          const double e = unoccluded(luminaires[j], worldToLocal[j], points[i]);
                          if (e <= 0) continue;
                          ++localRays;
                          if (!caster.occluded(luminaires[j].position, points[i].position)) sum += e;
                        }
                        illuminance[i] = sum;
                      }
                      rays += localRays;
                      const std::size_t finished = done += range.size();
                      progress.report("direct light", static_cast<double>(finished) / points.size());
                    });
  progress.check();
  if (stats) {
    stats->rays = rays.load();
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return illuminance;
}

}  // namespace luxplan::transport
