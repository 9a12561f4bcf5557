// SPDX-License-Identifier: MIT
// The IFC reader's CGAL unit (slow to compile, so kept alone): clipping and corefinement on
// Surface_mesh.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <numeric>
#include <tuple>

#include "ifc_mesh.h"

namespace luxplan::io::ifc {

void Mesh::append(const Mesh& other, const Transform& transform) {
  const auto first = static_cast<std::uint32_t>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const Vec3& v : other.vertices) vertices.push_back(transform * v);
  const bool mirrored = transform.linear().determinant() < 0;
  triangles.reserve(triangles.size() + other.triangles.size());
  for (auto t : other.triangles) {
    if (mirrored) std::swap(t[1], t[2]);
    triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
  }
}

Eigen::AlignedBox3d Mesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const Vec3& v : vertices) box.extend(v);
  return box;
}

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// A closed, outward-oriented surface mesh, or false when the triangles do not bound a volume.
bool toSurfaceMesh(const Mesh& mesh, SurfaceMesh& out) {
  std::vector<Kernel::Point_3> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) polygons.push_back({t[0], t[1], t[2]});
  PMP::repair_polygon_soup(points, polygons);
  if (polygons.empty()) return false;
  if (!PMP::orient_polygon_soup(points, polygons)) return false;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, out);
  if (!CGAL::is_closed(out) || PMP::does_self_intersect(out)) return false;
  if (!PMP::is_outward_oriented(out)) PMP::reverse_face_orientations(out);
  return true;
}

// The result in a canonical order: vertices sorted by position, each triangle starting at its
// lowest vertex (winding kept), triangles sorted. CGAL's corefinement returns the same triangles
// in an order that can follow heap addresses, which made an IFC model import differently from
// one run to the next (and so its patch mesh, operator and designs).
Mesh fromSurfaceMesh(SurfaceMesh& sm) {
  if (!CGAL::is_triangle_mesh(sm)) PMP::triangulate_faces(sm);
  std::vector<Vec3> points;
  std::vector<std::uint32_t> index(sm.number_of_vertices() + sm.number_of_removed_vertices());
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    index[v.idx()] = static_cast<std::uint32_t>(points.size());
    points.emplace_back(p.x(), p.y(), p.z());
  }
  const auto less = [](const Vec3& a, const Vec3& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  };
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return less(points[a], points[b]); });
  std::vector<std::uint32_t> rank(points.size());
  Mesh mesh;
  mesh.vertices.reserve(points.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = k;
    mesh.vertices.push_back(points[order[k]]);
  }
  for (auto f : sm.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) t[static_cast<std::size_t>(k)] = rank[index[v.idx()]];
      ++k;
    }
    if (k != 3) continue;
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    mesh.triangles.push_back(t);
  }
  std::sort(mesh.triangles.begin(), mesh.triangles.end());
  return mesh;
}

}  // namespace

BooleanOutcome clipByPlane(Mesh& mesh, const Vec3& point, const Vec3& normal) {
  try {
    SurfaceMesh sm;
    if (!toSurfaceMesh(mesh, sm)) return BooleanOutcome::NotClosed;
    const Kernel::Plane_3 plane(Kernel::Point_3(point.x(), point.y(), point.z()),
                                Kernel::Vector_3(normal.x(), normal.y(), normal.z()));
    if (!PMP::clip(sm, plane, CGAL::parameters::clip_volume(true))) return BooleanOutcome::Failed;
    sm.collect_garbage();
    mesh = fromSurfaceMesh(sm);
    return BooleanOutcome::Done;
  } catch (const std::exception&) {
    return BooleanOutcome::Failed;
  }
}

BooleanOutcome subtract(Mesh& mesh, const Mesh& cutter) {
  // A cutter that misses the solid leaves it as it is (whether or not the solid is closed).
  if (mesh.empty() || cutter.empty() || !mesh.bounds().intersects(cutter.bounds()))
    return BooleanOutcome::Done;
  try {
    SurfaceMesh a, b, result;
    if (!toSurfaceMesh(mesh, a) || !toSurfaceMesh(cutter, b)) return BooleanOutcome::NotClosed;
    // A cutter that misses the solid leaves it as it is (and saves the corefinement).
    if (!CGAL::do_overlap(PMP::bbox(a), PMP::bbox(b))) return BooleanOutcome::Done;
    if (!PMP::corefine_and_compute_difference(a, b, result)) return BooleanOutcome::Failed;
    result.collect_garbage();
    mesh = fromSurfaceMesh(result);
    return BooleanOutcome::Done;
  } catch (const std::exception&) {
    return BooleanOutcome::Failed;
  }
}

BooleanOutcome unite(Mesh& mesh, const Mesh& other) {
  try {
    SurfaceMesh a, b, result;
    if (!toSurfaceMesh(mesh, a) || !toSurfaceMesh(other, b)) return BooleanOutcome::NotClosed;
    if (!PMP::corefine_and_compute_union(a, b, result)) return BooleanOutcome::Failed;
    result.collect_garbage();
    mesh = fromSurfaceMesh(result);
    return BooleanOutcome::Done;
  } catch (const std::exception&) {
    return BooleanOutcome::Failed;
  }
}

}  // namespace luxplan::io::ifc
