// SPDX-License-Identifier: MIT
// Form factors from a differential area to polygons (closed form, no visibility).
#pragma once

#include <algorithm>
#include <cmath>

#include "luxplan/core/geometry.h"

namespace luxplan::transport {

/// The angle in [0, π] between two vectors, from the length of their cross product (≥ 0) and
/// their dot product: atan2 by its series after reducing the ratio to at most tan(π/8).
/// Absolute error under 2e-8 rad, half the time of single-precision atan2; Lambert's contour
/// integral evaluates one per edge, for every patch near a link or a gather point.
inline double vectorAngle(double crossNorm, double dot) {
  const double c = std::abs(dot);
  const double larger = std::max(c, crossNorm), smaller = std::min(c, crossNorm);
  if (larger <= 0) return 0;
  constexpr double kTanPi8 = 0.41421356237309503, kQuarterPi = 0.78539816339744831;
  double t = smaller / larger, angle = 0;
  if (t > kTanPi8) {  // atan t = π/4 + atan((t − 1)/(t + 1))
    t = (t - 1) / (t + 1);
    angle = kQuarterPi;
  }
  const double z = t * t;  // |t| ≤ tan(π/8): the series' remainder is below t¹⁷/17
  angle +=
      t *
      (1 + z * (-1.0 / 3 +
                z * (1.0 / 5 +
                     z * (-1.0 / 7 + z * (1.0 / 9 + z * (-1.0 / 11 + z * (1.0 / 13 - z / 15)))))));
  if (crossNorm > c) angle = 2 * kQuarterPi - angle;
  if (dot < 0) angle = 4 * kQuarterPi - angle;
  return angle;
}

/// One edge's term of Lambert's contour integral at a differential area with unit normal `n`:
/// θ n·(p × q)/|p × q| for the edge from p to q (vectors from the point). The terms of all edges
/// of a polygon in front of the point, divided by 2π, sum to ± its form factor; an edge walked
/// both ways cancels exactly.
inline double contourTerm(const Vec3& n, const Vec3& p, const Vec3& q) {
  const Vec3 cross = p.cross(q);
  const double cn = cross.norm();
  if (cn <= 1e-300) return 0;
  return vectorAngle(cn, p.dot(q)) * n.dot(cross) / cn;
}

/// Form factor from a differential area at `x` with unit normal `n` to the triangle a-b-c
/// (either orientation), by Lambert's contour integral; the part of the triangle behind the
/// plane of `n` is clipped away. Dimensionless, in [0, 1].
double pointToTriangleFormFactor(const Vec3& x, const Vec3& n, const Vec3& a, const Vec3& b,
                                 const Vec3& c);

}  // namespace luxplan::transport
