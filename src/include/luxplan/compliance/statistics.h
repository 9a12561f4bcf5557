// SPDX-License-Identifier: MIT
// Per-room illuminance statistics against the room's requirement.
#pragma once

#include <span>
#include <string>

#include "luxplan/compliance/grid.h"
#include "luxplan/compliance/requirements.h"

namespace luxplan::compliance {

/// A room's result; all illuminances are maintained values (computed × maintenance factor), lx.
struct RoomResult {
  int room = -1;
  double areaM2 = 0;       ///< footprint area, m²
  std::size_t pointCount = 0;
  double average = 0;      ///< Em (Eavg over the grid), lx
  double minimum = 0;      ///< Emin, lx
  double maximum = 0;      ///< Emax, lx
  double uniformity = 0;   ///< U0 = Emin / Em (0 when Em is 0)
  double targetIlluminance = 0;  ///< required Em, lx
  double targetUniformity = 0;   ///< required U0
  Requirement requirement;       ///< the table row used (targets may be overridden by the room)
  bool requirementFromFallback = false;  ///< the room's type was unknown
  bool pass = false;             ///< Em ≥ target Em and U0 ≥ target U0
};

/// The requirement of a room: its type's row (or the fallback), with the room's overrides.
RoomResult requirementFor(const Room& room);

/// Statistics of a room's grid from computed (initial) illuminances at its points, in lx.
RoomResult evaluateRoom(const Scene& scene, const CalcGrid& grid, std::span<const double> illuminance,
                        const Settings& settings);

}  // namespace luxplan::compliance
