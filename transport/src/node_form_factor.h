// SPDX-License-Identifier: MIT
// Private to transport: unoccluded form factors from a point to a hierarchy node.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "luxplan/transport/form_factor.h"
#include "luxplan/transport/hierarchy.h"

namespace luxplan::transport::detail {

/// Nodes with at most this many patches are integrated exactly, patch by patch.
constexpr std::uint32_t kExactPatches = 4;
/// Quadrature points over larger nodes.
constexpr int kKernelPoints = 16;
/// Points on surfaces are lifted this far along their normal before a ray leaves them, m.
constexpr double kSurfaceLift = 1e-4;
/// Nodes closer than this many times their radius are refined whatever the oracle says.
constexpr double kNearField = 1.0;
/// Partly visible links and point-to-node links are refined while their A·F exceeds this share
/// of ε: light through doors and past furniture comes from such links.
constexpr double kPartialShare = 0.25;
/// Rays for an accepted, partly visible link: this many times RadiositySettings::visibilityRays.
constexpr int kPartialRayFactor = 4;

/// Unoccluded form factor from the differential area (x, n) to node q: Lambert's closed form
/// per patch for small nodes; for large (far) nodes a quadrature over kKernelPoints points with
/// the disk-regularised kernel cos cos A/(π r² + A), A the area a point stands for.
inline double pointToNode(const Hierarchy& h, std::uint32_t q, const Vec3& x, const Vec3& n,
                          std::vector<Vec3>& scratch) {
  const HierarchyNode& node = h.node(q);
  const PatchMesh& mesh = h.mesh();
  if (node.patchCount <= kExactPatches) {
    double f = 0;
    for (std::uint32_t k = node.firstPatch; k < node.firstPatch + node.patchCount; ++k) {
      const auto& t = mesh.triangles[h.patchOrder()[k]];
      f += pointToTriangleFormFactor(x, n, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    }
    return f;
  }
  h.samplePoints(q, kKernelPoints, scratch);
  const Vec3& nq = h.normal(q);
  const double share = node.area / kKernelPoints;
  double f = 0;
  for (const Vec3& y : scratch) {
    const Vec3 d = y - x;
    const double r2 = d.squaredNorm();
    if (r2 <= 0) continue;
    const double r = std::sqrt(r2);
    const double cx = n.dot(d) / r, cy = -nq.dot(d) / r;
    if (cx > 0 && cy > 0) f += cx * cy * share / (std::numbers::pi * r2 + share);
  }
  return f;
}

}  // namespace luxplan::transport::detail
