// SPDX-License-Identifier: MIT
// Direct illuminance from point luminaires with photometry and visibility.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "luxplan/core/progress.h"
#include "luxplan/core/scene.h"
#include "luxplan/transport/ray_caster.h"

namespace luxplan::transport {

/// A point where illuminance is wanted, with the normal of the surface it measures (the work
/// plane: +z). Sample points are virtual and transparent.
struct SamplePoint {
  Vec3 position;                ///< m
  Vec3 normal = Vec3(0, 0, 1);  ///< unit vector
};

/// Work done by a direct-light computation.
struct DirectStats {
  std::uint64_t rays = 0;  ///< visibility rays cast
  double seconds = 0;      ///< wall time
};

/// Direct illuminance in lx at a point from one luminaire, visibility tested with `caster`:
/// E = I(ω) · max(0, n·(−ω)) / r², ω the unit direction from the luminaire to the point.
double directIlluminance(const Luminaire& luminaire, const SamplePoint& point,
                         const RayCaster& caster);

/// Direct illuminance in lx at every point from all luminaires, in parallel (TBB). One
/// visibility ray per (luminaire, point) pair that faces the luminaire inside its photometry's
/// cut-off cone. Throws Cancelled.
std::vector<double> directIlluminance(std::span<const Luminaire> luminaires,
                                      std::span<const SamplePoint> points, const RayCaster& caster,
                                      Progress& progress, DirectStats* stats = nullptr);

/// The visibility segments (luminaire to point) that directIlluminance() casts for these
/// inputs, in luminaire-major order; for benchmarks and tests.
std::vector<Segment> directLightSegments(std::span<const Luminaire> luminaires,
                                         std::span<const SamplePoint> points);

}  // namespace luxplan::transport
