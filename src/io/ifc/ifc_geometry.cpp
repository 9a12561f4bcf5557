// SPDX-License-Identifier: MIT
#include "ifc_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "luxplan/core/error.h"

namespace luxplan::io::ifc {
namespace {

/// Largest angle of one straight piece of a discretised arc, radians (5°: a full circle's
/// area comes out 0.17 % small).
constexpr double kArcStep = 5.0 * std::numbers::pi / 180.0;

bool iequals(const std::string& a, const char* b) {
  const std::size_t n = std::char_traits<char>::length(b);
  if (a.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

double extent(const std::vector<Vec2>& points) {
  Eigen::AlignedBox2d box;
  for (const Vec2& p : points) box.extend(p);
  return box.isEmpty() ? 0.0 : box.diagonal().norm();
}

// Drops repeated consecutive points and a closing point equal to the first.
template <class P>
void dropRepeats(std::vector<P>& loop) {
  if (loop.empty()) return;
  Eigen::AlignedBox<double, P::RowsAtCompileTime> box;
  for (const P& p : loop) box.extend(p);
  const double eps = 1e-9 * (1.0 + box.diagonal().norm());
  std::vector<P> out;
  out.reserve(loop.size());
  for (const P& p : loop)
    if (out.empty() || (p - out.back()).norm() > eps) out.push_back(p);
  while (out.size() > 1 && (out.front() - out.back()).norm() <= eps) out.pop_back();
  loop = std::move(out);
}

void appendCurve(std::vector<Vec2>& out, const std::vector<Vec2>& piece) {
  for (const Vec2& p : piece) {
    if (!out.empty() && (p - out.back()).norm() <= 1e-9 * (1.0 + p.norm())) continue;
    out.push_back(p);
  }
}

// Points of an arc of the circle/ellipse `frame` (2D placement) from angle a0 over `sweep`.
std::vector<Vec2> arcPoints(const Transform& frame, double rx, double ry, double a0, double sweep) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / kArcStep - 1e-9)));
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + sweep * i / n;
    const Vec3 p = frame * Vec3(rx * std::cos(a), ry * std::sin(a), 0);
    out.emplace_back(p.x(), p.y());
  }
  return out;
}

// The arc through three points, discretised from a over b to c.
std::vector<Vec2> threePointArc(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double d =
      2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
  if (std::abs(d) < 1e-12 * (1 + a.squaredNorm() + b.squaredNorm() + c.squaredNorm()))
    return {a, c};  // collinear: a straight segment
  const double a2 = a.squaredNorm(), b2 = b.squaredNorm(), c2 = c.squaredNorm();
  const Vec2 center((a2 * (b.y() - c.y()) + b2 * (c.y() - a.y()) + c2 * (a.y() - b.y())) / d,
                    (a2 * (c.x() - b.x()) + b2 * (a.x() - c.x()) + c2 * (b.x() - a.x())) / d);
  const double r = (a - center).norm();
  auto angle = [&](const Vec2& p) { return std::atan2(p.y() - center.y(), p.x() - center.x()); };
  const double ta = angle(a);
  auto ccw = [](double from, double to) {
    double s = to - from;
    while (s < 0) s += 2 * std::numbers::pi;
    while (s >= 2 * std::numbers::pi) s -= 2 * std::numbers::pi;
    return s;
  };
  const double toB = ccw(ta, angle(b)), toC = ccw(ta, angle(c));
  const double sweep = toB <= toC ? toC : toC - 2 * std::numbers::pi;  // pass through b
  Transform frame = Transform::Identity();
  frame.translation() = Vec3(center.x(), center.y(), 0);
  auto points = arcPoints(frame, r, r, ta, sweep);
  points.front() = a;
  points.back() = c;
  return points;
}

// Orients the triangles [first, end) of `mesh` outward where they are closed shells: each
// connected part's faces made consistent with one another, then turned so that the part bounds
// a positive volume. Exporters write shells with faces pointing every way (the duplex's Revit
// ceilings, IfcFaceBasedSurfaceModel boxes whose top and bottom point in), and a ceiling's
// underside that faces up lets no luminaire hang under it and reflects no light into the room.
// A part that is open, or has an edge of more than two faces, is left as it is: its
// orientation says nothing.
void orientShellOutward(Mesh& mesh, std::size_t first) {
  const std::size_t end = mesh.triangles.size();
  if (end - first < 4) return;
  Eigen::AlignedBox3d box;
  for (std::size_t t = first; t < end; ++t)
    for (std::uint32_t v : mesh.triangles[t]) box.extend(mesh.vertices[v]);
  const double unit = std::max(box.diagonal().norm(), 1e-300) * 1e-9;
  // Vertices welded by position (faces of a shell repeat their shared corners).
  std::map<std::array<long long, 3>, std::uint32_t> weld;
  auto id = [&](std::uint32_t v) {
    const Vec3 q = (mesh.vertices[v] - box.min()) / unit;
    const std::array<long long, 3> key{std::llround(q.x()), std::llround(q.y()),
                                       std::llround(q.z())};
    return weld.emplace(key, static_cast<std::uint32_t>(weld.size())).first->second;
  };
  const std::size_t n = end - first;
  // Each undirected edge with the triangles along it and whether they run it from low to high,
  // and each triangle's three edges.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::pair<std::size_t, bool>>>
      edges;
  std::vector<std::array<std::pair<std::uint32_t, std::uint32_t>, 3>> edgesOf(n);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[first + t];
    const std::array<std::uint32_t, 3> w{id(tri[0]), id(tri[1]), id(tri[2])};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = w[k], b = w[(k + 1) % 3];
      if (a == b) return;  // a degenerate triangle: not a clean shell
      edgesOf[t][k] = {std::min(a, b), std::max(a, b)};
      edges[edgesOf[t][k]].push_back({t, a < b});
    }
  }
  for (const auto& [edge, along] : edges)
    if (along.size() != 2) return;  // open, or an edge of three faces
  // Breadth first over each part: a neighbour must run the shared edge the other way.
  std::vector<int> flip(n, -1);    // -1 unvisited, 0 kept, 1 reversed
  std::vector<std::size_t> queue;  // of one part; once walked, the part
  const Vec3 origin = box.center();
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (flip[seed] >= 0) continue;
    queue.assign(1, seed);
    flip[seed] = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::size_t t = queue[head];
      for (const auto& edge : edgesOf[t]) {
        const auto& along = edges.at(edge);
        const auto& mine = along[0].first == t ? along[0] : along[1];
        const auto& other = along[0].first == t ? along[1] : along[0];
        const bool mineForward = mine.second != (flip[t] == 1);
        const int wanted = other.second == mineForward ? 1 : 0;  // the same direction: reverse it
        if (flip[other.first] < 0) {
          flip[other.first] = wanted;
          queue.push_back(other.first);
        } else if (flip[other.first] != wanted) {
          return;  // not orientable (a Möbius-like soup): leave everything
        }
      }
    }
    double volume = 0;
    for (std::size_t t : queue) {
      auto tri = mesh.triangles[first + t];
      if (flip[t] == 1) std::swap(tri[1], tri[2]);
      volume += (mesh.vertices[tri[0]] - origin)
                    .dot((mesh.vertices[tri[1]] - origin).cross(mesh.vertices[tri[2]] - origin));
    }
    if (volume < 0)
      for (std::size_t t : queue) flip[t] = 1 - flip[t];
  }
  for (std::size_t t = 0; t < n; ++t)
    if (flip[t] == 1) std::swap(mesh.triangles[first + t][1], mesh.triangles[first + t][2]);
}

}  // namespace

// ---- polygons and prisms -------------------------------------------------------------------

void addPolygon(Mesh& mesh, std::vector<Vec3> outer, std::vector<std::vector<Vec3>> holes) {
  dropRepeats(outer);
  if (outer.size() < 3) return;
  Vec3 normal = Vec3::Zero();  // Newell's method
  for (std::size_t i = 0; i < outer.size(); ++i) {
    const Vec3& p = outer[i];
    const Vec3& q = outer[(i + 1) % outer.size()];
    normal += Vec3((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()),
                   (p.x() - q.x()) * (p.y() + q.y()));
  }
  if (normal.norm() < 1e-14) return;  // zero area
  normal.normalize();
  for (auto& h : holes) dropRepeats(h);
  std::erase_if(holes, [](const std::vector<Vec3>& h) { return h.size() < 3; });

  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  if (holes.empty() && outer.size() == 3) {
    mesh.vertices.insert(mesh.vertices.end(), outer.begin(), outer.end());
    mesh.triangles.push_back({first, first + 1, first + 2});
    return;
  }
  const Vec3 u = normal.unitOrthogonal();
  const Vec3 v = normal.cross(u);
  auto project = [&](const std::vector<Vec3>& loop) {
    Polygon2 out;
    out.reserve(loop.size());
    for (const Vec3& p : loop) out.emplace_back(p.dot(u), p.dot(v));
    return out;
  };
  const Polygon2 outer2 = project(outer);
  mesh.vertices.insert(mesh.vertices.end(), outer.begin(), outer.end());
  if (holes.empty()) {
    // Convex outlines (most faces) are fanned; the rest go through the constrained Delaunay
    // triangulation.
    bool convex = true;
    const std::size_t n = outer2.size();
    const double scale = extent(outer2);
    for (std::size_t i = 0; i < n && convex; ++i) {
      const Vec2 a = outer2[(i + 1) % n] - outer2[i], b = outer2[(i + 2) % n] - outer2[(i + 1) % n];
      convex = a.x() * b.y() - a.y() * b.x() > -1e-12 * scale * scale;
    }
    if (convex) {
      for (std::uint32_t i = 1; i + 1 < n; ++i)
        mesh.triangles.push_back({first, first + i, first + i + 1});
      return;
    }
  }
  std::vector<Polygon2> holes2;
  for (const auto& h : holes) {
    holes2.push_back(project(h));
    mesh.vertices.insert(mesh.vertices.end(), h.begin(), h.end());
  }
  for (const auto& t : triangulate(outer2, holes2))
    mesh.triangles.push_back({first + t[0], first + t[1], first + t[2]});
}

Mesh extrudeProfile(const Profile& profile, const Vec3& sweep) {
  Mesh mesh;
  Polygon2 outer = profile.outer;
  if (signedArea(outer) < 0) std::reverse(outer.begin(), outer.end());
  std::vector<Polygon2> holes = profile.holes;
  for (auto& h : holes)
    if (signedArea(h) > 0) std::reverse(h.begin(), h.end());
  const bool flip = sweep.z() < 0;  // the caps' and sides' winding assumes a sweep towards +z

  std::vector<const Polygon2*> rings{&outer};
  for (const auto& h : holes) rings.push_back(&h);
  std::uint32_t count = 0;
  for (const Polygon2* r : rings) count += static_cast<std::uint32_t>(r->size());
  for (const Polygon2* r : rings)
    for (const Vec2& p : *r) mesh.vertices.emplace_back(p.x(), p.y(), 0);
  for (std::uint32_t i = 0; i < count; ++i) mesh.vertices.push_back(mesh.vertices[i] + sweep);
  auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (flip) std::swap(b, c);
    mesh.triangles.push_back({a, b, c});
  };
  for (const auto& t : triangulate(outer, holes)) {
    add(t[0] + count, t[1] + count, t[2] + count);  // top
    add(t[0], t[2], t[1]);                          // bottom, facing down
  }
  std::uint32_t start = 0;
  for (const Polygon2* r : rings) {
    const auto n = static_cast<std::uint32_t>(r->size());
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t a = start + i, b = start + (i + 1) % n;
      add(a, b, b + count);
      add(a, b + count, a + count);
    }
    start += n;
  }
  return mesh;
}

// ---- representations ------------------------------------------------------------------------

std::vector<step::Instance> Geometry::bodyRepresentations(const step::Instance& shape) const {
  static const char* kSolidTypes[] = {
      "SweptSolid",           "Brep", "SurfaceModel", "Tessellation",
      "MappedRepresentation", "CSG",  "Clipping",     "AdvancedSweptSolid"};
  std::vector<step::Instance> bodies, unnamed;
  shape.expectAtLeast(3);
  for (const step::Instance& rep : shape.refs(2)) {
    if (!rep.is("IFCSHAPEREPRESENTATION")) continue;
    rep.expectAtLeast(4);
    const std::string id = rep.string(1);
    if (iequals(id, "Body")) {
      bodies.push_back(rep);
    } else if (id.empty()) {
      const std::string type = rep.string(2);
      for (const char* t : kSolidTypes)
        if (iequals(type, t)) unnamed.push_back(rep);
    }
  }
  return bodies.empty() ? unnamed : bodies;
}

bool Geometry::hasBody(const step::Instance& productShape) const {
  return !bodyRepresentations(productShape).empty();
}

Mesh Geometry::body(const step::Instance& productShape) {
  Mesh mesh;
  for (const step::Instance& rep : bodyRepresentations(productShape)) representation(rep, mesh);
  return mesh;
}

std::vector<Mesh> Geometry::bodyParts(const step::Instance& productShape) {
  std::vector<Mesh> parts;
  for (const step::Instance& rep : bodyRepresentations(productShape))
    representationParts(rep, Transform::Identity(), parts);
  return parts;
}

void Geometry::representationParts(const step::Instance& rep, const Transform& transform,
                                   std::vector<Mesh>& out) {
  for (const step::Instance& it : rep.refs(3)) {
    if (it.is("IFCMAPPEDITEM")) {
      it.expectAtLeast(2);
      const step::Instance map = it.ref(0);
      map.expectAtLeast(2);
      representationParts(map.ref(1),
                          transform * m_placements.transformationOperator(it.ref(1)) *
                              m_placements.axisPlacement(map.ref(0)),
                          out);
      continue;
    }
    const Mesh& mesh = item(it);
    if (mesh.empty()) continue;
    out.emplace_back();
    out.back().append(mesh, transform);
  }
}

void Geometry::representation(const step::Instance& rep, Mesh& out) {
  for (const step::Instance& it : rep.refs(3)) out.append(item(it));
}

void Geometry::unsupported(const step::Instance& item, const std::string& reason) {
  if (m_reported[item.id()]) return;
  m_reported[item.id()] = true;
  m_unsupported.push_back({item.id(), item.type(), reason});
}

const Mesh& Geometry::item(const step::Instance& item) {
  if (auto it = m_items.find(item.id()); it != m_items.end()) return it->second;
  Mesh mesh = computeItem(item);
  return m_items.emplace(item.id(), std::move(mesh)).first->second;
}

Mesh Geometry::computeItem(const step::Instance& item) {
  const std::string& type = item.type();
  if (type == "IFCEXTRUDEDAREASOLID") return extrusion(item);
  if (type == "IFCFACETEDBREP" || type == "IFCFACETEDBREPWITHVOIDS") {
    Mesh mesh;
    faces(item.ref(0).refs(0), mesh);
    orientShellOutward(mesh, 0);
    if (type == "IFCFACETEDBREPWITHVOIDS")
      for (const step::Instance& shell : item.refs(1)) faces(shell.refs(0), mesh);
    return mesh;
  }
  if (type == "IFCSHELLBASEDSURFACEMODEL" || type == "IFCFACEBASEDSURFACEMODEL") {
    Mesh mesh;
    for (const step::Instance& shell : item.refs(0)) {
      const std::size_t first = mesh.triangles.size();
      faces(shell.refs(0), mesh);
      orientShellOutward(mesh, first);
    }
    return mesh;
  }
  if (type == "IFCTRIANGULATEDFACESET") return triangulatedFaceSet(item);
  if (type == "IFCPOLYGONALFACESET") return polygonalFaceSet(item);
  if (type == "IFCBOOLEANRESULT" || type == "IFCBOOLEANCLIPPINGRESULT") return boolean(item);
  if (type == "IFCBLOCK") return block(item);
  if (type == "IFCCSGSOLID") return this->item(item.ref(0));
  if (type == "IFCMAPPEDITEM") {
    item.expectAtLeast(2);
    const step::Instance map = item.ref(0);
    map.expectAtLeast(2);
    const Transform transform =
        m_placements.transformationOperator(item.ref(1)) * m_placements.axisPlacement(map.ref(0));
    Mesh local;
    representation(map.ref(1), local);
    Mesh mesh;
    mesh.append(local, transform);
    return mesh;
  }
  unsupported(item, "representation item type");
  return {};
}

Mesh Geometry::extrusion(const step::Instance& solid) {
  solid.expectAtLeast(4);
  const auto profile = this->profile(solid.ref(0));
  if (!profile) {
    unsupported(solid, "its profile is not supported");
    return {};
  }
  const Vec3 direction = m_placements.direction(solid.ref(2));
  const double depth = solid.number(3);
  if (!(depth > 0)) solid.fail("the extrusion depth must be positive");
  const Transform position =
      solid.isUnset(1) ? Transform::Identity() : m_placements.axisPlacement(solid.ref(1));
  Mesh mesh;
  mesh.append(extrudeProfile(*profile, direction * depth), position);
  return mesh;
}

void Geometry::faces(const std::vector<step::Instance>& faceList, Mesh& out) {
  for (const step::Instance& face : faceList) {
    if (!face.is("IFCFACE") && !face.is("IFCFACESURFACE")) {
      unsupported(face, "face type");
      continue;
    }
    std::vector<Vec3> outer;
    std::vector<std::vector<Vec3>> holes;
    bool haveOuter = false;
    for (const step::Instance& bound : face.refs(0)) {
      bound.expectAtLeast(2);
      const step::Instance loop = bound.ref(0);
      if (!loop.is("IFCPOLYLOOP")) {
        unsupported(loop, "face bound loop type");
        continue;
      }
      std::vector<Vec3> points;
      for (const step::Instance& p : loop.refs(0)) points.push_back(m_placements.point(p));
      if (bound.enumeration(1) == "F") std::reverse(points.begin(), points.end());
      if (!haveOuter && (bound.is("IFCFACEOUTERBOUND") || outer.empty())) {
        if (!outer.empty()) holes.push_back(std::move(outer));
        outer = std::move(points);
        haveOuter = bound.is("IFCFACEOUTERBOUND");
      } else {
        holes.push_back(std::move(points));
      }
    }
    addPolygon(out, std::move(outer), std::move(holes));
  }
}

namespace {
std::vector<Vec3> pointList(const step::Instance& list) {
  std::vector<Vec3> out;
  const step::Value& coords = list.at(0);
  if (coords.kind != step::Value::Kind::List) list.fail("expected a list of coordinates");
  out.reserve(coords.items.size());
  for (const step::Value& c : coords.items) {
    if (c.kind != step::Value::Kind::List || c.items.size() < 2 || c.items.size() > 3)
      list.fail("each coordinate needs 2 or 3 numbers");
    Vec3 p = Vec3::Zero();
    for (std::size_t k = 0; k < c.items.size(); ++k) {
      const auto x = step::numberOf(c.items[k]);
      if (!x) list.fail("coordinates must be numbers");
      p[static_cast<int>(k)] = *x;
    }
    out.push_back(p);
  }
  return out;
}

std::vector<std::size_t> indexList(const step::Instance& owner, const step::Value& list) {
  std::vector<std::size_t> out;
  if (list.kind != step::Value::Kind::List) owner.fail("expected a list of indices");
  for (const step::Value& v : list.items) {
    const auto x = step::numberOf(v);
    if (!x || *x < 1) owner.fail("indices must be positive integers");
    out.push_back(static_cast<std::size_t>(*x) - 1);
  }
  return out;
}
}  // namespace

Mesh Geometry::triangulatedFaceSet(const step::Instance& set) {
  set.expectAtLeast(4);
  const std::vector<Vec3> points = pointList(set.ref(0));
  std::vector<std::size_t> remap;
  if (!set.isUnset(4)) remap = indexList(set, set.at(4));
  Mesh mesh;
  mesh.vertices = points;
  const step::Value& triangles = set.at(3);
  if (triangles.kind != step::Value::Kind::List) set.fail("CoordIndex must be a list");
  for (const step::Value& t : triangles.items) {
    auto idx = indexList(set, t);
    if (idx.size() != 3) set.fail("a triangle needs 3 indices");
    std::array<std::uint32_t, 3> tri{};
    for (std::size_t k = 0; k < 3; ++k) {
      std::size_t i = idx[k];
      if (!remap.empty()) {
        if (i >= remap.size()) set.fail("index outside PnIndex");
        i = remap[i];
      }
      if (i >= points.size())
        set.fail("index " + std::to_string(i + 1) + " outside the point list");
      tri[k] = static_cast<std::uint32_t>(i);
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

Mesh Geometry::polygonalFaceSet(const step::Instance& set) {
  set.expectAtLeast(3);
  const std::vector<Vec3> points = pointList(set.ref(0));
  std::vector<std::size_t> remap;
  if (!set.isUnset(3)) remap = indexList(set, set.at(3));
  auto loop = [&](const step::Instance& face, const step::Value& indices) {
    std::vector<Vec3> out;
    for (std::size_t i : indexList(face, indices)) {
      if (!remap.empty()) {
        if (i >= remap.size()) face.fail("index outside PnIndex");
        i = remap[i];
      }
      if (i >= points.size())
        face.fail("index " + std::to_string(i + 1) + " outside the point list");
      out.push_back(points[i]);
    }
    return out;
  };
  Mesh mesh;
  for (const step::Instance& face : set.refs(2)) {
    std::vector<std::vector<Vec3>> holes;
    if (face.is("IFCINDEXEDPOLYGONALFACEWITHVOIDS")) {
      const step::Value& inner = face.at(1);
      if (inner.kind != step::Value::Kind::List) face.fail("InnerCoordIndices must be a list");
      for (const step::Value& h : inner.items) holes.push_back(loop(face, h));
    }
    addPolygon(mesh, loop(face, face.at(0)), std::move(holes));
  }
  return mesh;
}

Mesh Geometry::block(const step::Instance& block) {
  block.expectAtLeast(4);
  const Profile rect{
      {{0, 0}, {block.number(1), 0}, {block.number(1), block.number(2)}, {0, block.number(2)}}, {}};
  Mesh mesh;
  mesh.append(extrudeProfile(rect, Vec3(0, 0, block.number(3))),
              m_placements.axisPlacement(block.ref(0)));
  return mesh;
}

Mesh Geometry::boolean(const step::Instance& result) {
  result.expectAtLeast(3);
  const std::string op = result.enumeration(0);
  Mesh first = item(result.ref(1));
  const step::Instance second = result.ref(2);
  auto problem = [&](BooleanOutcome outcome) {
    if (outcome == BooleanOutcome::Done) return;
    m_booleanProblems.push_back("#" + std::to_string(result.id()) + " " + result.type() + ": " +
                                (outcome == BooleanOutcome::NotClosed
                                     ? "an operand is not a closed solid"
                                     : "CGAL could not compute it") +
                                "; the first operand is kept unclipped");
  };
  if (op == "UNION") {
    first.append(item(second));
    return first;
  }
  if (op != "DIFFERENCE") {
    unsupported(result, "boolean operator " + op);
    return first;
  }
  if (first.empty()) return first;
  if (second.is("IFCHALFSPACESOLID") || second.is("IFCBOXEDHALFSPACE") ||
      second.is("IFCPOLYGONALBOUNDEDHALFSPACE")) {
    second.expectAtLeast(2);
    const step::Instance surface = second.ref(0);
    if (!surface.is("IFCPLANE")) {
      unsupported(second, "half space on a " + surface.type());
      return first;
    }
    const Transform plane = m_placements.axisPlacement(surface.ref(0));
    const Vec3 point = plane.translation();
    const Vec3 normal = plane.linear().col(2).normalized();
    // AgreementFlag TRUE: the plane's normal points away from the half space's material.
    const bool agreement = second.enumeration(1) == "T";
    if (!second.is("IFCPOLYGONALBOUNDEDHALFSPACE")) {
      problem(clipByPlane(first, point, agreement ? Vec3(-normal) : normal));
      return first;
    }
    second.expectAtLeast(4);
    const Transform frame = m_placements.axisPlacement(second.ref(2));
    std::vector<Vec2> boundary;
    if (!curve(second.ref(3), boundary)) {
      unsupported(second, "its polygonal boundary is not supported");
      return first;
    }
    dropRepeats(boundary);
    if (boundary.size() < 3) second.fail("the polygonal boundary has fewer than 3 points");
    // A prism through the whole first operand along the frame's z, cut to the half space.
    const Transform inverse = frame.inverse();
    double zMin = INFINITY, zMax = -INFINITY;
    for (const Vec3& v : first.vertices) {
      const double z = (inverse * v).z();
      zMin = std::min(zMin, z);
      zMax = std::max(zMax, z);
    }
    const double margin = 1.0 + (zMax - zMin);
    Mesh prism;
    Transform lift = frame;
    lift.translate(Vec3(0, 0, zMin - margin));
    prism.append(extrudeProfile(Profile{boundary, {}}, Vec3(0, 0, zMax - zMin + 2 * margin)), lift);
    const BooleanOutcome cut = clipByPlane(prism, point, agreement ? normal : Vec3(-normal));
    if (cut != BooleanOutcome::Done) {
      problem(cut);
      return first;
    }
    if (!prism.empty()) problem(subtract(first, prism));
    return first;
  }
  problem(subtract(first, item(second)));
  return first;
}

// ---- profiles and curves ----------------------------------------------------------------------

std::optional<Profile> Geometry::profile(const step::Instance& def) {
  const std::string& type = def.type();
  auto position = [&](std::size_t index) {
    return def.isUnset(index) ? Transform::Identity() : m_placements.axisPlacement(def.ref(index));
  };
  auto place = [](const Transform& t, Polygon2 polygon) {
    for (Vec2& p : polygon) {
      const Vec3 q = t * Vec3(p.x(), p.y(), 0);
      p = Vec2(q.x(), q.y());
    }
    return polygon;
  };
  auto rectangle = [](double x, double y) {
    return Polygon2{{-x / 2, -y / 2}, {x / 2, -y / 2}, {x / 2, y / 2}, {-x / 2, y / 2}};
  };
  auto circle = [](double r) {
    auto points = arcPoints(Transform::Identity(), r, r, 0, 2 * std::numbers::pi);
    points.pop_back();
    return points;
  };
  Profile out;
  if (type == "IFCRECTANGLEPROFILEDEF" || type == "IFCRECTANGLEHOLLOWPROFILEDEF") {
    def.expectAtLeast(5);
    const double x = def.number(3), y = def.number(4);
    if (!(x > 0) || !(y > 0)) def.fail("the rectangle's dimensions must be positive");
    const Transform t = position(2);
    out.outer = place(t, rectangle(x, y));
    if (type == "IFCRECTANGLEHOLLOWPROFILEDEF") {
      const double w = def.number(5);
      if (2 * w < std::min(x, y)) out.holes.push_back(place(t, rectangle(x - 2 * w, y - 2 * w)));
    }
    return out;
  }
  if (type == "IFCCIRCLEPROFILEDEF" || type == "IFCCIRCLEHOLLOWPROFILEDEF") {
    def.expectAtLeast(4);
    const double r = def.number(3);
    if (!(r > 0)) def.fail("the radius must be positive");
    const Transform t = position(2);
    out.outer = place(t, circle(r));
    if (type == "IFCCIRCLEHOLLOWPROFILEDEF") {
      const double w = def.number(4);
      if (w < r) out.holes.push_back(place(t, circle(r - w)));
    }
    return out;
  }
  if (type == "IFCARBITRARYCLOSEDPROFILEDEF" || type == "IFCARBITRARYPROFILEDEFWITHVOIDS") {
    def.expectAtLeast(3);
    if (!curve(def.ref(2), out.outer)) return std::nullopt;
    dropRepeats(out.outer);
    if (out.outer.size() < 3) def.fail("the outer curve has fewer than 3 distinct points");
    if (type == "IFCARBITRARYPROFILEDEFWITHVOIDS") {
      for (const step::Instance& inner : def.refs(3)) {
        Polygon2 hole;
        if (!curve(inner, hole)) return std::nullopt;
        dropRepeats(hole);
        if (hole.size() >= 3) out.holes.push_back(std::move(hole));
      }
    }
    return out;
  }
  unsupported(def, "profile type");
  return std::nullopt;
}

bool Geometry::curve(const step::Instance& curve, std::vector<Vec2>& out) {
  const std::string& type = curve.type();
  if (type == "IFCPOLYLINE") {
    for (const step::Instance& p : curve.refs(0)) {
      const Vec3 q = m_placements.point(p);
      out.emplace_back(q.x(), q.y());
    }
    return true;
  }
  if (type == "IFCCOMPOSITECURVE") {
    curve.expectAtLeast(1);
    for (const step::Instance& segment : curve.refs(0)) {
      segment.expectAtLeast(3);
      std::vector<Vec2> piece;
      if (!this->curve(segment.ref(2), piece)) return false;
      if (segment.enumeration(1) == "F") std::reverse(piece.begin(), piece.end());
      appendCurve(out, piece);
    }
    return true;
  }
  if (type == "IFCTRIMMEDCURVE") return trimmedCurve(curve, out);
  if (type == "IFCINDEXEDPOLYCURVE") return indexedPolyCurve(curve, out);
  if (type == "IFCCIRCLE") {
    curve.expectAtLeast(2);
    const double r = curve.number(1);
    auto points =
        arcPoints(m_placements.axisPlacement(curve.ref(0)), r, r, 0, 2 * std::numbers::pi);
    points.pop_back();
    appendCurve(out, points);
    return true;
  }
  unsupported(curve, "curve type");
  return false;
}

bool Geometry::trimmedCurve(const step::Instance& curve, std::vector<Vec2>& out) {
  curve.expectAtLeast(5);
  const step::Instance basis = curve.ref(0);
  const bool sense = curve.enumeration(3) != "F";
  const bool preferParameter = curve.enumeration(4) == "PARAMETER";
  struct Trim {
    std::optional<Vec2> point;
    std::optional<double> parameter;
  };
  auto trim = [&](std::size_t index) {
    Trim t;
    const step::Value& select = curve.at(index);
    if (select.kind != step::Value::Kind::List) curve.fail("a trimming select must be a list");
    for (const step::Value& v : select.items) {
      if (v.kind == step::Value::Kind::Reference) {
        const Vec3 p = m_placements.point(step::Instance(m_file, v.reference));
        t.point = Vec2(p.x(), p.y());
      } else if (auto x = step::numberOf(v)) {
        t.parameter = *x;
      }
    }
    if (!t.point && !t.parameter)
      curve.fail("a trimming select gives neither a point nor a parameter");
    return t;
  };
  const Trim t1 = trim(1), t2 = trim(2);
  std::vector<Vec2> piece;
  if (basis.is("IFCLINE")) {
    basis.expectAtLeast(2);
    const Vec3 origin = m_placements.point(basis.ref(0));
    const step::Instance vector = basis.ref(1);
    const Vec3 dir = m_placements.direction(vector.ref(0)) * vector.number(1);
    auto at = [&](const Trim& t) {
      if (t.point && !(preferParameter && t.parameter)) return *t.point;
      const Vec3 p = origin + dir * *t.parameter;
      return Vec2(p.x(), p.y());
    };
    piece = {at(t1), at(t2)};
  } else if (basis.is("IFCCIRCLE") || basis.is("IFCELLIPSE")) {
    const bool ellipse = basis.is("IFCELLIPSE");
    basis.expectAtLeast(ellipse ? 3 : 2);
    const Transform frame = m_placements.axisPlacement(basis.ref(0));
    const double rx = basis.number(1), ry = ellipse ? basis.number(2) : rx;
    const Transform inverse = frame.inverse();
    auto angle = [&](const Trim& t) {
      if (t.parameter && (preferParameter || !t.point))
        return *t.parameter * m_units.radiansPerAngle;
      const Vec3 local = inverse * Vec3(t.point->x(), t.point->y(), 0);
      return std::atan2(local.y() / ry, local.x() / rx);
    };
    const double a1 = angle(t1), a2 = angle(t2);
    double sweep = sense ? a2 - a1 : a1 - a2;
    while (sweep <= 1e-12) sweep += 2 * std::numbers::pi;
    while (sweep > 2 * std::numbers::pi + 1e-12) sweep -= 2 * std::numbers::pi;
    piece = arcPoints(frame, rx, ry, a1, sense ? sweep : -sweep);
    // Exact end points where the file gives them, so consecutive segments join.
    if (t1.point) piece.front() = *t1.point;
    if (t2.point) piece.back() = *t2.point;
  } else {
    unsupported(basis, "trimmed basis curve type");
    return false;
  }
  appendCurve(out, piece);
  return true;
}

bool Geometry::indexedPolyCurve(const step::Instance& curve, std::vector<Vec2>& out) {
  curve.expectAtLeast(1);
  std::vector<Vec2> points;
  for (const Vec3& p : pointList(curve.ref(0))) points.emplace_back(p.x(), p.y());
  auto point = [&](std::size_t i) {
    if (i >= points.size())
      curve.fail("index " + std::to_string(i + 1) + " outside the point list");
    return points[i];
  };
  if (curve.isUnset(1)) {
    appendCurve(out, points);
    return true;
  }
  const step::Value& segments = curve.at(1);
  if (segments.kind != step::Value::Kind::List) curve.fail("Segments must be a list");
  for (const step::Value& s : segments.items) {
    if (s.kind != step::Value::Kind::Typed)
      curve.fail("a segment must be IFCLINEINDEX or IFCARCINDEX");
    const auto idx = indexList(curve, s.items[0]);
    if (s.text == "IFCLINEINDEX") {
      std::vector<Vec2> piece;
      for (std::size_t i : idx) piece.push_back(point(i));
      appendCurve(out, piece);
    } else if (s.text == "IFCARCINDEX") {
      if (idx.size() != 3) curve.fail("an IFCARCINDEX needs 3 indices");
      appendCurve(out, threePointArc(point(idx[0]), point(idx[1]), point(idx[2])));
    } else {
      curve.fail("unknown segment type " + s.text);
    }
  }
  return true;
}

}  // namespace luxplan::io::ifc
