// SPDX-License-Identifier: MIT
// Private to transport: unoccluded form factors from a point to a hierarchy node.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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
/// Heights above a plane up to this count as in it, m: coincident faces of two elements.
constexpr double kCoplanar = 1e-6;
/// Rays for an accepted, partly visible link: this many times RadiositySettings::visibilityRays.
constexpr int kPartialRayFactor = 4;

/// True when some corner of `box` lies strictly in front of the plane through `point` with
/// `normal`. A node whose box is not gives a point of that plane no light, nor does any node
/// under it.
inline bool inFront(const Eigen::AlignedBox3d& box, const Vec3& normal, const Vec3& point) {
  for (int c = 0; c < 8; ++c)
    if (normal.dot(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)) - point) > 1e-9)
      return true;
  return false;
}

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
      // The node's outline: its patches wound about its normal, their directed edges, and the
      // edges walked both ways (inner edges, shared vertices) left out, since their terms of
      // the contour integral cancel.
      m_edges.clear();
      m_corners.clear();
      for (std::uint32_t k = node.firstPatch; k < node.firstPatch + node.patchCount; ++k) {
        auto t = mesh.triangles[h.patchOrder()[k]];
        const Vec3& a = mesh.vertices[t[0]];
        if ((mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).dot(m_normal) < 0)
          std::swap(t[1], t[2]);
        for (int e = 0; e < 3; ++e) {
          const std::array<std::uint32_t, 2> edge{t[e], t[(e + 1) % 3]};
          const auto reverse = std::find_if(m_edges.begin(), m_edges.end(), [&](const auto& other) {
            return other[0] == edge[1] && other[1] == edge[0];
          });
          if (reverse != m_edges.end())
            m_edges.erase(reverse);
          else
            m_edges.push_back(edge);
        }
        for (std::uint32_t v : t) {
          m_points.push_back(mesh.vertices[v]);
          if (std::find(m_cornerIds.begin(),
                        m_cornerIds.begin() + static_cast<std::ptrdiff_t>(m_corners.size()),
                        v) == m_cornerIds.begin() + static_cast<std::ptrdiff_t>(m_corners.size())) {
            m_cornerIds[m_corners.size()] = v;
            m_corners.push_back(mesh.vertices[v]);
          }
        }
      }
      m_outline.clear();
      for (const auto& [from, to] : m_edges)
        m_outline.push_back({mesh.vertices[from], mesh.vertices[to]});
      return;
    }
    h.samplePoints(q, kKernelPoints, m_points);
    m_share = node.area / kKernelPoints;
  }

  double operator()(const Vec3& x, const Vec3& n) const {
    double f = 0;
    if (m_exact) {
      // A node in the point's own plane or behind it, or a point behind the node, exchange no
      // light. Without this test a node coplanar with the point and over it (a rafter's face
      // flush with the roof's, two elements' coincident faces) took the contour integral's full
      // turn, F = 1: on FZK-Haus the attic roof's rows summed to 1.2 and its light came out 8 %
      // high against a path-traced reference. And a point behind the node (a work-plane point
      // beside a counter top above it) took |F| of the node's front, which no visibility ray
      // then corrected: with no facing ray pair a link counts as unoccluded. A point on the
      // node's plane, outside it, keeps the integral (its limit is right).
      double ahead = -std::numeric_limits<double>::infinity();
      for (const Vec3& c : m_corners) ahead = std::max(ahead, n.dot(c - x));
      if (ahead <= kCoplanar || m_normal.dot(x - m_corners.front()) < -kCoplanar) return 0;
      // Wholly in front of the point's plane: the contour integral over the outline. Else each
      // patch clipped to that plane.
      const bool inFront = std::all_of(m_corners.begin(), m_corners.end(),
                                       [&](const Vec3& c) { return n.dot(c - x) >= 0; });
      if (inFront) {
        for (const auto& [p, q] : m_outline) f += contourTerm(n, p - x, q - x);
        return std::min(1.0, std::abs(f) / (2 * std::numbers::pi));
      }
      for (std::size_t k = 0; k + 2 < m_points.size(); k += 3)
        f += pointToTriangleFormFactor(x, n, m_points[k], m_points[k + 1], m_points[k + 2]);
      return f;
    }
    // cos θx cos θy = (n·d)(−m·d)/r²: no square root.
    for (const Vec3& y : m_points) {
      const Vec3 d = y - x;
      const double r2 = d.squaredNorm();
      const double ax = n.dot(d), ay = -m_normal.dot(d);
      if (ax > 0 && ay > 0) f += ax * ay / (r2 * (std::numbers::pi * r2 + m_share));
    }
    return f * m_share;
  }

 private:
  std::vector<Vec3> m_points;  // triangle corners (exact) or quadrature points
  // Exact nodes: the outline's edges (as vertex ids, then as points) and the distinct corners.
  std::vector<std::array<std::uint32_t, 2>> m_edges;
  std::vector<std::array<Vec3, 2>> m_outline;
  std::vector<Vec3> m_corners;
  std::array<std::uint32_t, 3 * kExactPatches> m_cornerIds{};
  Vec3 m_normal = Vec3::UnitZ();
  double m_share = 0;
  bool m_exact = true;
};

}  // namespace luxplan::transport::detail
