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
/// Partly visible links within a room (past furniture) are refined while their unoccluded A·F
/// exceeds this share of ε.
constexpr double kPartialShare = 0.25;
/// Links between two rooms carry light through an opening, which a few rays between coarse
/// nodes cannot resolve: they count as partly visible whatever their rays say, and are refined
/// while their unoccluded A·F exceeds this share of ε. So are the gather's point-to-node links
/// to another room's nodes (a probe seeing a room through its door). Two-room test, worst
/// probe against the dense reference: 7.0 % at the within-room share, 3.6 % at this one.
constexpr double kOpeningShare = 0.05;
/// Rays for an accepted, partly visible link: this many times RadiositySettings::visibilityRays.
constexpr int kPartialRayFactor = 4;

/// Unoccluded form factor from differential areas to node q: Lambert's closed form per patch
/// for small nodes; for large (far) nodes a quadrature over kKernelPoints points with the
/// disk-regularised kernel cos cos A/(π r² + A), A the area a point stands for. Prepared once
/// per node, evaluated at many points.
class NodeKernel {
 public:
  /// `allowExact` false: the quadrature even for small nodes (far from the points, where the
  /// kernel varies little over the node).
  void reset(const Hierarchy& h, std::uint32_t q, bool allowExact = true) {
    const HierarchyNode& node = h.node(q);
    const PatchMesh& mesh = h.mesh();
    m_normal = h.normal(q);
    m_exact = allowExact && node.patchCount <= kExactPatches;
    m_points.clear();
    if (m_exact) {
      for (std::uint32_t k = node.firstPatch; k < node.firstPatch + node.patchCount; ++k) {
        const auto& t = mesh.triangles[h.patchOrder()[k]];
        m_points.push_back(mesh.vertices[t[0]]);
        m_points.push_back(mesh.vertices[t[1]]);
        m_points.push_back(mesh.vertices[t[2]]);
      }
      return;
    }
    h.samplePoints(q, kKernelPoints, m_points);
    m_share = node.area / kKernelPoints;
  }

  double operator()(const Vec3& x, const Vec3& n) const {
    double f = 0;
    if (m_exact) {
      for (std::size_t k = 0; k + 2 < m_points.size(); k += 3)
        f += pointToTriangleFormFactor(x, n, m_points[k], m_points[k + 1], m_points[k + 2]);
      return f;
    }
    for (const Vec3& y : m_points) {
      const Vec3 d = y - x;
      const double r2 = d.squaredNorm();
      if (r2 <= 0) continue;
      const double r = std::sqrt(r2);
      const double cx = n.dot(d) / r, cy = -m_normal.dot(d) / r;
      if (cx > 0 && cy > 0) f += cx * cy * m_share / (std::numbers::pi * r2 + m_share);
    }
    return f;
  }

 private:
  std::vector<Vec3> m_points;  // triangle corners (exact) or quadrature points
  Vec3 m_normal = Vec3::UnitZ();
  double m_share = 0;
  bool m_exact = true;
};

}  // namespace luxplan::transport::detail
