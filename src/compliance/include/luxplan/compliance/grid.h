// SPDX-License-Identifier: MIT
// EN 12464-1 calculation grids on the work plane of each room.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "luxplan/compliance/settings.h"
#include "luxplan/core/diagnostics.h"
#include "luxplan/core/scene.h"

namespace luxplan::compliance {

/// Maximum grid spacing p = 0.2 · 5^log10(d) in m for a dimension d in m, capped at 10 m
/// (EN 12464-1, 2011 and 2021).
double gridSpacing(double dimension);
/// Points along a side of `length` m with maximum spacing `spacing` m: length / spacing rounded
/// to the nearest whole number (2021) or up (2011); at least 1.
int gridPointCount(double length, double spacing, GridRule rule);
/// The dimension d the spacing is computed from: the longer side, or the shorter one when the
/// longer is at least twice as long (EN 12464-1).
double gridDimension(double sideA, double sideB);

/// The calculation points of one room on its work plane.
struct CalcGrid {
  int room = -1;
  double workPlaneZ = 0;              ///< absolute height of the work plane, m
  double borderZone = 0;              ///< border actually excluded, m (reduced in very small rooms)
  double dimension = 0;               ///< d of the grid rule, m
  double maxSpacing = 0;              ///< p from the rule (or the room's forced spacing), m
  Vec2 origin{0, 0};                  ///< corner of the calculation area in plan, m
  Vec2 axisU{1, 0}, axisV{0, 1};      ///< grid axes in plan (unit vectors)
  double lengthU = 0, lengthV = 0;    ///< calculation area sides, m
  int countU = 0, countV = 0;         ///< points per side of the rectangle
  double spacingU = 0, spacingV = 0;  ///< actual spacing, m
  std::vector<Vec3> points;           ///< cell centres inside the area, m
  std::vector<std::array<int, 2>> cells;    ///< (iu, iv) of each point
  std::size_t excludedInsideFurniture = 0;  ///< points dropped because they lie inside furniture
  std::size_t excludedUnlit =
      0;  ///< points dropped because no candidate luminaire cell can light them

  /// Drops the points whose `drop` flag is set (and their cells), counting them as inside
  /// furniture.
  void excludeInsideFurniture(std::span<const std::uint8_t> drop);
  /// Drops the points whose `drop` flag is set, counting them as out of every light's reach
  /// (inside a column or shaft, a space cut off by the model).
  void excludeUnlit(std::span<const std::uint8_t> drop);

 private:
  std::size_t dropPoints(std::span<const std::uint8_t> drop);
};

/// Builds the grid of `scene.rooms[room]`: axes along the footprint's longest edge, the area
/// the footprint shrunk by the border zone, points at cell centres. Points outside the
/// footprint or closer than the border to its outline are dropped (non-rectangular rooms).
CalcGrid makeGrid(const Scene& scene, int room, const Settings& settings, Diagnostics& diagnostics);

}  // namespace luxplan::compliance
