// SPDX-License-Identifier: MIT
// Illuminance on a room's walls and ceiling (EN 12464-1 requirements for the surroundings).
#pragma once

#include <span>
#include <vector>

#include "luxplan/core/scene.h"

namespace luxplan::compliance {

/// A point on a wall or ceiling face of a room: the centroid of a piece of the face.
struct SurfaceSample {
  Vec3 position;    ///< lifted a little off the face into the room, m
  Vec3 normal;      ///< unit normal of the face (the side facing the room)
  double area = 0;  ///< area of the piece the point stands for, m²
};

/// Points on the faces of `role` (Wall or Ceiling) that belong to room `room`: each face cut
/// into n² equal sub-triangles, n = ceil(longest edge / spacing), one point at the centroid of
/// each, lifted `lift` m along the face normal. Spacing and lift in m.
std::vector<SurfaceSample> surfaceSamples(const Scene& scene, int room, SurfaceRole role,
                                          double spacing, double lift = 1e-4);

/// Statistics of a room surface; illuminances are maintained values, lx.
struct SurfaceResult {
  bool computed = false;  ///< false when the room has no such faces (or none was sampled)
  double areaM2 = 0;      ///< sampled area, m²
  std::size_t pointCount = 0;
  double average = 0;     ///< area-weighted mean, lx
  double minimum = 0;     ///< lx
  double maximum = 0;     ///< lx
  double uniformity = 0;  ///< minimum / average (0 when the average is 0)
};

/// Area-weighted statistics from computed (initial) illuminances in lx at `samples`, multiplied
/// by the maintenance factor.
SurfaceResult surfaceStatistics(std::span<const SurfaceSample> samples,
                                std::span<const double> illuminance, double maintenanceFactor);

}  // namespace luxplan::compliance
