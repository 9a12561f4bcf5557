// SPDX-License-Identifier: MIT
// Per-room illuminance statistics against the room's requirement.
#pragma once

#include <span>
#include <string>

#include "luxplan/compliance/grid.h"
#include "luxplan/compliance/requirements.h"
#include "luxplan/compliance/surfaces.h"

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
  double targetWallIlluminance = 0;     ///< required mean on the walls, lx (0: none)
  double targetCeilingIlluminance = 0;  ///< required mean on the ceiling, lx (0: none)
  double targetWallCeilingUniformity = 0;  ///< the row's U0 on walls and ceiling (informative, not checked)
  SurfaceResult walls;    ///< the room's walls (computed only when asked for)
  SurfaceResult ceiling;  ///< the room's ceiling
  bool wallsChecked = false;    ///< the wall requirement is part of the verdict
  bool ceilingChecked = false;  ///< the ceiling requirement is part of the verdict
  bool passWorkPlane = false;   ///< Em ≥ target Em and U0 ≥ target U0 on the work plane
  bool passWalls = true;        ///< walls meet their requirement (true when not checked)
  bool passCeiling = true;      ///< ceiling meets its requirement (true when not checked)
  bool pass = false;             ///< passWorkPlane and passWalls and passCeiling
};

/// The requirement of a room: its type's row (or the fallback), with the room's overrides.
RoomResult requirementFor(const Room& room);

/// Statistics of a room's grid from computed (initial) illuminances at its points, in lx.
RoomResult evaluateRoom(const Scene& scene, const CalcGrid& grid, std::span<const double> illuminance,
                        const Settings& settings);

/// Adds the wall and ceiling results to `result` and updates the verdict. A surface is checked
/// (its mean illuminance against the requirement) when the EN 12464-1:2021 edition is selected
/// (settings.gridRule), the room has a requirement for it (> 0 lx) and the surface was computed.
/// Its uniformity is reported, not checked.
void applySurfaceResults(RoomResult& result, const SurfaceResult& walls, const SurfaceResult& ceiling,
                         const Settings& settings);

/// `result` judged again against `room`'s requirement as it is now (after its target was
/// edited): the targets, the table row and every verdict are set again; the statistics (Em,
/// Emin, Emax, U0, walls and ceiling) are kept, since they do not depend on the targets.
void rejudgeRoom(RoomResult& result, const Room& room, const Settings& settings);

}  // namespace luxplan::compliance
