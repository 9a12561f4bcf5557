// SPDX-License-Identifier: MIT
// Calculation settings of the compliance check (EN 12464-1 work-plane grids, maintenance factor).
#pragma once

#include <optional>
#include <string>

namespace luxplan::compliance {

/// How many grid points a side gets (EN 12464-1 edition).
enum class GridRule {
  En12464_2021,  ///< points per side = d / p rounded to the nearest whole number
  En12464_2011,  ///< points per side = d / p rounded up
};
const char* toString(GridRule rule);
std::optional<GridRule> parseGridRule(const std::string& text);

/// Project-wide defaults; rooms override them through Room::calculation.
/// Where the glare observers of a room sit and look (compliance/glare.h).
struct GlareSettings {
  double eyeHeight = 1.2;  ///< above the floor, m (seated; 1.6 standing); a room may override it
  double spacing = 1.0;    ///< between observers, m (on the room's grid, inside its border zone)
  /// Between an eye's view directions, degrees: 90 looks along the room's four main axes, 15
  /// adds every 15° between them (Relux's finer step). Divides 90.
  double viewStepDeg = 90;
};

struct Settings {
  GridRule gridRule = GridRule::En12464_2021;
  double borderZone = 0.5;            ///< band along the walls excluded from the grid, m
  double workPlaneHeight = 0.80;      ///< above the floor, m
  double maintenanceFactor = 0.80;    ///< maintained / initial illuminance (0, 1]
  std::optional<double> gridSpacing;  ///< forced grid spacing for every room, m (unset: the rule)
  GlareSettings glare;                ///< UGR observers
};

}  // namespace luxplan::compliance
