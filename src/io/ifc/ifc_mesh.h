// SPDX-License-Identifier: MIT
// Private to the IFC reader: a triangle soup with outward normals (right-hand rule), and the
// CGAL operations on it (clipping by a plane, boolean difference). Coordinates in file units.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ifc_model.h"

namespace luxplan::io::ifc {

/// Triangles over a vertex array; a closed solid when its source was one.
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  bool empty() const { return triangles.empty(); }
  /// Appends `other` transformed by `transform` (orientation kept when the transform mirrors).
  void append(const Mesh& other, const Transform& transform = Transform::Identity());
  /// Axis-aligned bounds of the vertices.
  Eigen::AlignedBox3d bounds() const;
};

/// Outcome of a CGAL operation on a mesh.
enum class BooleanOutcome {
  Done,
  NotClosed,  ///< an operand is not a closed, manifold, non-self-intersecting surface
  Failed,     ///< CGAL could not compute the result
};

/// Keeps the part of `mesh` on the side of the plane opposite to `normal`, closing the cut.
/// `mesh` is unchanged unless the outcome is Done.
BooleanOutcome clipByPlane(Mesh& mesh, const Vec3& point, const Vec3& normal);
/// Replaces `mesh` by `mesh` minus `cutter` (CGAL corefinement); unchanged unless Done.
BooleanOutcome subtract(Mesh& mesh, const Mesh& cutter);
/// Replaces `mesh` by its union with `other` (CGAL corefinement); unchanged unless Done.
BooleanOutcome unite(Mesh& mesh, const Mesh& other);

}  // namespace luxplan::io::ifc
