// SPDX-License-Identifier: MIT
#include "luxplan/transport/direct_light.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>

#include "luxplan/photometry/photometry.h"

namespace luxplan::transport {
namespace {

// What the inner loop needs of a luminaire, computed once per call.
struct Emitter {
  const Luminaire* luminaire;
  Mat3 worldToLocal;
  Vec3 aim;
  double cutoffCosine;  // directions with aim·ω below this receive no light
};

Emitter makeEmitter(const Luminaire& l) {
  const double cutoff = l.photometry->cutoffGamma();
  // Slightly generous so that rounding never skips a lit direction.
  const double cutoffCosine =
      cutoff >= 180 ? -2.0 : std::cos((cutoff + 1e-6) * std::numbers::pi / 180) - 1e-12;
  return {&l, l.localToWorld().transpose(), l.aim.normalized(), cutoffCosine};
}

// Whether the pair needs a visibility ray: the point faces the luminaire and lies inside the
// photometry's cut-off cone. Sets the unit direction, the cosine at the point and r².
bool needsRay(const Emitter& e, const SamplePoint& point, Vec3& omega, double& cosine, double& r2) {
  const Vec3 d = point.position - e.luminaire->position;
  r2 = d.squaredNorm();
  if (r2 <= 0) return false;
  omega = d / std::sqrt(r2);
  cosine = -point.normal.dot(omega);
  return cosine > 0 && e.aim.dot(omega) >= e.cutoffCosine;
}

// I cos θ / r² of a pair that needsRay() accepted and a ray found unblocked.
double litIlluminance(const Emitter& e, const Vec3& omega, double cosine, double r2) {
  return e.luminaire->photometry->intensity(e.worldToLocal * omega) * cosine / r2;
}

// Direct illuminance at one point from one emitter; counts the ray it casts. The cheap tests
// come first, then visibility; the intensity table is read only for visible pairs.
double contribution(const Emitter& e, const SamplePoint& point, const RayCaster& caster,
                    std::uint64_t& rays) {
  Vec3 omega;
  double cosine = 0, r2 = 0;
  if (!needsRay(e, point, omega, cosine, r2)) return 0;
  ++rays;
  if (caster.occluded(e.luminaire->position, omega, std::sqrt(r2))) return 0;
  return litIlluminance(e, omega, cosine, r2);
}

}  // namespace

double directIlluminance(const Luminaire& luminaire, const SamplePoint& point,
                         const RayCaster& caster) {
  std::uint64_t rays = 0;
  return contribution(makeEmitter(luminaire), point, caster, rays);
}

std::vector<Segment> directLightSegments(std::span<const Luminaire> luminaires,
                                         std::span<const SamplePoint> points) {
  std::vector<Segment> segments;
  for (const Luminaire& l : luminaires) {
    const Emitter e = makeEmitter(l);
    Vec3 omega;
    double cosine = 0, r2 = 0;
    for (const SamplePoint& p : points)
      if (needsRay(e, p, omega, cosine, r2)) segments.push_back({l.position, p.position});
  }
  return segments;
}

std::vector<double> directIlluminance(std::span<const Luminaire> luminaires,
                                      std::span<const SamplePoint> points, const RayCaster& caster,
                                      Progress& progress, DirectStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Emitter> emitters;
  for (const Luminaire& l : luminaires) emitters.push_back(makeEmitter(l));
  std::vector<double> illuminance(points.size(), 0.0);
  std::atomic<std::uint64_t> rays{0};
  std::atomic<std::size_t> done{0};
  constexpr std::size_t kGrain = 64;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), kGrain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      progress.check();
                      // Luminaire-major inside the block: the rays of one luminaire share an
                      // origin and head to neighbouring points, traced as packets that walk the
                      // same part of the BVH together.
                      struct Pair {
                        std::size_t point;
                        Vec3 omega;
                        double cosine, r2;
                      };
                      thread_local std::vector<Pair> pairs;
                      thread_local std::vector<Segment> segments;
                      thread_local std::vector<std::uint8_t> blocked;
                      std::uint64_t localRays = 0;
                      for (const Emitter& e : emitters) {
                        pairs.clear();
                        segments.clear();
                        for (std::size_t i = range.begin(); i != range.end(); ++i) {
                          Vec3 omega;
                          double cosine = 0, r2 = 0;
                          if (!needsRay(e, points[i], omega, cosine, r2)) continue;
                          pairs.push_back({i, omega, cosine, r2});
                          segments.push_back({e.luminaire->position, points[i].position});
                        }
                        blocked.resize(segments.size());
                        caster.occludedBatch(segments, blocked);
                        localRays += segments.size();
                        for (std::size_t k = 0; k < pairs.size(); ++k)
                          if (!blocked[k])
                            illuminance[pairs[k].point] +=
                                litIlluminance(e, pairs[k].omega, pairs[k].cosine, pairs[k].r2);
                      }
                      rays += localRays;
                      const std::size_t finished = done += range.size();
                      progress.report("direct light",
                                      static_cast<double>(finished) / points.size());
                    });
  progress.check();
  if (stats) {
    stats->rays = rays.load();
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return illuminance;
}

}  // namespace luxplan::transport
