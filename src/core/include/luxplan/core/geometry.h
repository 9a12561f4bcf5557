// SPDX-License-Identifier: MIT
// Small geometric types and polygon helpers; lengths in m.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace luxplan {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// A simple polygon in the plane, vertices in order, not repeating the first one; lengths in m.
using Polygon2 = std::vector<Vec2>;

/// Signed area in m² (positive when counter-clockwise).
double signedArea(const Polygon2& polygon);
/// True when p lies inside the polygon (even-odd rule; points on the boundary count as inside).
bool contains(const Polygon2& polygon, const Vec2& p);
/// Distance in m from p to the polygon's boundary.
double distanceToBoundary(const Polygon2& polygon, const Vec2& p);
/// True when the polygon has at least three vertices, no zero-length edge and no two edges that
/// cross or touch other than consecutive ones at their shared vertex.
bool isSimple(const Polygon2& polygon);

/// Triangulates a simple polygon with optional holes (CGAL constrained Delaunay triangulation).
/// Returns triangles as indices into the concatenation [outer, holes[0], holes[1], ...], each
/// counter-clockwise. The outer boundary may have either orientation. Rings that cross
/// themselves or each other give no triangles.
std::vector<std::array<std::uint32_t, 3>> triangulate(const Polygon2& outer,
                                                      const std::vector<Polygon2>& holes = {});

}  // namespace luxplan
