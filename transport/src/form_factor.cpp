// SPDX-License-Identifier: MIT
#include "luxplan/transport/form_factor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace luxplan::transport {

double pointToTriangleFormFactor(const Vec3& x, const Vec3& n, const Vec3& a, const Vec3& b,
                                 const Vec3& c) {
  // Clip the triangle (as vectors from x) to the half-space in front of the receiver.
  std::array<Vec3, 4> poly;
  int count = 0;
  const Vec3 in[3] = {a - x, b - x, c - x};
  for (int k = 0; k < 3; ++k) {
    const Vec3& p = in[k];
    const Vec3& q = in[(k + 1) % 3];
    const double dp = n.dot(p), dq = n.dot(q);
    if (dp >= 0) poly[static_cast<std::size_t>(count++)] = p;
    if ((dp >= 0) != (dq >= 0))
      poly[static_cast<std::size_t>(count++)] = p + (dp / (dp - dq)) * (q - p);
  }
  if (count < 3) return 0;
  // F = 1/(2π) Σ θ_k n·(R_k × R_k+1)/|R_k × R_k+1|, R unit vectors to the vertices.
  double sum = 0;
  for (int k = 0; k < count; ++k) {
    const Vec3& p = poly[static_cast<std::size_t>(k)];
    const Vec3& q = poly[static_cast<std::size_t>((k + 1) % count)];
    sum += contourTerm(n, p, q);
  }
  return std::min(1.0, std::abs(sum) / (2 * std::numbers::pi));
}

}  // namespace luxplan::transport
