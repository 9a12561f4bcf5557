// SPDX-License-Identifier: MIT
// Polygon triangulation with CGAL's constrained Delaunay triangulation; the only CGAL unit of
// core, kept apart because CGAL headers are slow to compile.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <queue>
#include <set>

#include "luxplan/core/geometry.h"

namespace luxplan {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  int nesting = -1;
  bool inDomain() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

// Marks faces by how many constraint boundaries separate them from the infinite face
// (CGAL's polygon-with-holes example): odd nesting is inside the domain.
void markDomains(Cdt& cdt) {
  for (auto f : cdt.all_face_handles()) f->info().nesting = -1;
  // Faces across a constraint from a flooded face, with the level they get.
  std::queue<std::pair<Cdt::Face_handle, int>> border;
  auto flood = [&](Cdt::Face_handle start, int level) {
    std::queue<Cdt::Face_handle> queue;
    queue.push(start);
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.front();
      queue.pop();
      if (f->info().nesting != -1) continue;
      f->info().nesting = level;
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, i)))
          border.emplace(n, level + 1);
        else
          queue.push(n);
      }
    }
  };
  flood(cdt.infinite_face(), 0);
  while (!border.empty()) {
    auto [face, level] = border.front();
    border.pop();
    if (face->info().nesting == -1) flood(face, level);
  }
}

void insertRing(Cdt& cdt, const Polygon2& ring, std::uint32_t firstIndex,
                std::set<Cdt::Vertex_handle>& inserted) {
  std::vector<Cdt::Vertex_handle> handles;
  handles.reserve(ring.size());
  for (std::size_t i = 0; i < ring.size(); ++i) {
    auto v = cdt.insert(Kernel::Point_2(ring[i].x(), ring[i].y()));
    v->info() = firstIndex + static_cast<std::uint32_t>(i);
    handles.push_back(v);
    inserted.insert(v);
  }
  for (std::size_t i = 0; i < handles.size(); ++i) {
    auto a = handles[i];
    auto b = handles[(i + 1) % handles.size()];
    if (a != b) cdt.insert_constraint(a, b);
  }
}
}  // namespace

std::vector<std::array<std::uint32_t, 3>> triangulate(const Polygon2& outer,
                                                      const std::vector<Polygon2>& holes) {
  Cdt cdt;
  std::set<Cdt::Vertex_handle> inserted;
  std::uint32_t next = 0;
  insertRing(cdt, outer, next, inserted);
  next += static_cast<std::uint32_t>(outer.size());
  for (const Polygon2& hole : holes) {
    insertRing(cdt, hole, next, inserted);
    next += static_cast<std::uint32_t>(hole.size());
  }
  // Constraints that cross make vertices of their own, at the crossings, which index no input
  // point (their info is uninitialised: an IFC profile that crossed itself after one coordinate
  // changed made triangles that indexed past the mesh's vertices).
  for (auto v : cdt.finite_vertex_handles())
    if (!inserted.contains(v)) return {};
  markDomains(cdt);
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (auto f : cdt.finite_face_handles()) {
    if (!f->info().inDomain()) continue;
    // CGAL faces are counter-clockwise.
    triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  return triangles;
}

}  // namespace luxplan
