// SPDX-License-Identifier: MIT
// Small hand-built scenes for transport tests.
#pragma once

#include <memory>

#include "luxplan/core/scene.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::testing {

/// Adds the quad a-b-c-d (counter-clockwise seen from the side its normal points to) as one
/// element with its own material of reflectance `rho`.
inline void addQuad(Scene& scene, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                    SurfaceRole role, double rho = 0.0, std::int32_t room = -1) {
  const std::uint32_t m = scene.materialIndex("rho=" + std::to_string(rho), rho);
  const std::uint32_t e =
      scene.addElement({"quad" + std::to_string(scene.elements().size()), "test"});
  const auto ia = scene.addVertex(a), ib = scene.addVertex(b), ic = scene.addVertex(c),
             id = scene.addVertex(d);
  scene.addTriangle({ia, ib, ic}, m, role, room, e);
  scene.addTriangle({ia, ic, id}, m, role, room, e);
}

/// An axis-aligned box room [0,X]×[0,Y]×[0,Z], faces pointing inwards, reflectance `rho`.
inline Scene boxRoom(double x, double y, double z, double rho = 0.0) {
  Scene s;
  addQuad(s, {0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0}, SurfaceRole::Floor, rho);
  addQuad(s, {0, 0, z}, {0, y, z}, {x, y, z}, {x, 0, z}, SurfaceRole::Ceiling, rho);
  addQuad(s, {0, 0, 0}, {0, y, 0}, {0, y, z}, {0, 0, z}, SurfaceRole::Wall, rho);
  addQuad(s, {x, 0, 0}, {x, 0, z}, {x, y, z}, {x, y, 0}, SurfaceRole::Wall, rho);
  addQuad(s, {0, 0, 0}, {0, 0, z}, {x, 0, z}, {x, 0, 0}, SurfaceRole::Wall, rho);
  addQuad(s, {0, y, 0}, {x, y, 0}, {x, y, z}, {0, y, z}, SurfaceRole::Wall, rho);
  return s;
}

/// Calls visit(point, inward normal, cell area) for the centres of an n×n grid on each of the six
/// inner faces of the box room [0,X]×[0,Y]×[0,Z], lifted `lift` m off the face.
template <typename Visit>
void forEachBoxFaceCell(double x, double y, double z, int n, double lift, Visit&& visit) {
  auto face = [&](const Vec3& origin, const Vec3& u, const Vec3& v, const Vec3& normal) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        visit(Vec3(origin + (i + 0.5) / n * u + (j + 0.5) / n * v + lift * normal), normal,
              u.norm() * v.norm() / (n * n));
  };
  face({0, 0, 0}, {x, 0, 0}, {0, y, 0}, {0, 0, 1});
  face({0, 0, z}, {x, 0, 0}, {0, y, 0}, {0, 0, -1});
  face({0, 0, 0}, {0, y, 0}, {0, 0, z}, {1, 0, 0});
  face({x, 0, 0}, {0, y, 0}, {0, 0, z}, {-1, 0, 0});
  face({0, 0, 0}, {x, 0, 0}, {0, 0, z}, {0, 1, 0});
  face({0, y, 0}, {x, 0, 0}, {0, 0, z}, {0, -1, 0});
}

inline Luminaire makeLuminaire(photometry::Photometry p, const Vec3& position,
                               const Vec3& aim = Vec3(0, 0, -1), double spinDeg = 0) {
  Luminaire l;
  l.id = "L";
  l.position = position;
  l.aim = aim.normalized();
  l.spinDeg = spinDeg;
  l.photometry = std::make_shared<const photometry::Photometry>(std::move(p));
  return l;
}

// Two rooms, 4 × 3 m and 3 × 3 m, 2.6 m high, behind a 0.12 m wall with a 0.9 × 2.1 m doorway; a
// table in the first room and a cupboard in the second; EN 12464-1 default reflectances
// (ceiling 0.7, walls 0.5, floor 0.2, furniture 0.4). Both luminaires hang in the first room,
// so the second is lit through the doorway only.
inline constexpr const char* kTwoRoomPlan = R"({
  "format": "luxplan-plan", "version": 1, "name": "Two rooms and a doorway", "unit": "m",
  "defaults": {"wall_thickness": 0.12, "room_height": 2.6},
  "storeys": [{
    "name": "Ground floor",
    "rooms": [
      {"name": "Office", "type": "office", "polygon": [[0, 0], [4, 0], [4, 3], [0, 3]]},
      {"name": "Archive", "type": "archive", "polygon": [[4.12, 0], [7.12, 0], [7.12, 3], [4.12, 3]]}
    ],
    "openings": [
      {"type": "doorway", "rooms": ["Office", "Archive"], "at": [4.06, 2.0], "width": 0.9, "height": 2.1}
    ],
    "furniture": [
      {"type": "box", "name": "Table", "center": [2.0, 1.4], "size": [1.6, 0.8, 0.75]},
      {"type": "box", "name": "Cupboard", "center": [6.5, 2.72], "size": [1.0, 0.5, 2.0]}
    ]
  }]
})";

}  // namespace luxplan::testing
