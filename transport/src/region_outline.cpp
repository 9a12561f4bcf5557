// SPDX-License-Identifier: MIT
// Cleaning of a planar region in its plane, and the bisection fallback. No CGAL here: this is
// what keeps CGAL's Delaunay refinement away from the sub-millimetre edges, T-junctions and
// near-collinear borders of real building models (a NaN point in duplex.ifc's stair flight).
#include "region_outline.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace luxplan::transport::detail {

namespace {

struct Cell {
  std::int64_t x, y;
  bool operator==(const Cell&) const = default;
};
struct CellHash {
  std::size_t operator()(const Cell& c) const {
    return std::hash<std::int64_t>()(c.x * 73856093 ^ c.y * 19349663);
  }
};

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Distance from r to the segment pq, and whether r projects strictly inside it.
bool onSegment(const Vec2& p, const Vec2& q, const Vec2& r, double tolerance, double& t) {
  const Vec2 d = q - p;
  const double length2 = d.squaredNorm();
  if (!(length2 > 0)) return false;
  t = (r - p).dot(d) / length2;
  if (!(t > 0 && t < 1)) return false;
  return std::abs(cross2(d, r - p)) <= tolerance * std::sqrt(length2);
}

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

// A uniform grid over the merged points, for the T-junction search.
class PointGrid {
 public:
  PointGrid(const std::vector<Vec2>& points, double cellSize) : m_points(points), m_cell(cellSize) {
    for (std::uint32_t i = 0; i < points.size(); ++i) m_cells[cellOf(points[i])].push_back(i);
  }

  // Points within `margin` of the box [lo, hi]; every point when the box covers more cells
  // than there are points.
  template <class F>
  void forEachNear(const Vec2& lo, const Vec2& hi, double margin, F&& f) const {
    const Cell a = cellOf(lo - Vec2(margin, margin)), b = cellOf(hi + Vec2(margin, margin));
    const double cells = static_cast<double>(b.x - a.x + 1) * static_cast<double>(b.y - a.y + 1);
    if (cells > static_cast<double>(m_points.size())) {
      for (std::uint32_t i = 0; i < m_points.size(); ++i) f(i);
      return;
    }
    for (std::int64_t x = a.x; x <= b.x; ++x)
      for (std::int64_t y = a.y; y <= b.y; ++y)
        if (const auto it = m_cells.find({x, y}); it != m_cells.end())
          for (const std::uint32_t i : it->second) f(i);
  }

 private:
  Cell cellOf(const Vec2& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / m_cell)),
            static_cast<std::int64_t>(std::floor(p.y() / m_cell))};
  }
  const std::vector<Vec2>& m_points;
  double m_cell;
  std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash> m_cells;
};

}  // namespace

RegionOutline regionOutline(const Scene& scene, const SourceRegion& source, double shortEdge) {
  RegionOutline out;
  const Vec3 n = source.region.normal;
  out.u = n.unitOrthogonal();
  out.v = n.cross(out.u);
  const auto flat = [&](const Vec3& p) { return Vec2(out.u.dot(p), out.v.dot(p)); };

  // Merge points within the tolerance (first come keeps its position).
  std::unordered_map<std::uint32_t, std::uint32_t> merged;
  std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash> cells;
  const auto cellOf = [](const Vec2& p) {
    return Cell{static_cast<std::int64_t>(std::floor(p.x() / kMergeTolerance)),
                static_cast<std::int64_t>(std::floor(p.y() / kMergeTolerance))};
  };
  const auto pointFor = [&](std::uint32_t sceneIndex) {
    if (const auto it = merged.find(sceneIndex); it != merged.end()) return it->second;
    const Vec3& p3 = scene.vertices()[sceneIndex];
    const Vec2 p = flat(p3);
    const Cell c = cellOf(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        if (const auto it = cells.find({c.x + dx, c.y + dy}); it != cells.end())
          for (const std::uint32_t k : it->second)
            if ((out.points[k] - p).norm() <= kMergeTolerance) {
              if (out.positions[k] != p3) ++out.mergedPoints;
              return merged[sceneIndex] = k;
            }
    const auto k = static_cast<std::uint32_t>(out.points.size());
    out.points.push_back(p);
    out.positions.push_back(p3);
    cells[c].push_back(k);
    return merged[sceneIndex] = k;
  };

  for (const std::uint32_t t : source.faces) {
    const auto& tri = scene.triangles()[t];
    const std::array<std::uint32_t, 3> f{pointFor(tri[0]), pointFor(tri[1]), pointFor(tri[2])};
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) {
      ++out.droppedFaces;
      continue;
    }
    const Vec2 &a = out.points[f[0]], &b = out.points[f[1]], &c = out.points[f[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    // Twice the area over the longest edge is the height: drop needles and reversed faces.
    if (!(cross2(b - a, c - a) > kMergeTolerance * longest)) {
      ++out.droppedFaces;
      continue;
    }
    out.triangles.push_back(f);
  }
  if (out.triangles.empty()) return out;

  // Split face edges at points lying on them, so that both sides of a T-junction have the same
  // edges, then keep the edges that no opposite edge matches: the border.
  Vec2 lo = out.points[0], hi = out.points[0];
  for (const Vec2& p : out.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max((hi - lo).maxCoeff(), kMergeTolerance);
  const double cellSize =
      std::max(4 * kMergeTolerance,
               extent / std::max(1.0, std::sqrt(static_cast<double>(out.points.size()))));
  const PointGrid grid(out.points, cellSize);
  std::unordered_map<std::uint64_t, int> edgeCount;
  std::vector<std::uint64_t> edgeOrder;  // first appearance: CGAL's result depends on the order
  const auto addEdge = [&](std::uint32_t a, std::uint32_t b) {
    if (edgeCount[edgeKey(a, b)]++ == 0 && !edgeCount.contains(edgeKey(b, a)))
      edgeOrder.push_back(edgeKey(a, b));
  };
  std::vector<std::pair<double, std::uint32_t>> onEdge;
  for (const auto& f : out.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = f[k], b = f[(k + 1) % 3];
      const Vec2 &p = out.points[a], &q = out.points[b];
      onEdge.clear();
      grid.forEachNear(p.cwiseMin(q), p.cwiseMax(q), kMergeTolerance, [&](std::uint32_t r) {
        double t = 0;
        if (r != a && r != b && onSegment(p, q, out.points[r], kMergeTolerance, t))
          onEdge.emplace_back(t, r);
      });
      std::sort(onEdge.begin(), onEdge.end());
      if (!onEdge.empty()) ++out.splitEdges;
      std::uint32_t from = a;
      for (const auto& [t, r] : onEdge) {
        addEdge(from, r);
        from = r;
      }
      addEdge(from, b);
    }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> border;
  for (const std::uint64_t key : edgeOrder) {
    const auto a = static_cast<std::uint32_t>(key >> 32),
               b = static_cast<std::uint32_t>(key & 0xffffffffu);
    const auto opposite = edgeCount.find(edgeKey(b, a));
    if (edgeCount[key] > (opposite == edgeCount.end() ? 0 : opposite->second))
      border.emplace_back(a, b);
  }

  // Drop border points collinear with their two border neighbours, where the border passes
  // through them once (one edge in, one out) and one of the two edges is short: chains of
  // nearly collinear short constraints are where CGAL's mesher was seen to cycle. Collinear
  // points between long edges are harmless and stay (the floor plans' meshes keep them).
  const std::size_t np = out.points.size();
  std::vector<int> inCount(np, 0), outCount(np, 0);
  std::vector<std::uint32_t> next(np, 0), prev(np, 0);
  std::vector<char> alive(np, 1);
  for (const auto& [a, b] : border) {
    ++outCount[a];
    ++inCount[b];
    next[a] = b;
    prev[b] = a;
  }
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::uint32_t m = 0; m < np; ++m) {
      if (!alive[m] || inCount[m] != 1 || outCount[m] != 1) continue;
      const std::uint32_t p = prev[m], q = next[m];
      if (p == q || p == m) continue;
      if (std::min((out.points[m] - out.points[p]).norm(),
                   (out.points[q] - out.points[m]).norm()) >= shortEdge)
        continue;
      double t = 0;
      if (!onSegment(out.points[p], out.points[q], out.points[m], kCollinearTolerance, t)) continue;
      // p → q must not be a border edge already (two edges would overlap).
      if (outCount[p] == 1 && next[p] == m && !(inCount[q] == 1 && prev[q] != m)) {
        alive[m] = 0;
        inCount[m] = outCount[m] = 0;
        next[p] = q;
        prev[q] = p;
        ++out.collinearPoints;
        changed = true;
      }
    }
  }
  // Rebuild the border from the surviving points: an edge a → b survives as a → (next alive).
  for (auto& [a, b] : border) {
    if (!alive[a]) {
      a = b = 0;
      continue;
    }
    if (!alive[b] && outCount[a] == 1) b = next[a];
  }
  for (const auto& [a, b] : border)
    if (a != b) out.border.emplace_back(a, b);

  // Measures the mesher's choice depends on.
  std::vector<std::vector<double>> directions(np);
  for (const auto& [a, b] : out.border) {
    const Vec2 d = out.points[b] - out.points[a];
    out.area += 0.5 * cross2(out.points[a], out.points[b]);
    out.perimeter += d.norm();
    out.minBorderEdge = std::min(out.minBorderEdge, d.norm());
    directions[a].push_back(std::atan2(d.y(), d.x()));
    directions[b].push_back(std::atan2(-d.y(), -d.x()));
  }
  for (auto& angles : directions) {
    if (angles.size() < 2) continue;
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + 2 * std::numbers::pi - angles.back();
    for (std::size_t k = 1; k < angles.size(); ++k) gap = std::min(gap, angles[k] - angles[k - 1]);
    out.minBorderAngle = std::min(out.minBorderAngle, gap);
  }
  return out;
}

RegionTriangles bisectedSourceFaces(const Scene& scene, const SourceRegion& source,
                                    double maxEdge) {
  RegionTriangles out;
  std::map<std::array<double, 3>, std::uint32_t> index;
  const auto vertexOf = [&](const Vec3& p) {
    auto [it, added] =
        index.try_emplace({p.x(), p.y(), p.z()}, static_cast<std::uint32_t>(out.vertices.size()));
    if (added) out.vertices.push_back(p);
    return it->second;
  };
  std::vector<std::array<Vec3, 3>> stack;
  for (const std::uint32_t t : source.faces) {
    if (!(scene.faceArea(t) > 0)) continue;
    const auto& tri = scene.triangles()[t];
    stack.push_back({scene.vertices()[tri[0]], scene.vertices()[tri[1]], scene.vertices()[tri[2]]});
    while (!stack.empty()) {
      const std::array<Vec3, 3> p = stack.back();
      stack.pop_back();
      int longest = 0;
      double length = 0;
      for (int k = 0; k < 3; ++k)
        if (const double l = (p[(k + 1) % 3] - p[k]).norm(); l > length) {
          length = l;
          longest = k;
        }
      if (length <= maxEdge) {
        out.triangles.push_back({vertexOf(p[0]), vertexOf(p[1]), vertexOf(p[2])});
        continue;
      }
      const Vec3& a = p[longest];
      const Vec3& b = p[(longest + 1) % 3];
      const Vec3& c = p[(longest + 2) % 3];
      const Vec3 m = 0.5 * (a + b);
      stack.push_back({a, m, c});  // both keep the winding a → b → c
      stack.push_back({m, b, c});
    }
  }
  return out;
}

}  // namespace luxplan::transport::detail
