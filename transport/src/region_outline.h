// SPDX-License-Identifier: MIT
// Private to transport: a planar region cleaned in its own plane before CGAL sees it, and the
// fallback patches (source faces split by longest-edge bisection) when CGAL cannot mesh it.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "luxplan/core/geometry.h"
#include "luxplan/core/scene.h"
#include "luxplan/transport/patch_mesh.h"

namespace luxplan::transport::detail {

/// Points of a region closer than this merge; T-junction points closer than this to an edge
/// split it, m. Far below any feature a patch resolves, far above the importer's 1 µm snap.
constexpr double kMergeTolerance = 1e-4;
/// A border point this close to the line through its two border neighbours is dropped when
/// one of its two border edges is short (below the `shortEdge` given to regionOutline), m.
constexpr double kCollinearTolerance = 1e-6;

/// A region's faces in its plane after cleaning: points within kMergeTolerance merged, faces
/// left with a repeated point or a height below the tolerance dropped, edges split at points
/// that lie on them (T-junctions), and the border (edges not matched by an opposite edge)
/// freed of points collinear with their neighbours.
struct RegionOutline {
  Vec3 u = Vec3::UnitX(), v = Vec3::UnitY();  ///< in-plane frame, u × v = the region normal
  std::vector<Vec2> points;                   ///< merged points in (u, v), m
  std::vector<Vec3> positions;                ///< 3D position of each merged point, m
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< cleaned faces, counter-clockwise
  std::vector<std::pair<std::uint32_t, std::uint32_t>> border;  ///< directed, domain on the left
  double area = 0;       ///< enclosed by the border (shoelace), m²
  double perimeter = 0;  ///< length of the border, m
  double minBorderEdge = std::numeric_limits<double>::infinity();  ///< m
  double minBorderAngle =
      std::numbers::pi;  ///< smallest angle between border edges at a point, rad
  std::size_t mergedPoints = 0, droppedFaces = 0, splitEdges = 0, collinearPoints = 0;
};

/// Cleans the region's source faces in the plane of `source.region` (see RegionOutline).
/// `shortEdge` (m): collinear border points with a border edge shorter than this are dropped.
RegionOutline regionOutline(const Scene& scene, const SourceRegion& source, double shortEdge);

/// Triangles of one region: its own vertices (m) and index triples wound along its normal.
struct RegionTriangles {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// The region's non-degenerate source faces, each split at the midpoint of its longest edge
/// until no edge is longer than `maxEdge` (m). Exact in area; neighbouring faces may meet at
/// T-junctions, which patches allow.
RegionTriangles bisectedSourceFaces(const Scene& scene, const SourceRegion& source, double maxEdge);

}  // namespace luxplan::transport::detail
