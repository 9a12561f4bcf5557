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
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "region_outline.h"

namespace luxplan::transport {

namespace {

using detail::RegionOutline;
using detail::RegionTriangles;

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
    return map.m_mesh->property(map.m_property, TriMesh::EdgeHandle(static_cast<int>(e.idx()))) !=
           0;
  }
  friend void put(const ConstraintMap& map, key_type e, bool constrained) {
    map.m_mesh->property(map.m_property, TriMesh::EdgeHandle(static_cast<int>(e.idx()))) =
        constrained ? 1 : 0;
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

// A region may have at most kBudgetFactor × (A / h² + P / h) + P / kMinStripWidth + kBudgetBase
// patches (A its area, P its border's length, h the target): a mesh of edges near h needs about
// 2.3 A / h² inside and P / h along the border, and a strip of width w one row of about
// 1.3 P / (2 w). Slivers narrower than about a centimetre exceed the budget and keep their faces,
// bisected to the target.
constexpr double kBudgetFactor = 8;
// Detail: regions smaller than kDetailArea (m²) or narrower on average than kDetailWidth (m;
// twice the area over the perimeter) keep their faces, bisected to the target. Meshing them
// with good angles takes patches about as wide as the region: a railing's or a chair's facets
// (FZK-Haus: 7 m² of them) became 33 k of its 72 k patches, for light that is a fraction of a
// per cent of any room's.
constexpr double kDetailArea = 0.02;
constexpr double kDetailWidth = 0.02;
constexpr double kMinStripWidth = 0.01;  // m
constexpr double kBudgetBase = 16;
// Delaunay refinement is not tried on borders with an angle below this (rad): CGAL's cluster
// splitting was seen to compute NaN points near such angles, which no exception reports.
constexpr double kMinBorderAngle = 0.5 * std::numbers::pi / 180;
// Border points collinear with their neighbours are dropped next to edges shorter than this ×
// the target (see detail::regionOutline).
constexpr double kShortBorderEdge = 0.1;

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
    for (int k = 0; k < 3; ++k)
      conflict |= usedHalfedges.contains(directedKey(v[k], v[(k + 1) % 3]));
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
  const Vec3 a = toVec3(mesh.point(*it)), b = toVec3(mesh.point(*++it)),
             c = toVec3(mesh.point(*++it));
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
      const Vec3 n1 =
          faceNormalOf(mesh, mesh.face_handle(mesh.opposite_halfedge_handle(h))).normalized();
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
double regionTarget(double area, double perimeter, double target) {
  if (!(perimeter > 0)) return target;
  constexpr double kWidthsPerEdge = 1.5;
  return std::min(target, kWidthsPerEdge * 2 * area / perimeter);
}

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
      auto [it, added] =
          index.try_emplace(handles[k].idx(), static_cast<std::uint32_t>(out.vertices.size()));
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

// The region's non-degenerate source faces as patches, unchanged.
RegionTriangles sourceTriangles(const Scene& scene, const SourceRegion& source) {
  RegionTriangles out;
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  for (const std::uint32_t t : source.faces) {
    if (!(scene.faceArea(t) > 0)) continue;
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
      const Vec3 a = patches.vertices[tri[(k + 1) % 3]] - p,
                 b = patches.vertices[tri[(k + 2) % 3]] - p;
      const double cosine = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
      q.minAngleDeg = std::min(q.minAngleDeg, std::acos(cosine) * 180 / std::numbers::pi);
      q.maxEdge = std::max(q.maxEdge, a.norm());
    }
  return q;
}

// CGAL isotropic remeshing of the region at `edgeLength` (m), borders split to it and protected.
// Empty when the result is not a faithful cover of the region (area or orientation).
std::optional<RegionTriangles> isotropicPatches(TriMesh mesh, const SourceRegion& source,
                                                double sourceArea, double edgeLength,
                                                std::size_t maxPatches) {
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
  if (extractTriangles(mesh, source.region.normal, kDegenerateArea * edgeLength * edgeLength, out,
                       area) &&
      std::abs(area - sourceArea) <= kAreaTolerance * sourceArea &&
      out.triangles.size() <= maxPatches)
    return out;
  return std::nullopt;
}

// 2D constrained Delaunay refinement (Ruppert / Shewchuk, CGAL Mesh_2) of the region in its
// plane: every angle at least about 20.7° (sin² ≥ 0.125) away from input angles smaller than
// that, edges at most 4/3 × `edgeLength`, and graded: finer only where the region is narrow. It
// seeds the isotropic remeshing, and is kept itself where the uniform isotropic remeshing cannot
// resolve a feature narrower than the target.
//
// The mesher's kernel checks the points it constructs. CGAL's cluster splitting (acute border
// corners, Shewchuk's "concentric shells") was seen to make a NaN point from the border of a
// duplex.ifc ceiling; the first exact predicate on it converts NaN to GMP, which raises SIGFPE,
// and no exception. A non-finite point, or a zero shift (on which the shell search loops
// forever), throws NonFinitePoint instead, and the region takes another path. Every region is
// meshed with it: duplex.ifc also made a NaN in a region without acute corners. (Deriving from
// CGAL's kernel changes the apartment's links by 0.01 %, its patch count not at all.)
struct NonFinitePoint : std::runtime_error {
  NonFinitePoint()
      : std::runtime_error("patch mesh: CGAL's mesher constructed a non-finite point") {}
};

bool isFinite(const Kernel::Point_2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

struct MeshKernel : public Kernel {
  struct Construct_translated_point_2 : public Kernel::Construct_translated_point_2 {
    Kernel::Point_2 operator()(const Kernel::Point_2& p, const Kernel::Vector_2& shift) const {
      if (!(shift.x() != 0 || shift.y() != 0)) throw NonFinitePoint();
      const Kernel::Point_2 q = Kernel::Construct_translated_point_2::operator()(p, shift);
      if (!isFinite(q)) throw NonFinitePoint();
      return q;
    }
  };
  struct Construct_circumcenter_2 : public Kernel::Construct_circumcenter_2 {
    using Kernel::Construct_circumcenter_2::operator();
    Kernel::Point_2 operator()(const Kernel::Point_2& p, const Kernel::Point_2& q,
                               const Kernel::Point_2& r) const {
      const Kernel::Point_2 c = Kernel::Construct_circumcenter_2::operator()(p, q, r);
      if (!isFinite(c)) throw NonFinitePoint();
      return c;
    }
  };
  Construct_translated_point_2 construct_translated_point_2_object() const { return {}; }
  Construct_circumcenter_2 construct_circumcenter_2_object() const { return {}; }
};

struct MeshVertexInfo {
  int source = -1;  // index into the region's border points, −1 for a point the mesher added
};
template <class K>
using MeshCdt = CGAL::Constrained_Delaunay_triangulation_2<
    K,
    CGAL::Triangulation_data_structure_2<
        CGAL::Triangulation_vertex_base_with_info_2<MeshVertexInfo, K,
                                                    CGAL::Delaunay_mesh_vertex_base_2<K>>,
        CGAL::Delaunay_mesh_face_base_2<K>>,
    CGAL::Exact_predicates_tag>;
using CheckedCdt = MeshCdt<MeshKernel>;
// Border angles below this (rad) make CGAL's mesher split edges in clusters (concentric shells).
constexpr double kClusterAngle = std::numbers::pi / 3;

// `border`: the outline's border as segments (in the order CGAL is to see them), m.
template <class Cdt>
std::optional<RegionTriangles> delaunayPatches(const RegionOutline& outline,
                                               const std::vector<std::pair<Vec3, Vec3>>& border,
                                               const SourceRegion& source, double edgeLength,
                                               std::size_t maxPatches) {
  const double maxEdge = 4.0 / 3.0 * edgeLength;
  const Vec3 n = source.region.normal;
  using Point_2 = typename Cdt::Point;
  using Vertex_handle = typename Cdt::Vertex_handle;
  auto flat = [&](const Vec3& p) { return Point_2(outline.u.dot(p), outline.v.dot(p)); };

  Cdt cdt;
  std::vector<Vec3> borderPoints;
  auto vertexAt = [&](const Vec3& p) {
    const Vertex_handle h = cdt.insert(flat(p));
    if (h->info().source < 0) {
      h->info().source = static_cast<int>(borderPoints.size());
      borderPoints.push_back(p);
    }
    return h;
  };
  // The border is inserted unsplit: the mesher splits it (by halving) where the size bound or an
  // encroaching point asks for it. Splitting it into even pieces beforehand makes chains of
  // nearly collinear constraints, on which CGAL's mesher was seen to cycle without inserting.
  for (const auto& [a, b] : border) {
    const Vertex_handle ha = vertexAt(a), hb = vertexAt(b);
    if (ha != hb) cdt.insert_constraint(ha, hb);
  }
  if (cdt.dimension() < 2) return std::nullopt;
  // Crossing or overlapping constraints (overlapping faces) make CGAL construct intersection
  // points, inexactly: such borders are not meshed here.
  if (cdt.number_of_vertices() != borderPoints.size()) return std::nullopt;

  // Inside: the face's centroid lies in one of the cleaned faces (robust to holes and overlaps,
  // where a parity count over the border would not be).
  std::vector<std::array<Point_2, 3>> triangles;
  triangles.reserve(outline.triangles.size());
  const auto point2 = [&](std::uint32_t k) {
    return Point_2(outline.points[k].x(), outline.points[k].y());
  };
  for (const auto& tri : outline.triangles)
    triangles.push_back({point2(tri[0]), point2(tri[1]), point2(tri[2])});
  auto inside = [&](const Point_2& c) {
    for (const auto& tri : triangles) {
      const Point_2 &p0 = tri[0], &p1 = tri[1], &p2 = tri[2];
      const auto o0 = CGAL::orientation(p0, p1, c), o1 = CGAL::orientation(p1, p2, c),
                 o2 = CGAL::orientation(p2, p0, c);
      const bool hasLeft = o0 == CGAL::LEFT_TURN || o1 == CGAL::LEFT_TURN || o2 == CGAL::LEFT_TURN;
      const bool hasRight =
          o0 == CGAL::RIGHT_TURN || o1 == CGAL::RIGHT_TURN || o2 == CGAL::RIGHT_TURN;
      if (!(hasLeft && hasRight)) return true;
    }
    return false;
  };
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    f->set_in_domain(!cdt.is_infinite(f) &&
                     inside(CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(),
                                           f->vertex(2)->point())));

  CGAL::Delaunay_mesher_2<Cdt, CGAL::Delaunay_mesh_size_criteria_2<Cdt>> mesher(
      cdt, CGAL::Delaunay_mesh_size_criteria_2<Cdt>(0.125, maxEdge));
  mesher.init(true);
  // Each step inserts at most one point, and each point adds about two triangles: past the
  // region's patch budget (which also ends any cycling of the mesher) this path fails.
  for (std::size_t step = 0; mesher.step_by_step_refine_mesh(); ++step)
    if (2 * step > maxPatches) return std::nullopt;

  RegionTriangles out;
  std::unordered_map<const void*, std::uint32_t> index;
  double area = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const Vertex_handle h = f->vertex(k);
      auto [it, added] = index.try_emplace(&*h, static_cast<std::uint32_t>(out.vertices.size()));
      if (added) {
        // Border points keep their 3D position exactly; added points go onto the plane.
        const auto& p = h->point();
        const Vec3 position =
            h->info().source >= 0
                ? borderPoints[static_cast<std::size_t>(h->info().source)]
                : Vec3(source.region.offset * n + p.x() * outline.u + p.y() * outline.v);
        if (!position.allFinite()) return std::nullopt;
        out.vertices.push_back(position);
      }
      tri[k] = it->second;
    }
    const Vec3 a = out.vertices[tri[0]], b = out.vertices[tri[1]], c = out.vertices[tri[2]];
    const Vec3 normal = (b - a).cross(c - a);
    if (!(normal.dot(n) > 0)) return std::nullopt;
    area += 0.5 * normal.norm();
    out.triangles.push_back(tri);
  }
  if (out.triangles.size() > maxPatches) return std::nullopt;
  if (!(std::abs(area - outline.area) <= kAreaTolerance * outline.area)) return std::nullopt;
  return out;
}

// The region's welded 3D mesh, for isotropic remeshing from its own faces.
TriMesh regionInputMesh(const Scene& scene, const SourceRegion& source, double weld) {
  TriMesh mesh = regionMesh(scene, source.faces, weld);
  const PointMap points(mesh);
  PMP::duplicate_non_manifold_vertices(mesh, PMP::parameters::vertex_point_map(points));
  mesh.garbage_collection();
  return mesh;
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
  for (const Vec3& p : patches.vertices)
    handles.push_back(mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z())));
  for (const auto& tri : patches.triangles)
    mesh.add_face(handles[tri[0]], handles[tri[1]], handles[tri[2]]);
  return mesh;
}

bool acceptable(const Quality& q, double target) {
  return q.minAngleDeg >= kMinAngleDeg && q.maxEdge <= kMaxEdgeFactor * target;
}

// How a region's patches were made.
enum class RegionMeshing { Remeshed, Kept, Fallback };

// Patches of one region. The region is cleaned in its plane (regionOutline) and meshed by
// Delaunay refinement (good angles, graded at narrow features), which then seeds the isotropic
// remeshing (more uniform patch sizes); the isotropic result is kept where it meets the angle
// and edge bounds, the Delaunay mesh elsewhere. Borders the Delaunay path cannot take
// (overlapping faces) are remeshed isotropically from their own faces. Detail regions (small
// or narrow, see kDetailArea) keep their faces bisected to the target; where every way fails
// or exceeds the patch budget, the source faces are bisected to the target (the fallback).
// `sourceArea`: the area of the region's faces, m² (at least the minimum patch area).
RegionTriangles remeshRegion(const Scene& scene, const SourceRegion& source, double sourceArea,
                             double target, double weld, RegionMeshing& how) {
  how = RegionMeshing::Remeshed;
  std::optional<RegionTriangles> delaunay, isotropic;
  std::size_t fallbackBudget = source.faces.size();
  try {
    const RegionOutline outline = detail::regionOutline(scene, source, kShortBorderEdge * target);
    const double perimeter = outline.perimeter;
    if (sourceArea < kDetailArea || (perimeter > 0 && 2 * sourceArea / perimeter < kDetailWidth)) {
      how = RegionMeshing::Kept;
      RegionTriangles bisected = detail::bisectedSourceFaces(scene, source, 4.0 / 3.0 * target);
      return bisected;
    }
    const double budget = kBudgetFactor * (sourceArea / (target * target) + perimeter / target) +
                          perimeter / kMinStripWidth + kBudgetBase;
    const auto maxPatches = static_cast<std::size_t>(budget);
    fallbackBudget = std::max(fallbackBudget, maxPatches);
    const double edgeLength = regionTarget(sourceArea, perimeter, target);
    // About 2.3 A / e² equilateral triangles of edge e cover the region.
    const bool isotropicFits = 2.3 * sourceArea / (edgeLength * edgeLength) <= budget;
    // A region the cleaning left as it was gets its border from its welded mesh, in that
    // mesh's edge order, as before the cleaning existed: CGAL's refinement depends on the
    // order, and the floor plans' patch meshes stay exactly as they were.
    const bool cleaned =
        outline.mergedPoints + outline.droppedFaces + outline.splitEdges + outline.collinearPoints >
        0;
    std::optional<TriMesh> inputMesh;
    if (!cleaned) inputMesh = regionInputMesh(scene, source, weld);
    std::vector<std::pair<Vec3, Vec3>> border;
    if (inputMesh) {
      for (const auto e : inputMesh->edges())
        if (inputMesh->is_boundary(e)) {
          const auto h = inputMesh->halfedge_handle(e, 0);
          border.emplace_back(toVec3(inputMesh->point(inputMesh->from_vertex_handle(h))),
                              toVec3(inputMesh->point(inputMesh->to_vertex_handle(h))));
        }
    } else {
      for (const auto& [a, b] : outline.border)
        border.emplace_back(outline.positions[a], outline.positions[b]);
    }
    if (!border.empty() && outline.area > 0 && outline.minBorderAngle >= kMinBorderAngle)
      delaunay = delaunayPatches<CheckedCdt>(outline, border, source, edgeLength, maxPatches);

    if (delaunay) {
      if (isotropicFits)
        isotropic =
            isotropicPatches(meshOf(*delaunay), source, outline.area, edgeLength, maxPatches);
      if (isotropic && acceptable(qualityOf(*isotropic), target)) return std::move(*isotropic);
      return std::move(*delaunay);
    }
    // Only for borders without acute corners: CGAL's isotropic remeshing of slivers was seen to
    // take minutes (80 s for a 3 m wedge with a 0.19° tip).
    if (isotropicFits && inputMesh && outline.minBorderAngle >= kClusterAngle)
      isotropic = isotropicPatches(*inputMesh, source, sourceArea, edgeLength, maxPatches);
  } catch (const std::exception&) {
    // A CGAL precondition, or a non-finite point of the mesher (NonFinitePoint), on an unusual
    // input: keep what succeeded rather than fail the model.
  }
  if (delaunay) return std::move(*delaunay);
  if (isotropic) return std::move(*isotropic);
  how = RegionMeshing::Fallback;
  // Bisected to the split threshold of the other paths; where even that exceeds the budget
  // (long slivers), the source faces stay as they are.
  RegionTriangles bisected = detail::bisectedSourceFaces(scene, source, 4.0 / 3.0 * target);
  if (bisected.triangles.size() > fallbackBudget) return sourceTriangles(scene, source);
  return bisected;
}

// Two elements' faces that coincide, facing the same way (a rafter's underside flush with the
// roof's, a lining drawn on a wall): the room sees one surface there, not two. The faces of the
// smaller region (by area) whose centroid lies on a face of the larger one are dropped before
// meshing; their number and area are returned. Without this both became patches, each
// reflecting towards the room: on FZK-Haus the attic floor's form factors summed to 1.09.
std::pair<std::size_t, double> dropCoincidentFaces(const Scene& scene,
                                                   std::vector<SourceRegion>& sources) {
  constexpr double kOffset = 1e-4;  // m: the cleaning's own merge distance
  constexpr double kNormalDot = 1 - 1e-6;
  struct Plane {
    std::size_t region;
    double offset, area;
  };
  std::map<std::array<long, 3>, std::vector<Plane>> byNormal;
  for (std::size_t r = 0; r < sources.size(); ++r) {
    const Vec3& n = sources[r].region.normal;
    double area = 0;
    for (std::uint32_t t : sources[r].faces) area += scene.faceArea(t);
    byNormal[{std::lround(n.x() * 1e3), std::lround(n.y() * 1e3), std::lround(n.z() * 1e3)}]
        .push_back({r, sources[r].region.offset, area});
  }
  const auto& vertices = scene.vertices();
  const auto& triangles = scene.triangles();
  auto centroid = [&](std::uint32_t t) {
    return (vertices[triangles[t][0]] + vertices[triangles[t][1]] + vertices[triangles[t][2]]) /
           3.0;
  };
  std::size_t dropped = 0;
  double droppedArea = 0;
  for (auto& [key, planes] : byNormal) {
    if (planes.size() < 2) continue;
    std::sort(planes.begin(), planes.end(),
              [](const Plane& a, const Plane& b) { return a.offset < b.offset; });
    for (std::size_t i = 0; i < planes.size(); ++i)
      for (std::size_t j = i + 1;
           j < planes.size() && planes[j].offset - planes[i].offset <= kOffset; ++j) {
        SourceRegion& a = sources[planes[i].region];
        SourceRegion& b = sources[planes[j].region];
        if (a.region.normal.dot(b.region.normal) < kNormalDot || a.faces.empty() || b.faces.empty())
          continue;
        const bool aLarger =
            planes[i].area > planes[j].area ||
            (planes[i].area == planes[j].area && planes[i].region < planes[j].region);
        SourceRegion& large = aLarger ? a : b;
        SourceRegion& small = aLarger ? b : a;
        // In the larger region's plane: a 2D frame, and its faces as triangles with bounds.
        const Vec3 n = large.region.normal;
        const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
        auto flat = [&](const Vec3& p) { return Vec2(u.dot(p), v.dot(p)); };
        std::vector<std::array<Vec2, 3>> cover;
        Eigen::AlignedBox2d coverBounds;
        for (std::uint32_t t : large.faces) {
          cover.push_back({flat(vertices[triangles[t][0]]), flat(vertices[triangles[t][1]]),
                           flat(vertices[triangles[t][2]])});
          for (const Vec2& p : cover.back()) coverBounds.extend(p);
        }
        auto cross2 = [](const Vec2& e, const Vec2& f) { return e.x() * f.y() - e.y() * f.x(); };
        auto covered = [&](const Vec2& c) {
          if (!coverBounds.contains(c)) return false;
          for (const auto& [p, q, w] : cover) {
            const double d1 = cross2(q - p, c - p), d2 = cross2(w - q, c - q),
                         d3 = cross2(p - w, c - w);
            const double area2 = std::abs(cross2(q - p, w - p));
            const double slack = -1e-9 * std::max(area2, 1e-12);
            if ((d1 >= slack && d2 >= slack && d3 >= slack) ||
                (d1 <= -slack && d2 <= -slack && d3 <= -slack))
              return true;
          }
          return false;
        };
        std::vector<std::uint32_t> kept;
        for (std::uint32_t t : small.faces) {
          if (covered(flat(centroid(t)))) {
            ++dropped;
            droppedArea += scene.faceArea(t);
          } else {
            kept.push_back(t);
          }
        }
        small.faces = std::move(kept);
      }
  }
  return {dropped, droppedArea};
}
}  // namespace

PatchMesh buildPatchMesh(const Scene& scene, const PatchMeshSettings& settings,
                         Progress& progress) {
  const double target = settings.targetEdgeLength;
  LUXPLAN_CHECK_MSG(target > 0 && std::isfinite(target),
                    "patch mesh: the target edge length must be a positive finite length");
  PatchMesh mesh;
  progress.check();
  const std::vector<std::int32_t>& roomOf =
      settings.faceRooms ? *settings.faceRooms : scene.faceRooms();
  double roomArea = 0;
  for (std::size_t t = 0; t < scene.triangleCount(); ++t)
    if (!facesARoom(scene, roomOf, t)) {
      ++mesh.outsideFaces;
      mesh.outsideArea += scene.faceArea(t);
    } else {
      roomArea += scene.faceArea(t);
    }
  // Refused before meshing: each patch costs about 5 kB once linked (the 99-room office, 620,000
  // patches, peaks at 3 GB), and remeshing would allocate that much before anything reports.
  const double expected = roomArea / (std::sqrt(3.0) / 4 * target * target);
  if (expected > limits::kPatches)
    throw Error(
        "", fmt::format(
                "the model's {:.0f} m² of room surfaces would make about {:.3g} patches of {:g} m "
                "(at most {:g}): give a larger patch size, or work on a part of the building",
                roomArea, expected, target, limits::kPatches));
  std::vector<SourceRegion> sources = planarRegions(scene, settings.faceRooms);
  if (sources.empty()) return mesh;
  std::tie(mesh.coincidentFaces, mesh.coincidentArea) = dropCoincidentFaces(scene, sources);
  // Coincident vertices are welded within 1e-9 of the scene's size.
  const double weld = 1e-9 * std::max(1.0, scene.bounds().diagonal().norm());
  mesh.regions.reserve(sources.size());
  progress.report("patch mesh", 0);
  // The regions are meshed independently, in parallel, and put together in their order: the
  // mesh is the same whichever thread meshed what.
  struct Meshed {
    double sourceArea = 0;
    RegionMeshing how = RegionMeshing::Remeshed;
    RegionTriangles patches;
  };
  std::vector<Meshed> meshed(sources.size());
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sources.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t r = range.begin(); r != range.end(); ++r) {
                        progress.check();
                        Meshed& m = meshed[r];
                        for (const std::uint32_t t : sources[r].faces)
                          m.sourceArea += scene.faceArea(t);
                        if (!sources[r].faces.empty() && m.sourceArea >= settings.minPatchArea)
                          m.patches =
                              remeshRegion(scene, sources[r], m.sourceArea, target, weld, m.how);
                        progress.report("patch mesh", static_cast<double>(++done) /
                                                          static_cast<double>(sources.size()));
                      }
                    });
  progress.check();
  for (std::size_t r = 0; r < sources.size(); ++r) {
    if (sources[r].faces.empty()) continue;  // wholly coincident with a larger region
    const double sourceArea = meshed[r].sourceArea;
    if (sourceArea < settings.minPatchArea) {
      ++mesh.smallRegions;
      mesh.smallArea += sourceArea;
      continue;
    }
    const RegionMeshing how = meshed[r].how;
    RegionTriangles patches = std::move(meshed[r].patches);
    if (how == RegionMeshing::Kept) ++mesh.keptRegions;
    if (how == RegionMeshing::Fallback) ++mesh.fallbackRegions;
    PatchRegion& region = mesh.regions.emplace_back(std::move(sources[r].region));
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), patches.vertices.begin(), patches.vertices.end());
    region.patches.reserve(patches.triangles.size());
    for (const auto& tri : patches.triangles) {
      region.patches.push_back(static_cast<std::uint32_t>(mesh.triangles.size()));
      mesh.triangles.push_back({base + tri[0], base + tri[1], base + tri[2]});
      mesh.patchRegion.push_back(static_cast<std::uint32_t>(mesh.regions.size() - 1));
    }
  }
  return mesh;
}

}  // namespace luxplan::transport
