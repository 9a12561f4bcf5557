// SPDX-License-Identifier: MIT
#include "luxplan/transport/solids.h"

#include <tbb/parallel_for.h>

namespace luxplan::transport {

std::vector<std::uint8_t> insideFurniture(const Scene& scene, const RayCaster& caster,
                                          std::span<const Vec3> points) {
  std::vector<std::uint8_t> inside(points.size(), 0);
  // Seen from inside a closed object, the surfaces around are the backs of furniture faces.
  // Straight up must say so, and at least two of the four horizontal axis directions: furniture
  // stands against walls and in corners, where its side and the wall coincide and the ray may
  // report either. A lone board or table top (open geometry) above a point is no inside, and
  // furniture generated without a bottom face still has one.
  const Vec3 up(0, 0, 1);
  const Vec3 horizontal[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  auto backOfFurniture = [&](const Vec3& origin, const Vec3& direction) {
    const auto hit = caster.firstHit(origin, direction);
    return hit && scene.faceRoles()[hit->triangle] == SurfaceRole::Furniture &&
           scene.faceNormal(hit->triangle).dot(direction) > 0;
  };
  tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t i) {
    if (!backOfFurniture(points[i], up)) return;
    int sides = 0;
    for (const Vec3& d : horizontal) sides += backOfFurniture(points[i], d) ? 1 : 0;
    inside[i] = sides >= 2 ? 1 : 0;
  });
  return inside;
}

}  // namespace luxplan::transport
