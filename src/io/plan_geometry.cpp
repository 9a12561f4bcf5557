// SPDX-License-Identifier: MIT
#include "plan_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>

#include "luxplan/core/error.h"

namespace luxplan::io::plan {
namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string metres(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", x);
  return text;
}

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// One straight wall of a room: edge k of its counter-clockwise polygon.
struct Edge {
  Vec2 a, b;
  Vec2 dir;     // unit, from a to b
  Vec2 inward;  // unit, towards the room (left of dir)
  double length = 0;
};

Edge edgeOf(const PlanRoom& room, std::size_t k) {
  Edge e;
  e.a = room.polygon[k];
  e.b = room.polygon[(k + 1) % room.polygon.size()];
  e.length = (e.b - e.a).norm();
  e.dir = (e.b - e.a) / e.length;
  e.inward = Vec2(-e.dir.y(), e.dir.x());
  return e;
}

// The point at distance u along edge k. The ends return the polygon's vertices exactly, and
// every caller computes a given u the same way, so coincident points are bitwise equal and the
// welded mesh is closed.
Vec2 edgePoint(const PlanRoom& room, std::size_t k, double u) {
  const Vec2& a = room.polygon[k];
  const Vec2& b = room.polygon[(k + 1) % room.polygon.size()];
  const double length = (b - a).norm();
  if (u <= 0) return a;
  if (u >= length) return b;
  return a + (b - a) * (u / length);
}

Vec3 lift(const Vec2& p, double z) { return Vec3(p.x(), p.y(), z); }

/// Faces with vertices welded by exact position: a storey's floors, walls, ceilings, reveals and
/// glazing form connected meshes.
class ShellWriter {
 public:
  explicit ShellWriter(Scene& scene) : m_scene(scene) {}

  std::uint32_t vertex(const Vec3& p) {
    auto [it, inserted] = m_index.try_emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, 0u);
    if (inserted) it->second = m_scene.addVertex(p);
    return it->second;
  }

  /// A planar quad as two triangles wound so that the normal points along `facing`.
  void quad(const std::array<Vec3, 4>& corners, const Vec3& facing, std::uint32_t material,
            SurfaceRole role, std::int32_t room, std::uint32_t element) {
    std::array<std::uint32_t, 4> v{};
    for (int i = 0; i < 4; ++i) v[i] = vertex(corners[i]);
    addQuad(m_scene, v, facing, material, role, room, element);
  }

  static void addQuad(Scene& scene, std::array<std::uint32_t, 4> v, const Vec3& facing,
                      std::uint32_t material, SurfaceRole role, std::int32_t room,
                      std::uint32_t element) {
    const auto& p = scene.vertices();
    const Vec3 areaVector =
        (p[v[1]] - p[v[0]]).cross(p[v[2]] - p[v[0]]) + (p[v[2]] - p[v[0]]).cross(p[v[3]] - p[v[0]]);
    if (areaVector.dot(facing) < 0) std::swap(v[1], v[3]);
    scene.addTriangle({v[0], v[1], v[2]}, material, role, room, element);
    scene.addTriangle({v[0], v[2], v[3]}, material, role, room, element);
  }

  Scene& scene() { return m_scene; }

 private:
  Scene& m_scene;
  std::map<std::array<double, 3>, std::uint32_t> m_index;
};

/// An opening's rectangle in one wall's (u along the edge, v up from the floor) frame, m.
struct Cut {
  double u1 = 0, u2 = 0, v1 = 0, v2 = 0;
  const PlanOpening* opening = nullptr;
  bool touchesFloor() const { return v1 <= 0; }
  bool touchesCeiling(double height) const { return v2 >= height; }
};

/// Where an opening sits: its host wall in the first room, and for a door between rooms the
/// facing wall of the second.
struct Placement {
  std::size_t edgeA = 0;
  double u1 = 0, u2 = 0;  // along edge A
  std::optional<std::size_t> edgeB;
  double uB1 = 0, uB2 = 0;  // the points u1 and u2 of A, projected onto edge B
  double depth = 0;         // reveal depth, m (the gap between the walls for a door)
  double v1 = 0, v2 = 0;    // bottom and top above the floor, m
};

class StoreyBuilder {
 public:
  StoreyBuilder(const PlanStorey& storey, const GeometrySettings& settings, Scene& scene)
      : m_storey(storey), m_settings(settings), m_writer(scene) {
    for (const PlanRoom& room : storey.rooms) m_cuts.emplace_back(room.polygon.size());
  }

  void build() {
    std::vector<Placement> placements;
    for (const PlanOpening& opening : m_storey.openings) {
      placements.push_back(place(opening));
      registerCuts(opening, placements.back());
    }
    for (std::size_t r = 0; r < m_storey.rooms.size(); ++r) buildRoom(r);
    for (std::size_t i = 0; i < m_storey.openings.size(); ++i)
      buildReveals(m_storey.openings[i], placements[i]);
  }

 private:
  const PlanStorey& m_storey;
  const GeometrySettings& m_settings;
  ShellWriter m_writer;
  std::vector<std::vector<std::vector<Cut>>> m_cuts;  // [room][edge]

  [[noreturn]] void fail(const PlanOpening& opening, const std::string& message) const {
    throw Error(m_settings.file, opening.pointer, message);
  }

  std::string wallName(std::size_t room, std::size_t edge) const {
    const PlanRoom& r = m_storey.rooms[room];
    return "wall " + std::to_string(r.inputEdge[edge]) + " of room \"" + r.name + "\"";
  }

  // The bottom and top of the opening, snapped to the floor and to the ceiling of `room` when
  // within kLengthEpsilon.
  void verticalExtent(const PlanOpening& opening, std::size_t room, Placement& p) const {
    const PlanRoom& r = m_storey.rooms[room];
    p.v1 = opening.sill <= kLengthEpsilon ? 0.0 : opening.sill;
    p.v2 = opening.sill + opening.height;
    if (std::abs(p.v2 - r.height) <= kLengthEpsilon) p.v2 = r.height;
    if (p.v2 > r.height)
      fail(opening, "the opening's top (" + metres(p.v2) +
                        " m above the floor) is above the ceiling of room \"" + r.name + "\" (" +
                        metres(r.height) + " m)");
  }

  void checkFits(const PlanOpening& opening, std::size_t room, std::size_t edge, double u1,
                 double u2) const {
    const double length = edgeOf(m_storey.rooms[room], edge).length;
    if (u1 < kMinimumPier - kLengthEpsilon || u2 > length - kMinimumPier + kLengthEpsilon)
      fail(opening, "the opening does not lie within its wall: it spans " + metres(u1) + " to " +
                        metres(u2) + " m along " + wallName(room, edge) + ", which is " +
                        metres(length) + " m long (keep at least " + metres(kMinimumPier) +
                        " m of wall at each end)");
  }

  // Windows and doors to the outside must not have another room right behind them.
  void checkExterior(const PlanOpening& opening, std::size_t room, const Placement& p) const {
    const PlanRoom& r = m_storey.rooms[room];
    const Edge e = edgeOf(r, p.edgeA);
    const Vec2 middle = edgePoint(r, p.edgeA, 0.5 * (p.u1 + p.u2));
    for (std::size_t other = 0; other < m_storey.rooms.size(); ++other) {
      if (other == room) continue;
      for (int step = 1; step <= 10; ++step) {
        const Vec2 probe = middle - e.inward * (p.depth * step / 10.0);
        if (contains(m_storey.rooms[other].polygon, probe))
          fail(opening, "the opening is not in an exterior wall: room \"" +
                            m_storey.rooms[other].name + "\" lies behind " +
                            wallName(room, p.edgeA) + " (use a door or doorway naming both rooms)");
      }
    }
  }

  Placement place(const PlanOpening& opening) const {
    return opening.rooms.size() == 2 ? placeBetweenRooms(opening) : placeInExteriorWall(opening);
  }

  Placement placeInExteriorWall(const PlanOpening& opening) const {
    const std::size_t room = opening.rooms[0];
    const PlanRoom& r = m_storey.rooms[room];
    Placement p;
    p.depth = opening.thickness.value_or(m_settings.exteriorWallThickness);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < r.polygon.size(); ++k) {
      const Edge e = edgeOf(r, k);
      const double d = segmentDistance(opening.at, e.a, e.b);
      if (d < best) {
        best = d;
        p.edgeA = k;
      }
    }
    if (best > p.depth + kSnapTolerance)
      fail(opening, "\"at\" is " + metres(best) + " m from the nearest wall of room \"" + r.name +
                        "\"; it must lie on the wall or within its thickness (" + metres(p.depth) +
                        " m)");
    const Edge e = edgeOf(r, p.edgeA);
    const double s = (opening.at - e.a).dot(e.dir);
    p.u1 = s - 0.5 * opening.width;
    p.u2 = s + 0.5 * opening.width;
    checkFits(opening, room, p.edgeA, p.u1, p.u2);
    verticalExtent(opening, room, p);
    checkExterior(opening, room, p);
    return p;
  }

  Placement placeBetweenRooms(const PlanOpening& opening) const {
    const std::size_t roomA = opening.rooms[0], roomB = opening.rooms[1];
    const PlanRoom& a = m_storey.rooms[roomA];
    const PlanRoom& b = m_storey.rooms[roomB];
    const double thickest = std::max(m_settings.wallThickness, m_settings.exteriorWallThickness);
    const double maxGap = opening.thickness.value_or(thickest) + kSnapTolerance;
    const double minGap = opening.thickness ? *opening.thickness - kSnapTolerance : kLengthEpsilon;
    const double sinTolerance = std::sin(kParallelTolerance);
    Placement p;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < a.polygon.size(); ++i) {
      const Edge ea = edgeOf(a, i);
      const double distA = segmentDistance(opening.at, ea.a, ea.b);
      if (distA > maxGap + kSnapTolerance) continue;
      for (std::size_t j = 0; j < b.polygon.size(); ++j) {
        const Edge eb = edgeOf(b, j);
        // Facing walls of two counter-clockwise rooms run in opposite directions.
        if (std::abs(cross2(ea.dir, eb.dir)) > sinTolerance || ea.dir.dot(eb.dir) >= 0) continue;
        const double gap = (ea.a - eb.a).dot(ea.inward);
        if (gap < minGap || gap > maxGap) continue;
        const double distB = segmentDistance(opening.at, eb.a, eb.b);
        if (distA > gap + kSnapTolerance || distB > gap + kSnapTolerance) continue;
        if (distA + distB < best) {
          best = distA + distB;
          p.edgeA = i;
          p.edgeB = j;
          p.depth = gap;
        }
      }
    }
    if (!p.edgeB) {
      auto nearest = [&](const PlanRoom& room) {
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < room.polygon.size(); ++k) {
          const Edge e = edgeOf(room, k);
          d = std::min(d, segmentDistance(opening.at, e.a, e.b));
        }
        return d;
      };
      fail(opening,
           "no wall of room \"" + a.name + "\" faces a wall of room \"" + b.name +
               "\" at \"at\" (nearest walls " + metres(nearest(a)) + " m and " +
               metres(nearest(b)) +
               " m away); the two walls must be parallel, face each other and be at most " +
               metres(maxGap) + " m apart, with \"at\" between them");
    }
    const Edge ea = edgeOf(a, p.edgeA);
    const Edge eb = edgeOf(b, *p.edgeB);
    const double s = (opening.at - ea.a).dot(ea.dir);
    p.u1 = s - 0.5 * opening.width;
    p.u2 = s + 0.5 * opening.width;
    checkFits(opening, roomA, p.edgeA, p.u1, p.u2);
    p.uB1 = (edgePoint(a, p.edgeA, p.u1) - eb.a).dot(eb.dir);
    p.uB2 = (edgePoint(a, p.edgeA, p.u2) - eb.a).dot(eb.dir);
    checkFits(opening, roomB, *p.edgeB, p.uB2, p.uB1);
    verticalExtent(opening, roomA, p);
    Placement inB = p;
    verticalExtent(opening, roomB, inB);
    p.v2 = std::min(p.v2, inB.v2);
    return p;
  }

  void addCut(const PlanOpening& opening, std::size_t room, std::size_t edge, Cut cut) {
    cut.opening = &opening;
    const double height = m_storey.rooms[room].height;
    if (cut.v2 >= height - kLengthEpsilon) cut.v2 = height;
    for (const Cut& other : m_cuts[room][edge]) {
      const bool alongOverlap =
          cut.u1 < other.u2 + kMinimumPier && other.u1 < cut.u2 + kMinimumPier;
      const bool upOverlap = cut.v1 < other.v2 + kMinimumPier && other.v1 < cut.v2 + kMinimumPier;
      if (alongOverlap && upOverlap)
        fail(opening, "the opening overlaps the opening at " + other.opening->pointer + " in " +
                          wallName(room, edge) + " (keep at least " + metres(kMinimumPier) +
                          " m of wall between openings)");
    }
    m_cuts[room][edge].push_back(cut);
  }

  void registerCuts(const PlanOpening& opening, const Placement& p) {
    addCut(opening, opening.rooms[0], p.edgeA, {p.u1, p.u2, p.v1, p.v2, nullptr});
    if (p.edgeB) addCut(opening, opening.rooms[1], *p.edgeB, {p.uB2, p.uB1, p.v1, p.v2, nullptr});
  }

  // The room's outline with the points where openings reach the floor (or the ceiling) inserted,
  // so the floor shares its edges with the walls and the thresholds.
  Polygon2 splitOutline(std::size_t room, bool ceiling) const {
    const PlanRoom& r = m_storey.rooms[room];
    Polygon2 ring;
    for (std::size_t k = 0; k < r.polygon.size(); ++k) {
      ring.push_back(r.polygon[k]);
      std::vector<double> splits;
      for (const Cut& c : m_cuts[room][k])
        if (ceiling ? c.touchesCeiling(r.height) : c.touchesFloor()) {
          splits.push_back(c.u1);
          splits.push_back(c.u2);
        }
      std::sort(splits.begin(), splits.end());
      for (double u : splits) ring.push_back(edgePoint(r, k, u));
    }
    return ring;
  }

  void buildRoom(std::size_t roomIndex) {
    const PlanRoom& r = m_storey.rooms[roomIndex];
    Scene& scene = m_writer.scene();
    const std::string prefix = m_storey.name + "/" + r.name + "/";
    const double ceilingZ = r.floorZ + r.height;

    const std::uint32_t floorElement = scene.addElement({prefix + "floor", "plan-floor"});
    const Polygon2 floorRing = splitOutline(roomIndex, false);
    for (const auto& t : triangulate(floorRing)) {
      // Counter-clockwise in plan: the normal is +z, into the room.
      std::array<std::uint32_t, 3> v{};
      for (int i = 0; i < 3; ++i) v[i] = m_writer.vertex(lift(floorRing[t[i]], r.floorZ));
      scene.addTriangle(v, r.materials.floor, SurfaceRole::Floor, r.sceneRoom, floorElement);
    }

    const std::uint32_t ceilingElement = scene.addElement({prefix + "ceiling", "plan-ceiling"});
    const Polygon2 ceilingRing = splitOutline(roomIndex, true);
    for (const auto& t : triangulate(ceilingRing)) {
      std::array<std::uint32_t, 3> v{};
      for (int i = 0; i < 3; ++i) v[i] = m_writer.vertex(lift(ceilingRing[t[i]], ceilingZ));
      scene.addTriangle({v[0], v[2], v[1]}, r.materials.ceiling, SurfaceRole::Ceiling, r.sceneRoom,
                        ceilingElement);
    }

    for (std::size_t k = 0; k < r.polygon.size(); ++k) buildWall(roomIndex, k, prefix);
  }

  void buildWall(std::size_t roomIndex, std::size_t k, const std::string& prefix) {
    const PlanRoom& r = m_storey.rooms[roomIndex];
    Scene& scene = m_writer.scene();
    const double length = edgeOf(r, k).length;
    const double height = r.height;
    const std::uint32_t element =
        scene.addElement({prefix + "wall/" + std::to_string(r.inputEdge[k]), "plan-wall"});

    std::vector<Cut> cuts = m_cuts[roomIndex][k];
    std::sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) { return x.u1 < y.u1; });
    // Full-height openings split the wall into pieces; the others are notches at the floor, at
    // the ceiling, or holes.
    std::vector<std::pair<double, double>> pieces;
    double start = 0;
    for (const Cut& c : cuts)
      if (c.touchesFloor() && c.touchesCeiling(height)) {
        pieces.emplace_back(start, c.u1);
        start = c.u2;
      }
    pieces.emplace_back(start, length);

    for (const auto& [a, b] : pieces) {
      Polygon2 outer{{a, 0.0}};
      std::vector<Polygon2> holes;
      for (const Cut& c : cuts) {
        if (c.u1 < a || c.u2 > b || (c.touchesFloor() && c.touchesCeiling(height))) continue;
        if (c.touchesFloor()) {
          outer.insert(outer.end(), {{c.u1, 0.0}, {c.u1, c.v2}, {c.u2, c.v2}, {c.u2, 0.0}});
        } else if (!c.touchesCeiling(height)) {
          holes.push_back({{c.u1, c.v1}, {c.u2, c.v1}, {c.u2, c.v2}, {c.u1, c.v2}});
        }
      }
      outer.emplace_back(b, 0.0);
      outer.emplace_back(b, height);
      for (auto it = cuts.rbegin(); it != cuts.rend(); ++it) {
        const Cut& c = *it;
        if (c.u1 < a || c.u2 > b || c.touchesFloor() || !c.touchesCeiling(height)) continue;
        outer.insert(outer.end(), {{c.u2, height}, {c.u2, c.v1}, {c.u1, c.v1}, {c.u1, height}});
      }
      outer.emplace_back(a, height);

      std::vector<Vec3> points;
      auto addRing = [&](const Polygon2& ring) {
        for (const Vec2& uv : ring)
          points.push_back(lift(edgePoint(r, k, uv.x()), r.floorZ + uv.y()));
      };
      addRing(outer);
      for (const Polygon2& hole : holes) addRing(hole);
      for (const auto& t : triangulate(outer, holes)) {
        // Counter-clockwise in (u, v) faces out of the room (u × z points outward), so reverse.
        scene.addTriangle({m_writer.vertex(points[t[0]]), m_writer.vertex(points[t[2]]),
                           m_writer.vertex(points[t[1]])},
                          r.materials.walls, SurfaceRole::Wall, r.sceneRoom, element);
      }
    }
  }

  void buildReveals(const PlanOpening& opening, const Placement& p) {
    Scene& scene = m_writer.scene();
    const PlanRoom& a = m_storey.rooms[opening.rooms[0]];
    const std::string id = m_storey.name + "/opening/" + std::to_string(opening.index);
    const bool window = opening.kind == OpeningKind::Window;
    const char* kind = window ? "plan-window" : "plan-door";
    const std::uint32_t element = scene.addElement({id, kind});
    const Edge ea = edgeOf(a, p.edgeA);
    const Vec2 pa1 = edgePoint(a, p.edgeA, p.u1), pa2 = edgePoint(a, p.edgeA, p.u2);
    Vec2 pb1, pb2;  // the far side of the reveal
    if (p.edgeB) {
      const PlanRoom& b = m_storey.rooms[opening.rooms[1]];
      pb1 = edgePoint(b, *p.edgeB, p.uB1);
      pb2 = edgePoint(b, *p.edgeB, p.uB2);
    } else {
      pb1 = pa1 - ea.inward * p.depth;
      pb2 = pa2 - ea.inward * p.depth;
    }
    const double z1 = a.floorZ + p.v1, z2 = a.floorZ + p.v2;
    const Vec3 along = lift(ea.dir, 0);
    const std::int32_t room = a.sceneRoom;
    const std::uint32_t walls = a.materials.walls;

    m_writer.quad({lift(pa1, z1), lift(pb1, z1), lift(pb1, z2), lift(pa1, z2)}, along, walls,
                  SurfaceRole::Wall, room, element);
    m_writer.quad({lift(pa2, z1), lift(pb2, z1), lift(pb2, z2), lift(pa2, z2)}, -along, walls,
                  SurfaceRole::Wall, room, element);
    const bool headAtCeiling = p.v2 >= a.height;
    m_writer.quad({lift(pa1, z2), lift(pa2, z2), lift(pb2, z2), lift(pb1, z2)}, Vec3(0, 0, -1),
                  headAtCeiling ? a.materials.ceiling : walls,
                  headAtCeiling ? SurfaceRole::Ceiling : SurfaceRole::Wall, room, element);
    const bool sillAtFloor = p.v1 <= 0;
    m_writer.quad({lift(pa1, z1), lift(pa2, z1), lift(pb2, z1), lift(pb1, z1)}, Vec3(0, 0, 1),
                  sillAtFloor ? a.materials.floor : walls,
                  sillAtFloor ? SurfaceRole::Floor : SurfaceRole::Wall, room, element);

    const Vec3 inward = lift(ea.inward, 0);
    if (window) {
      const std::uint32_t glazing = scene.addElement({id + "/glazing", "plan-window"});
      m_writer.quad({lift(pb1, z1), lift(pb2, z1), lift(pb2, z2), lift(pb1, z2)}, inward,
                    opening.leafMaterial, SurfaceRole::Glazing, room, glazing);
      return;
    }
    if (!opening.closedLeaf) return;
    const std::uint32_t leaf = scene.addElement({id + "/leaf", "plan-door"});
    if (!p.edgeB) {
      // A door to the outside closes the opening at the outer face, seen from inside only.
      m_writer.quad({lift(pb1, z1), lift(pb2, z1), lift(pb2, z2), lift(pb1, z2)}, inward,
                    opening.leafMaterial, SurfaceRole::Door, room, leaf);
      return;
    }
    // Between rooms the leaf stands in the middle of the reveal and is lit from both sides: its
    // own vertices (not welded to the walls), one pair of triangles per side.
    const Vec2 m1 = 0.5 * (pa1 + pb1), m2 = 0.5 * (pa2 + pb2);
    const std::array<std::uint32_t, 4> v{
        scene.addVertex(lift(m1, z1)), scene.addVertex(lift(m2, z1)), scene.addVertex(lift(m2, z2)),
        scene.addVertex(lift(m1, z2))};
    ShellWriter::addQuad(scene, v, inward, opening.leafMaterial, SurfaceRole::Door, room, leaf);
    ShellWriter::addQuad(scene, v, -inward, opening.leafMaterial, SurfaceRole::Door, room, leaf);
  }
};

// Segments cross at a point interior to both (touching and collinear overlap do not count).
bool crossProperly(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  constexpr double eps = 1e-12;
  const double d1 = cross2(q2 - q1, p1 - q1), d2 = cross2(q2 - q1, p2 - q1);
  const double d3 = cross2(p2 - p1, q1 - p1), d4 = cross2(p2 - p1, q2 - p1);
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) &&
         ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

bool strictlyInside(const Polygon2& polygon, const Vec2& p) {
  return contains(polygon, p) && distanceToBoundary(polygon, p) > 1e-9;
}

}  // namespace

void buildStorey(const PlanStorey& storey, const GeometrySettings& settings, Scene& scene) {
  StoreyBuilder(storey, settings, scene).build();
}

Polygon2 boxFootprint(const Vec2& center, const Vec3& size, double rotationDeg) {
  const double angle = rotationDeg * std::numbers::pi / 180.0;
  const Eigen::Rotation2Dd rotation(angle);
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  Polygon2 corners;
  for (const Vec2& local : {Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)})
    corners.push_back(center + rotation * local);
  return corners;
}

void addBox(Scene& scene, const Vec2& center, const Vec3& size, double rotationDeg, double baseZ,
            std::uint32_t material, std::int32_t room, std::uint32_t element) {
  const Polygon2 corners = boxFootprint(center, size, rotationDeg);
  std::array<std::uint32_t, 4> bottom{}, top{};
  for (int i = 0; i < 4; ++i) {
    bottom[i] = scene.addVertex(lift(corners[i], baseZ));
    top[i] = scene.addVertex(lift(corners[i], baseZ + size.z()));
  }
  ShellWriter::addQuad(scene, top, Vec3(0, 0, 1), material, SurfaceRole::Furniture, room, element);
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    const Vec2 outward = 0.5 * (corners[i] + corners[j]) - center;
    ShellWriter::addQuad(scene, {bottom[i], bottom[j], top[j], top[i]}, lift(outward, 0), material,
                         SurfaceRole::Furniture, room, element);
  }
}

bool interiorsOverlap(const Polygon2& a, const Polygon2& b) {
  Eigen::AlignedBox2d boxA, boxB;
  for (const Vec2& p : a) boxA.extend(p);
  for (const Vec2& p : b) boxB.extend(p);
  if (!boxA.intersects(boxB)) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (crossProperly(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  for (const Vec2& p : a)
    if (strictlyInside(b, p)) return true;
  for (const Vec2& p : b)
    if (strictlyInside(a, p)) return true;
  // Polygons sharing their outline (or nested ones touching it) pass the tests above; a
  // triangle centre of one inside the other settles it.
  for (const auto& [first, second] : {std::pair{&a, &b}, std::pair{&b, &a}})
    for (const auto& t : triangulate(*first)) {
      const Vec2 centre = ((*first)[t[0]] + (*first)[t[1]] + (*first)[t[2]]) / 3.0;
      if (strictlyInside(*second, centre)) return true;
    }
  return false;
}

}  // namespace luxplan::io::plan
