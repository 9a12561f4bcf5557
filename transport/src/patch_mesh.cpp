// SPDX-License-Identifier: MIT
// Remeshing of planar regions into patches: CGAL 2D Delaunay refinement seeds CGAL isotropic
// remeshing on OpenMesh. The only CGAL translation unit of the patch mesh (about a minute to
// compile); the region grouping is in patch_region.cpp.
#include "luxplan/transport/patch_mesh.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/boost/graph/graph_traits_TriMesh_ArrayKernelT.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace luxplan::transport {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// Double-precision points: OpenMesh's default float points lose about 1e-6 m at 10 m.
struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;
using VertexHandle = TriMesh::VertexHandle;
using EdgeDescriptor = boost::graph_traits<TriMesh>::edge_descriptor;

// CGAL's own point map for OpenMesh writes back through float (properties_OpenMesh.h), which
// would move every remeshed vertex off its plane by ~1e-7 relative; this one keeps doubles.
class PointMap {
 public:
  using key_type = VertexHandle;
  using value_type = Kernel::Point_3;
  using reference = Kernel::Point_3;
  using category = boost::read_write_property_map_tag;

  explicit PointMap(TriMesh& mesh) : m_mesh(&mesh) {}

  friend value_type get(const PointMap& map, key_type v) {
    const auto& p = map.m_mesh->point(v);
    return {p[0], p[1], p[2]};
  }
  friend void put(const PointMap& map, key_type v, const value_type& p) {
    map.m_mesh->set_point(v, TriMesh::Point(p.x(), p.y(), p.z()));
  }

 private:
  TriMesh* m_mesh;
};

// Which edges remeshing must keep (split beforehand, never collapsed or flipped). Backed by an
// OpenMesh edge property, which grows with the mesh: edges added by splits start unconstrained.
// (CGAL's dynamic bool property on OpenMesh is a std::vector<bool> and does not compile.)
class ConstraintMap {
 public:
  using key_type = EdgeDescriptor;
  using value_type = bool;
  using reference = bool;
  using category = boost::read_write_property_map_tag;

  explicit ConstraintMap(TriMesh& mesh) : m_mesh(&mesh) { mesh.add_property(m_property); }

  friend bool get(const ConstraintMap& map, key_type e) {
    return map.m_mesh->property(map.m_property, TriMesh::EdgeHandle(static_cast<int>(e.idx()))) != 0;
  }
  friend void put(const ConstraintMap& map, key_type e, bool constrained) {
    map.m_mesh->property(map.m_property, TriMesh::EdgeHandle(static_cast<int>(e.idx()))) = constrained ? 1 : 0;
  }
  void release() { m_mesh->remove_property(m_property); }

 private:
  TriMesh* m_mesh;
  OpenMesh::EPropHandleT<std::uint8_t> m_property;
};

// Edges between faces whose normals differ by more than this are sharp and kept. Planar regions
// have none; the mechanism is kept for regions that are only nearly planar.
constexpr double kSharpCosine = 0.99984769515639127;  // cos 1°

// Remeshed triangles with an area below this × the edge length² are dropped as degenerate.
constexpr double kDegenerateArea = 1e-12;

// Smoothing passes of the isotropic remeshing.
constexpr unsigned kIterations = 5;

// A region's isotropic remeshing is accepted when no angle is below this and no edge longer than
// kMaxEdgeFactor × the target; otherwise the region is meshed by Delaunay refinement, which
// guarantees about 20.7°.
constexpr double kMinAngleDeg = 20.0;
constexpr double kMaxEdgeFactor = 1.4;

// A remeshed region whose area differs from its source by more than this (relative) is
// rejected, and the next way of meshing it is tried (see remeshRegion).
constexpr double kAreaTolerance = 1e-9;

Vec3 toVec3(const TriMesh::Point& p) { return {p[0], p[1], p[2]}; }

// Merges the region's vertices that coincide within `weld` (m), so that CGAL sees one connected
// mesh where the source had duplicated vertices.
class VertexWelder {
 public:
  VertexWelder(TriMesh& mesh, double weld) : m_mesh(mesh), m_weld(weld) {}

  VertexHandle vertexFor(std::uint32_t sceneIndex, const Vec3& p) {
    if (const auto it = m_byIndex.find(sceneIndex); it != m_byIndex.end()) return it->second;
    const Cell c = cellOf(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = m_byCell.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == m_byCell.end()) continue;
          for (const VertexHandle v : it->second)
            if ((toVec3(m_mesh.point(v)) - p).norm() <= m_weld) return m_byIndex[sceneIndex] = v;
        }
    const VertexHandle v = m_mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
    m_byCell[c].push_back(v);
    return m_byIndex[sceneIndex] = v;
  }

 private:
  struct Cell {
    std::int64_t x, y, z;
    bool operator==(const Cell&) const = default;
  };
  struct CellHash {
    std::size_t operator()(const Cell& k) const {
      return std::hash<std::int64_t>()(k.x * 73856093 ^ k.y * 19349663 ^ k.z * 83492791);
    }
  };
  Cell cellOf(const Vec3& p) const {
    const double size = 2 * m_weld;
    return {static_cast<std::int64_t>(std::floor(p.x() / size)),
            static_cast<std::int64_t>(std::floor(p.y() / size)),
            static_cast<std::int64_t>(std::floor(p.z() / size))};
  }

  TriMesh& m_mesh;
  double m_weld;
  std::unordered_map<std::uint32_t, VertexHandle> m_byIndex;
  std::unordered_map<Cell, std::vector<VertexHandle>, CellHash> m_byCell;
};

std::uint64_t directedKey(VertexHandle a, VertexHandle b) {
  return (static_cast<std::uint64_t>(a.idx()) << 32) | static_cast<std::uint32_t>(b.idx());
}

// Builds a manifold, consistently oriented mesh of the region's faces. A face that would make an
// edge non-manifold (a third face on an edge, or a duplicate face) gets vertices of its own.
TriMesh regionMesh(const Scene& scene, const std::vector<std::uint32_t>& faces, double weld) {
  TriMesh mesh;
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_halfedge_status();
  mesh.request_face_status();
  VertexWelder welder(mesh, weld);
  std::unordered_set<std::uint64_t> usedHalfedges;
  const auto& verts = scene.vertices();
  for (const std::uint32_t t : faces) {
    const auto& tri = scene.triangles()[t];
    std::array<VertexHandle, 3> v;
    for (int k = 0; k < 3; ++k) v[k] = welder.vertexFor(tri[k], verts[tri[k]]);
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;  // collapsed by the weld
    bool conflict = false;
    for (int k = 0; k < 3; ++k) conflict |= usedHalfedges.contains(directedKey(v[k], v[(k + 1) % 3]));
    TriMesh::FaceHandle f;
    if (!conflict) f = mesh.add_face(v[0], v[1], v[2]);
    if (!f.is_valid()) {
      // Own vertices: the face becomes a separate component, remeshed with its border kept.
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = verts[tri[k]];
        v[k] = mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
      }
      f = mesh.add_face(v[0], v[1], v[2]);
    }
    for (int k = 0; k < 3; ++k) usedHalfedges.insert(directedKey(v[k], v[(k + 1) % 3]));
  }
  return mesh;
}

Vec3 faceNormalOf(const TriMesh& mesh, TriMesh::FaceHandle f) {
  auto it = mesh.cfv_iter(f);
  const Vec3 a = toVec3(mesh.point(*it)), b = toVec3(mesh.point(*++it)), c = toVec3(mesh.point(*++it));
  return (b - a).cross(c - a);
}

// Border and sharp edges, as vertex pairs (edge handles change when edges are split).
std::vector<std::pair<VertexHandle, VertexHandle>> constrainedEdges(const TriMesh& mesh) {
  std::vector<std::pair<VertexHandle, VertexHandle>> edges;
  for (const auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    bool constrained = mesh.is_boundary(e);
    if (!constrained) {
      const Vec3 n0 = faceNormalOf(mesh, mesh.face_handle(h)).normalized();
      const Vec3 n1 = faceNormalOf(mesh, mesh.face_handle(mesh.opposite_halfedge_handle(h))).normalized();
      constrained = n0.dot(n1) < kSharpCosine;
    }
    if (constrained) edges.emplace_back(mesh.from_vertex_handle(h), mesh.to_vertex_handle(h));
  }
  return edges;
}

// Number of equal pieces for a constrained edge of `length`: as close to the target as possible,
// never longer than 4/3 of it (CGAL's split threshold, which protected edges must respect).
int pieceCount(double length, double target) {
  const double byTarget = std::round(length / target);
  const double byLimit = std::ceil(length / (4.0 / 3.0 * target) - 1e-12);
  return std::max(1, static_cast<int>(std::max(byTarget, byLimit)));
}

// Splits every constrained edge into equal pieces (along the straight edge, so the border stays
// exactly where it was) and marks the pieces in `isConstrained`.
void splitConstrainedEdges(TriMesh& mesh, double target, const ConstraintMap& isConstrained) {
  for (const auto& [a, b] : constrainedEdges(mesh)) {
    const Vec3 pa = toVec3(mesh.point(a)), pb = toVec3(mesh.point(b));
    const int n = pieceCount((pb - pa).norm(), target);
    VertexHandle from = a;
    for (int k = 1; k < n; ++k) {
      const Vec3 p = pa + (pb - pa) * (static_cast<double>(k) / n);
      const auto h = mesh.find_halfedge(from, b);
      const VertexHandle v = mesh.split(mesh.edge_handle(h), TriMesh::Point(p.x(), p.y(), p.z()));
      put(isConstrained, EdgeDescriptor(mesh.find_halfedge(from, v)), true);
      from = v;
    }
    put(isConstrained, EdgeDescriptor(mesh.find_halfedge(from, b)), true);
  }
}

// The edge length a region is remeshed at: the target, but no more than about the width of a
// narrow region (2 A / P is the width of a long strip), so that a strip thinner than the target
// becomes one row of well-shaped triangles instead of right triangles of aspect target : width.
double regionTarget(const TriMesh& mesh, double area, double target) {
  double perimeter = 0;
  for (const auto e : mesh.edges())
    if (mesh.is_boundary(e)) perimeter += mesh.calc_edge_length(e);
  if (!(perimeter > 0)) return target;
  constexpr double kWidthsPerEdge = 1.5;
  return std::min(target, kWidthsPerEdge * 2 * area / perimeter);
}

struct RegionTriangles {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// The mesh's faces as triangles wound along `normal`. CGAL keeps the input orientation; should
// a whole region come back reversed it is flipped, but a region with some faces reversed (folded)
// is rejected (returns false).
bool extractTriangles(const TriMesh& mesh, const Vec3& normal, double minArea, RegionTriangles& out,
                      double& area) {
  std::unordered_map<int, std::uint32_t> index;
  std::size_t along = 0, against = 0;
  area = 0;
  for (const auto f : mesh.faces()) {
    std::array<std::uint32_t, 3> tri{};
    std::array<Vec3, 3> p;
    int k = 0;
    std::array<VertexHandle, 3> handles;
    for (const auto v : mesh.fv_range(f)) {
      handles[k] = v;
      p[k++] = toVec3(mesh.point(v));
    }
    const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double a = 0.5 * n.norm();
    if (a <= minArea) continue;
    for (k = 0; k < 3; ++k) {
      auto [it, added] = index.try_emplace(handles[k].idx(), static_cast<std::uint32_t>(out.vertices.size()));
      if (added) out.vertices.push_back(p[k]);
      tri[k] = it->second;
    }
    (n.dot(normal) > 0 ? along : against) += 1;
    area += a;
    out.triangles.push_back(tri);
  }
  if (along > 0 && against > 0) return false;
  if (against > 0)
    for (auto& tri : out.triangles) std::swap(tri[1], tri[2]);
  return true;
}

// The region's source faces as patches: the fallback when remeshing fails.
RegionTriangles sourceTriangles(const Scene& scene, const SourceRegion& source) {
  RegionTriangles out;
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  for (const std::uint32_t t : source.faces) {
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = scene.triangles()[t][k];
      auto [it, added] = index.try_emplace(v, static_cast<std::uint32_t>(out.vertices.size()));
      if (added) out.vertices.push_back(scene.vertices()[v]);
      tri[k] = it->second;
    }
    out.triangles.push_back(tri);
  }
  return out;
}

// Smallest interior angle (degrees) and longest edge (m) of a set of patches.
struct Quality {
  double minAngleDeg = 180;
  double maxEdge = 0;
};

Quality qualityOf(const RegionTriangles& patches) {
  Quality q;
  for (const auto& tri : patches.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = patches.vertices[tri[k]];
      const Vec3 a = patches.vertices[tri[(k + 1) % 3]] - p, b = patches.vertices[tri[(k + 2) % 3]] - p;
      const double cosine = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
      q.minAngleDeg = std::min(q.minAngleDeg, std::acos(cosine) * 180 / std::numbers::pi);
      q.maxEdge = std::max(q.maxEdge, a.norm());
    }
  return q;
}

// The border of the region's welded mesh as segments, and its faces, ready for either mesher.
struct RegionInput {
  TriMesh mesh;
  std::vector<std::pair<Vec3, Vec3>> border;
};

// CGAL isotropic remeshing of the region at `edgeLength` (m), borders split to it and protected.
// Empty when the result is not a faithful cover of the region (area or orientation).
std::optional<RegionTriangles> isotropicPatches(TriMesh mesh, const SourceRegion& source, double sourceArea,
                                                double edgeLength) {
  const PointMap points(mesh);
  ConstraintMap isConstrained(mesh);
  splitConstrainedEdges(mesh, edgeLength, isConstrained);
  // No projection onto the input: the region is planar, and tangential relaxation keeps
  // vertices in the plane; projecting onto the split input (long fan triangles) is slow.
  PMP::isotropic_remeshing(faces(mesh), edgeLength, mesh,
                           PMP::parameters::number_of_iterations(kIterations)
                               .do_project(false)
                               .edge_is_constrained_map(isConstrained)
                               .protect_constraints(true)
                               .vertex_point_map(points));
  isConstrained.release();
  mesh.garbage_collection();
  RegionTriangles out;
  double area = 0;
  if (extractTriangles(mesh, source.region.normal, kDegenerateArea * edgeLength * edgeLength, out, area) &&
      std::abs(area - sourceArea) <= kAreaTolerance * sourceArea)
    return out;
  return std::nullopt;
}

// 2D constrained Delaunay refinement (Ruppert / Shewchuk, CGAL Mesh_2) of the region in its
// plane: every angle at least about 20.7° (sin² ≥ 0.125) away from input angles smaller than
// that, edges at most 4/3 × `edgeLength`, and graded: finer only where the region is narrow. It
// seeds the isotropic remeshing, and is kept itself where the uniform isotropic remeshing cannot
// resolve a feature narrower than the target.
struct MeshVertexInfo {
  int source = -1;  // index into the region's border points, −1 for a point the mesher added
};
using MeshVb = CGAL::Triangulation_vertex_base_with_info_2<MeshVertexInfo, Kernel,
                                                           CGAL::Delaunay_mesh_vertex_base_2<Kernel>>;
using MeshFb = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using MeshTds = CGAL::Triangulation_data_structure_2<MeshVb, MeshFb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, MeshTds, CGAL::Exact_predicates_tag>;
using MeshCriteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;

std::optional<RegionTriangles> delaunayPatches(const Scene& scene, const RegionInput& input,
                                               const SourceRegion& source, double sourceArea, double edgeLength) {
  const double maxEdge = 4.0 / 3.0 * edgeLength;
  const Vec3 n = source.region.normal;
  const Vec3 u = n.unitOrthogonal(), v = n.cross(u);  // u × v = n: counter-clockwise in 2D is along n
  auto flat = [&](const Vec3& p) { return Kernel::Point_2(u.dot(p), v.dot(p)); };

  Cdt cdt;
  std::vector<Vec3> borderPoints;
  auto vertexAt = [&](const Vec3& p) {
    const Cdt::Vertex_handle h = cdt.insert(flat(p));
    if (h->info().source < 0) {
      h->info().source = static_cast<int>(borderPoints.size());
      borderPoints.push_back(p);
    }
    return h;
  };
  // The border is inserted unsplit: the mesher splits it (by halving) where the size bound or an
  // encroaching point asks for it. Splitting it into even pieces beforehand makes chains of
  // nearly collinear constraints, on which CGAL's mesher was seen to cycle without inserting.
  for (const auto& [a, b] : input.border) {
    const Cdt::Vertex_handle ha = vertexAt(a), hb = vertexAt(b);
    if (ha != hb) cdt.insert_constraint(ha, hb);
  }
  if (cdt.dimension() < 2) return std::nullopt;

  // Inside: the face's centroid lies in one of the source faces (robust to holes, overlaps and
  // T-junctions, where a parity count over the border would not be).
  std::vector<std::array<Kernel::Point_2, 3>> sourceTriangles;
  for (const std::uint32_t t : source.faces) {
    const auto& tri = scene.triangles()[t];
    sourceTriangles.push_back({flat(scene.vertices()[tri[0]]), flat(scene.vertices()[tri[1]]),
                               flat(scene.vertices()[tri[2]])});
  }
  auto inside = [&](const Kernel::Point_2& c) {
    for (const auto& tri : sourceTriangles) {
      const auto o0 = CGAL::orientation(tri[0], tri[1], c), o1 = CGAL::orientation(tri[1], tri[2], c),
                 o2 = CGAL::orientation(tri[2], tri[0], c);
      const bool hasLeft = o0 == CGAL::LEFT_TURN || o1 == CGAL::LEFT_TURN || o2 == CGAL::LEFT_TURN;
      const bool hasRight = o0 == CGAL::RIGHT_TURN || o1 == CGAL::RIGHT_TURN || o2 == CGAL::RIGHT_TURN;
      if (!(hasLeft && hasRight)) return true;
    }
    return false;
  };
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    f->set_in_domain(!cdt.is_infinite(f) &&
                     inside(CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point())));

  CGAL::Delaunay_mesher_2<Cdt, MeshCriteria> mesher(cdt, MeshCriteria(0.125, maxEdge));
  mesher.init(true);
  // Each step inserts at most one point. A budget of many times the points a mesh of this size
  // needs turns any cycling of the mesher into a failure of this path instead of a hang.
  double perimeter = 0;
  for (const auto& [a, b] : input.border) perimeter += (b - a).norm();
  const double expectedPoints = sourceArea / (0.1 * maxEdge * maxEdge) + perimeter / (0.1 * maxEdge);
  const double budget = 1000 + 20 * expectedPoints;
  for (double step = 0; mesher.step_by_step_refine_mesh(); ++step)
    if (step > budget) return std::nullopt;

  RegionTriangles out;
  std::unordered_map<const void*, std::uint32_t> index;
  double area = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const Cdt::Vertex_handle h = f->vertex(k);
      auto [it, added] = index.try_emplace(&*h, static_cast<std::uint32_t>(out.vertices.size()));
      if (added) {
        // Border points keep their 3D position exactly; added points go onto the plane.
        const auto& p = h->point();
        out.vertices.push_back(h->info().source >= 0 ? borderPoints[h->info().source]
                                                     : Vec3(source.region.offset * n + p.x() * u + p.y() * v));
      }
      tri[k] = it->second;
    }
    const Vec3 a = out.vertices[tri[0]], b = out.vertices[tri[1]], c = out.vertices[tri[2]];
    const Vec3 normal = (b - a).cross(c - a);
    if (!(normal.dot(n) > 0)) return std::nullopt;
    area += 0.5 * normal.norm();
    out.triangles.push_back(tri);
  }
  if (std::abs(area - sourceArea) > kAreaTolerance * sourceArea) return std::nullopt;
  return out;
}

RegionInput regionInput(const Scene& scene, const SourceRegion& source, double weld) {
  RegionInput input{regionMesh(scene, source.faces, weld), {}};
  const PointMap points(input.mesh);
  PMP::duplicate_non_manifold_vertices(input.mesh, PMP::parameters::vertex_point_map(points));
  input.mesh.garbage_collection();
  for (const auto e : input.mesh.edges())
    if (input.mesh.is_boundary(e)) {
      const auto h = input.mesh.halfedge_handle(e, 0);
      input.border.emplace_back(toVec3(input.mesh.point(input.mesh.from_vertex_handle(h))),
                                toVec3(input.mesh.point(input.mesh.to_vertex_handle(h))));
    }
  return input;
}

// An OpenMesh mesh of triangles that form a manifold (the Delaunay mesher's output).
TriMesh meshOf(const RegionTriangles& patches) {
  TriMesh mesh;
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_halfedge_status();
  mesh.request_face_status();
  std::vector<VertexHandle> handles;
  handles.reserve(patches.vertices.size());
  for (const Vec3& p : patches.vertices) handles.push_back(mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z())));
  for (const auto& tri : patches.triangles) mesh.add_face(handles[tri[0]], handles[tri[1]], handles[tri[2]]);
  return mesh;
}

bool acceptable(const Quality& q, double target) {
  return q.minAngleDeg >= kMinAngleDeg && q.maxEdge <= kMaxEdgeFactor * target;
}

// Patches of one region. The region is first meshed by Delaunay refinement (good angles, graded
// at narrow features), which then seeds the isotropic remeshing (more uniform patch sizes); the
// isotropic result is kept where it meets the angle and edge bounds, the Delaunay mesh
// elsewhere. Inputs the Delaunay path cannot take (overlapping faces) are remeshed isotropically
// from their own faces; the source faces themselves are the last resort.
RegionTriangles remeshRegion(const Scene& scene, const SourceRegion& source, double target, double weld) {
  double sourceArea = 0;
  for (const std::uint32_t t : source.faces) sourceArea += scene.faceArea(t);
  std::optional<RegionTriangles> delaunay, isotropic;
  try {
    const RegionInput input = regionInput(scene, source, weld);
    const double edgeLength = regionTarget(input.mesh, sourceArea, target);
    delaunay = delaunayPatches(scene, input, source, sourceArea, edgeLength);
    if (delaunay) {
      isotropic = isotropicPatches(meshOf(*delaunay), source, sourceArea, edgeLength);
      if (isotropic && acceptable(qualityOf(*isotropic), target)) return std::move(*isotropic);
      return std::move(*delaunay);
    }
    isotropic = isotropicPatches(input.mesh, source, sourceArea, edgeLength);
  } catch (const std::exception&) {
    // A CGAL precondition on an unusual input: keep what succeeded rather than fail the model.
  }
  if (delaunay) return std::move(*delaunay);
  if (isotropic) return std::move(*isotropic);
  return sourceTriangles(scene, source);
}

}  // namespace

PatchMesh buildPatchMesh(const Scene& scene, const PatchMeshSettings& settings, Progress& progress) {
  const double target = settings.targetEdgeLength;
  if (!(target > 0) || !std::isfinite(target))
    throw std::invalid_argument("patch mesh: the target edge length must be a positive length");
  PatchMesh mesh;
  progress.check();
  std::vector<SourceRegion> sources = planarRegions(scene);
  if (sources.empty()) return mesh;
  // Coincident vertices are welded within 1e-9 of the scene's size.
  const double weld = 1e-9 * std::max(1.0, scene.bounds().diagonal().norm());
  mesh.regions.reserve(sources.size());
  progress.report("patch mesh", 0);
  for (std::size_t r = 0; r < sources.size(); ++r) {
    progress.check();
    RegionTriangles patches = remeshRegion(scene, sources[r], target, weld);
    PatchRegion& region = mesh.regions.emplace_back(std::move(sources[r].region));
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), patches.vertices.begin(), patches.vertices.end());
    region.patches.reserve(patches.triangles.size());
    for (const auto& tri : patches.triangles) {
      region.patches.push_back(static_cast<std::uint32_t>(mesh.triangles.size()));
      mesh.triangles.push_back({base + tri[0], base + tri[1], base + tri[2]});
      mesh.patchRegion.push_back(static_cast<std::uint32_t>(r));
    }
    progress.report("patch mesh", static_cast<double>(r + 1) / static_cast<double>(sources.size()));
  }
  return mesh;
}

}  // namespace luxplan::transport
