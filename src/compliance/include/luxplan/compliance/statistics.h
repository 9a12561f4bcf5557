// SPDX-License-Identifier: MIT
// Per-room illuminance statistics against the room's requirement.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "luxplan/compliance/glare.h"
#include "luxplan/compliance/grid.h"
#include "luxplan/compliance/requirements.h"
#include "luxplan/compliance/surfaces.h"
#include "luxplan/compliance/verdict.h"

namespace luxplan::compliance {

/// Colour rendering of a room's luminaires against the required minimum Ra.
struct ColourRendering {
  std::optional<double> required;  ///< minimum Ra (the table row or the room's override)
  std::optional<double> lowest;    ///< the lowest Ra of the room's luminaires that give one
  int luminaires = 0;              ///< luminaires in the room
  int unknown = 0;                 ///< of them, how many give no Ra
  /// Fail when any luminaire is below the minimum; Unknown when none is below but one gives
  /// no Ra, or the room has no luminaire of its own; Pass otherwise.
  Verdict verdict = Verdict::NotRequired;
};

/// The Ra facts of the luminaires `scene` holds in `room` (Scene::roomHolding), judged against
/// `required`.
ColourRendering colourRenderingOf(const Scene& scene, int room, std::optional<double> required);

/// A room's result; all illuminances are maintained values (computed × maintenance factor), lx.
struct RoomResult {
  int room = -1;
  double areaM2 = 0;  ///< footprint area, m²
  std::size_t pointCount = 0;
  double average = 0;            ///< Em (Eavg over the grid), lx
  double minimum = 0;            ///< Emin, lx
  double maximum = 0;            ///< Emax, lx
  double uniformity = 0;         ///< U0 = Emin / Em (0 when Em is 0)
  double targetIlluminance = 0;  ///< required Em, lx
  double targetUniformity = 0;   ///< required U0
  Requirement requirement;       ///< the table row used (targets may be overridden by the room)
  bool requirementFromFallback = false;  ///< the room's type was unknown
  double targetWallIlluminance = 0;      ///< required mean on the walls, lx (0: none)
  double targetCeilingIlluminance = 0;   ///< required mean on the ceiling, lx (0: none)
  double targetWallCeilingUniformity =
      0;                        ///< the row's U0 on walls and ceiling (informative, not checked)
  SurfaceResult walls;          ///< the room's walls (computed only when asked for)
  SurfaceResult ceiling;        ///< the room's ceiling
  bool wallsChecked = false;    ///< the wall requirement is part of the verdict
  bool ceilingChecked = false;  ///< the ceiling requirement is part of the verdict
  bool passWorkPlane = false;   ///< Em ≥ target Em and U0 ≥ target U0 on the work plane
  bool passWalls = true;        ///< walls meet their requirement (true when not checked)
  bool passCeiling = true;      ///< ceiling meets its requirement (true when not checked)
  ColourRendering colourRendering;       ///< Ra; its verdict Fail fails the room, Unknown does not
  std::optional<double> targetUgrLimit;  ///< UGR_L (the row's, or the room's override)
  RoomGlare glare;  ///< UGR by the observer method (set by the analysis); Fail fails the room
  CylindricalIlluminance
      cylindrical;    ///< Ēz and modelling at the observers' eyes (set by the analysis)
  bool pass = false;  ///< passWorkPlane, passWalls, passCeiling and Ra not failing
};

/// The requirement of a room: its type's row (or the fallback), with the room's overrides.
RoomResult requirementFor(const Room& room);

/// Statistics of a room's grid from computed (initial) illuminances at its points, in lx.
RoomResult evaluateRoom(const Scene& scene, const CalcGrid& grid,
                        std::span<const double> illuminance, const Settings& settings);

/// Adds the wall and ceiling results to `result` and updates the verdict. A surface is checked
/// (its mean illuminance against the requirement) when the EN 12464-1:2021 edition is selected
/// (settings.gridRule), the room has a requirement for it (> 0 lx) and the surface was computed.
/// Its uniformity is reported, not checked.
void applySurfaceResults(RoomResult& result, const SurfaceResult& walls,
                         const SurfaceResult& ceiling, const Settings& settings);

/// Sets the room's glare and cylindrical illuminance (compliance/glare.h) and updates the verdict.
void applyGlare(RoomResult& result, RoomGlare glare, CylindricalIlluminance cylindrical);

/// `result` judged again against `room`'s requirement as it is now (after its target was
/// edited): the targets, the table row and every verdict are set again; the statistics (Em,
/// Emin, Emax, U0, walls and ceiling) are kept, since they do not depend on the targets.
void rejudgeRoom(RoomResult& result, const Room& room, const Settings& settings);

/// What a room fails, one phrase per requirement with the values ("Em 480 of 500 lx",
/// "UGR 21.3 over 19"); empty when it passes.
std::vector<std::string> failures(const RoomResult& result);

/// Whether a room fails on something more or other lights could mend: anything but Ra, which
/// only another luminaire changes.
bool failsOnLight(const RoomResult& result);

}  // namespace luxplan::compliance
