// SPDX-License-Identifier: MIT
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>

#include "luxplan/core/geometry.h"
#include "luxplan/transport/patch_mesh.h"
#include "luxplan/transport/ray_caster.h"

namespace luxplan::transport {
namespace {

constexpr double kReach = 1.0;  // m: how far a face may look for its room (past a wall's thickness)
constexpr double kLift = 1e-4;  // m: ray origins off the face
constexpr double kTilt = 1.19;  // tan 50°: the tilted directions
constexpr double kZTolerance = 0.05;  // m: as the importers' floor-to-ceiling test

// Rooms by a 1 m grid of their footprints' bounds, for the point lookups along the rays.
class RoomGrid {
 public:
  explicit RoomGrid(const Scene& scene) : m_scene(scene) {
    for (const Room& room : scene.rooms) {
      Eigen::AlignedBox2d box;
      for (const Vec2& p : room.footprint) box.extend(p);
      m_boxes.push_back(box);
      m_bounds.extend(box);
    }
    if (m_bounds.isEmpty()) return;
    m_origin = m_bounds.min();
    m_nx = static_cast<int>(std::ceil(m_bounds.sizes().x() / kCell)) + 1;
    m_ny = static_cast<int>(std::ceil(m_bounds.sizes().y() / kCell)) + 1;
    m_cells.resize(static_cast<std::size_t>(m_nx) * static_cast<std::size_t>(m_ny));
    for (std::size_t r = 0; r < m_boxes.size(); ++r) {
      if (m_boxes[r].isEmpty()) continue;
      const auto [x0, y0] = cellOf(m_boxes[r].min());
      const auto [x1, y1] = cellOf(m_boxes[r].max());
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) m_cells[index(x, y)].push_back(static_cast<std::int32_t>(r));
    }
  }

  std::int32_t roomAt(const Vec3& p) const {
    if (m_cells.empty() || !m_bounds.contains(p.head<2>())) return -1;
    const auto [x, y] = cellOf(p.head<2>());
    for (std::int32_t r : m_cells[index(x, y)]) {
      const Room& room = m_scene.rooms[static_cast<std::size_t>(r)];
      if (p.z() < room.floorZ - kZTolerance || p.z() > room.floorZ + room.height + kZTolerance)
        continue;
      if (m_boxes[static_cast<std::size_t>(r)].contains(p.head<2>()) &&
          contains(room.footprint, p.head<2>()))
        return r;
    }
    return -1;
  }

 private:
  static constexpr double kCell = 1.0;
  std::pair<int, int> cellOf(const Vec2& p) const {
    return {std::clamp(static_cast<int>((p.x() - m_origin.x()) / kCell), 0, m_nx - 1),
            std::clamp(static_cast<int>((p.y() - m_origin.y()) / kCell), 0, m_ny - 1)};
  }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(x) * static_cast<std::size_t>(m_ny) +
           static_cast<std::size_t>(y);
  }

  const Scene& m_scene;
  std::vector<Eigen::AlignedBox2d> m_boxes;
  Eigen::AlignedBox2d m_bounds;
  Vec2 m_origin = Vec2::Zero();
  int m_nx = 0, m_ny = 0;
  std::vector<std::vector<std::int32_t>> m_cells;
};

}  // namespace

FacingRooms facingRooms(const Scene& scene, const RayCaster& caster) {
  FacingRooms out;
  out.rooms = scene.faceRooms();
  if (scene.rooms.empty()) return out;
  const RoomGrid grid(scene);
  const auto& vertices = scene.vertices();
  const auto& triangles = scene.triangles();
  std::vector<char> joined(triangles.size(), 0), exterior(triangles.size(), 0);
  tbb::parallel_for(std::size_t{0}, triangles.size(), [&](std::size_t t) {
    const Vec3 n = scene.faceNormal(t);
    if (n.isZero()) return;
    const Vec3 c =
        (vertices[triangles[t][0]] + vertices[triangles[t][1]] + vertices[triangles[t][2]]) / 3.0;
    const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    const std::array<Vec3, 5> directions{n, (n + kTilt * u).normalized(),
                                         (n - kTilt * u).normalized(), (n + kTilt * v).normalized(),
                                         (n - kTilt * v).normalized()};
    const Vec3 origin = c + kLift * n;
    if (out.rooms[t] >= 0) {
      if (scene.faceRoles()[t] == SurfaceRole::Floor)
        return;  // a courtyard's floor under the sky is still its floor
      for (const Vec3& d : directions)
        if (caster.firstHit(origin, d)) return;
      out.rooms[t] = -1;
      exterior[t] = 1;
      return;
    }
    for (const Vec3& d : directions) {
      const auto hit = caster.firstHit(origin, d, kReach);
      const double free = hit ? hit->distance : kReach;
      for (double s = 0.02; s < free; s = s < 0.1 ? s + 0.02 : s + 0.05) {
        const std::int32_t room = grid.roomAt(origin + s * d);
        if (room >= 0) {
          out.rooms[t] = room;
          joined[t] = 1;
          return;
        }
      }
    }
  });
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (joined[t]) {
      ++out.joined;
      out.joinedArea += scene.faceArea(t);
    }
    if (exterior[t]) {
      ++out.exterior;
      out.exteriorArea += scene.faceArea(t);
    }
  }
  return out;
}

}  // namespace luxplan::transport
