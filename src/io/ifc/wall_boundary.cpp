// SPDX-License-Identifier: MIT
#include "wall_boundary.h"

#include <algorithm>
#include <cmath>

namespace luxplan::io::ifc {
namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Material that starts further out than this from the edge (m) is not the edge's wall: the
/// space bodies of authoring tools stop at the wall finish, give or take a few millimetres.
constexpr double kWallGap = 0.03;
/// Thicker runs of material along the normal are not crossed walls (the normal runs along a
/// wall's length, past the end of a wall the room's outline turns around).
constexpr double kMaxWallThickness = 1.0;
/// Material reaching less far out than this (m) is the edge's own neighbour, not its wall.
constexpr double kMinWallReach = 0.005;
/// A wall's stated centre line counts as parallel to an edge within this sine (about 0.6°).
constexpr double kParallel = 0.01;
/// Sections closer than this (m) touch: a wall's lining and the wall behind it.
constexpr double kTouching = 1e-3;
/// How far beyond a wall's far face (m) a point is looked up in the rooms.
constexpr double kBeyondWall = 0.1;

struct Interval {
  double start, end;
  const WallSection* wall;
};

struct Hit {
  double nearFace, farFace, centre;
  bool exterior;
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

WallSection horizontalSection(const Mesh& mesh, double z, double scale) {
  WallSection section;
  for (const auto& t : mesh.triangles) {
    std::array<Vec3, 3> p;
    std::array<double, 3> d;
    for (int k = 0; k < 3; ++k) {
      p[k] = mesh.vertices[t[k]] * scale;
      d[k] = p[k].z() - z;
    }
    // A vertex on the plane counts as above it, so a face touching the plane at a vertex or an
    // edge adds no segment of zero length and a face in the plane adds none.
    std::array<Vec2, 2> segment;
    int found = 0;
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3;
      if ((d[k] >= 0) == (d[l] >= 0)) continue;
      const double s = d[k] / (d[k] - d[l]);
      const Vec3 q = p[k] + s * (p[l] - p[k]);
      if (found < 2) segment[found] = q.head<2>();
      ++found;
    }
    if (found != 2) continue;
    section.segments.push_back(segment);
    section.bounds.extend(segment[0]);
    section.bounds.extend(segment[1]);
  }
  return section;
}

std::vector<EdgeWall> edgeWalls(const Polygon2& footprint,
                                const std::vector<const WallSection*>& walls,
                                const std::function<bool(const Vec2&)>& inRoom) {
  std::vector<EdgeWall> result(footprint.size());
  std::vector<double> crossings;
  std::vector<Interval> intervals;
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    const Vec2& a = footprint[i];
    const Vec2& b = footprint[(i + 1) % footprint.size()];
    const double length = (b - a).norm();
    if (length < 1e-9) continue;
    const Vec2 along = (b - a) / length;
    const Vec2 normal(along.y(), -along.x());  // outward of a counter-clockwise outline
    // Points at the middles of equal pieces: away from the edge's ends, where the neighbouring
    // edges' walls are.
    const int samples = std::clamp(static_cast<int>(std::lround(length / 0.1)), 3, 20);
    std::vector<Hit> hits;
    for (int s = 0; s < samples; ++s) {
      const Vec2 p = a + (b - a) * ((s + 0.5) / samples);
      Eigen::AlignedBox2d reach(p - kWallGap * normal);
      reach.extend(p + (kMaxWallThickness + kWallGap) * normal);
      intervals.clear();
      for (const WallSection* wall : walls) {
        if (!wall->bounds.intersects(reach)) continue;
        // The wall's material along the normal's whole line: between successive crossings of
        // its closed section, in pairs.
        crossings.clear();
        for (const auto& [u, v] : wall->segments) {
          const Vec2 e = v - u;
          const double denominator = cross(normal, e);
          if (std::abs(denominator) < 1e-12) continue;
          const double t = cross(u - p, e) / denominator;
          const double w = cross(u - p, normal) / denominator;
          if (w >= 0 && w < 1) crossings.push_back(t);
        }
        if (crossings.size() % 2) continue;  // the line grazes a vertex: no reliable answer
        std::sort(crossings.begin(), crossings.end());
        for (std::size_t k = 0; k + 1 < crossings.size(); k += 2)
          intervals.push_back({crossings[k], crossings[k + 1], wall});
      }
      // The wall right outside: the material starting nearest to the edge. A wall lined by
      // another (furring on a party wall) ends where the lining ends: each is a wall of its own,
      // and the room is measured to the centre of the one it touches.
      const Interval* nearest = nullptr;
      for (const Interval& in : intervals) {
        if (in.end <= kMinWallReach || in.start > kWallGap) continue;
        if (!nearest || std::abs(in.start) < std::abs(nearest->start) - 1e-9 ||
            (std::abs(in.start) <= std::abs(nearest->start) + 1e-9 && in.end < nearest->end))
          nearest = &in;
      }
      if (!nearest || nearest->end - nearest->start > kMaxWallThickness) continue;
      // Whether a room lies beyond: past all material touching the wall (its lining, the
      // wall it is built against).
      double beyond = nearest->end;
      for (bool grew = true; grew;) {
        grew = false;
        for (const Interval& in : intervals)
          if (in.start <= beyond + kTouching && in.end > beyond &&
              in.end - in.start <= kMaxWallThickness) {
            beyond = in.end;
            grew = true;
          }
      }
      double centre = 0.5 * (nearest->start + nearest->end);
      if (const auto& line = nearest->wall->centreLine;
          line && std::abs(cross((*line)[1], along)) < kParallel) {
        const double stated = ((*line)[0] - p).dot(normal);
        if (stated > nearest->start && stated < nearest->start + kMaxWallThickness) centre = stated;
      }
      hits.push_back(
          {nearest->start, nearest->end, centre, !inRoom(p + (beyond + kBeyondWall) * normal)});
    }
    if (2 * hits.size() <= static_cast<std::size_t>(samples)) continue;
    std::vector<double> nearFaces, farFaces, centres;
    std::size_t exterior = 0;
    for (const Hit& h : hits) {
      nearFaces.push_back(h.nearFace);
      farFaces.push_back(h.farFace);
      centres.push_back(h.centre);
      exterior += h.exterior;
    }
    result[i] = {true, median(nearFaces), median(farFaces), median(centres),
                 2 * exterior > hits.size()};
  }
  return result;
}

std::optional<Polygon2> offsetEdges(const Polygon2& polygon, const std::vector<double>& offsets) {
  const std::size_t n = polygon.size();
  if (n < 3 || offsets.size() != n) return std::nullopt;
  std::vector<Vec2> along(n), normal(n);
  for (std::size_t i = 0; i < n; ++i) {
    along[i] = (polygon[(i + 1) % n] - polygon[i]).normalized();
    normal[i] = Vec2(along[i].y(), -along[i].x());
  }
  Polygon2 out;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t h = (i + n - 1) % n;  // the edge ending at polygon[i]
    const Vec2 fromPrevious = polygon[i] + offsets[h] * normal[h];
    const Vec2 fromThis = polygon[i] + offsets[i] * normal[i];
    const double sine = cross(along[h], along[i]);
    if (std::abs(sine) < 1e-6) {
      // Parallel (or folded back): a connecting edge between the two moved edges.
      out.push_back(fromPrevious);
      if ((fromThis - fromPrevious).norm() > 1e-9) out.push_back(fromThis);
      continue;
    }
    // The point on both moved lines: fromPrevious + s along[h] with normal[i]·(q - fromThis) = 0.
    const double s = normal[i].dot(fromThis - fromPrevious) / normal[i].dot(along[h]);
    out.push_back(fromPrevious + s * along[h]);
  }
  if (!isSimple(out) || signedArea(out) <= 0) return std::nullopt;
  return out;
}

}  // namespace luxplan::io::ifc
