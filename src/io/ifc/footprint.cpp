// SPDX-License-Identifier: MIT
#include "footprint.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace luxplan::io::ifc {

std::optional<Polygon2> lowestOutline(const Mesh& mesh, double scale) {
  double zMin = INFINITY;
  for (const Vec3& v : mesh.vertices) zMin = std::min(zMin, v.z() * scale);
  const double zTolerance = 1e-3;  // m
  std::map<std::pair<long long, long long>, std::uint32_t> weld;
  Polygon2 points;
  auto index = [&](const Vec3& v) {
    const Vec2 p(v.x() * scale, v.y() * scale);
    const std::pair<long long, long long> key{std::llround(p.x() * 1e6), std::llround(p.y() * 1e6)};
    auto [it, added] = weld.emplace(key, static_cast<std::uint32_t>(points.size()));
    if (added) points.push_back(p);
    return it->second;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;  // directed, counted
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] * scale, b = mesh.vertices[t[1]] * scale,
               c = mesh.vertices[t[2]] * scale;
    const Vec3 n = (b - a).cross(c - a);
    if (n.norm() < 1e-12 || std::abs(n.normalized().z()) < 0.999) continue;
    if (std::max({a.z(), b.z(), c.z()}) > zMin + zTolerance) continue;
    std::array<std::uint32_t, 3> v{index(mesh.vertices[t[0]]), index(mesh.vertices[t[1]]),
                                   index(mesh.vertices[t[2]])};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    if (n.z() < 0) std::swap(v[1], v[2]);  // counter-clockwise seen from above
    for (int k = 0; k < 3; ++k) ++edges[{v[k], v[(k + 1) % 3]}];
  }
  // Boundary edges are those without their reverse; they chain into loops.
  std::multimap<std::uint32_t, std::uint32_t> next;
  for (const auto& [e, count] : edges) {
    const auto reverse = edges.find({e.second, e.first});
    const int net = count - (reverse == edges.end() ? 0 : reverse->second);
    for (int k = 0; k < net; ++k) next.emplace(e.first, e.second);
  }
  std::optional<Polygon2> best;
  double bestArea = 0;
  while (!next.empty()) {
    Polygon2 loop;
    auto it = next.begin();
    const std::uint32_t startVertex = it->first;
    std::uint32_t at = startVertex;
    while (true) {
      const auto step = next.find(at);
      if (step == next.end()) break;
      loop.push_back(points[at]);
      at = step->second;
      next.erase(step);
      if (at == startVertex) break;
    }
    if (loop.size() < 3) continue;
    // Points on straight edges (left by neighbouring faces) are dropped.
    Polygon2 simplified;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec2& p = loop[(i + loop.size() - 1) % loop.size()];
      const Vec2& q = loop[i];
      const Vec2& r = loop[(i + 1) % loop.size()];
      const Vec2 a = q - p, b = r - q;
      if (std::abs(a.x() * b.y() - a.y() * b.x()) > 1e-9 * a.norm() * b.norm() || a.dot(b) < 0)
        simplified.push_back(q);
    }
    const double area = signedArea(simplified);
    if (simplified.size() >= 3 && area > bestArea) {
      bestArea = area;
      best = std::move(simplified);
    }
  }
  return best;
}

}  // namespace luxplan::io::ifc
