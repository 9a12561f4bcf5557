// SPDX-License-Identifier: MIT
#include "luxplan/compliance/grid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "luxplan/core/error.h"

namespace luxplan::compliance {

const char* toString(GridRule rule) {
  return rule == GridRule::En12464_2011 ? "EN12464-1:2011" : "EN12464-1:2021";
}

std::optional<GridRule> parseGridRule(const std::string& text) {
  if (text == "EN12464-1:2021" || text == "2021") return GridRule::En12464_2021;
  if (text == "EN12464-1:2011" || text == "2011") return GridRule::En12464_2011;
  return std::nullopt;
}

double gridSpacing(double dimension) {
  return std::min(10.0, 0.2 * std::pow(5.0, std::log10(dimension)));
}

int gridPointCount(double length, double spacing, GridRule rule) {
  const double ratio = length / spacing;
  // A tiny tolerance keeps 5.0000000001 from becoming 6 under the rounding-up rule.
  const double n = rule == GridRule::En12464_2011 ? std::ceil(ratio - 1e-9) : std::round(ratio);
  return std::max(1, static_cast<int>(n));
}

double gridDimension(double sideA, double sideB) {
  const double longer = std::max(sideA, sideB);
  const double shorter = std::min(sideA, sideB);
  return longer >= 2 * shorter ? shorter : longer;
}

std::size_t CalcGrid::dropPoints(std::span<const std::uint8_t> drop) {
  LUXPLAN_CHECK(drop.size() == points.size());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (drop[i]) continue;
    points[kept] = points[i];
    cells[kept] = cells[i];
    ++kept;
  }
  const std::size_t dropped = points.size() - kept;
  points.resize(kept);
  cells.resize(kept);
  return dropped;
}

void CalcGrid::excludeInsideFurniture(std::span<const std::uint8_t> drop) {
  excludedInsideFurniture += dropPoints(drop);
}

void CalcGrid::excludeUnlit(std::span<const std::uint8_t> drop) {
  excludedUnlit += dropPoints(drop);
}

CalcGrid makeGrid(const Scene& scene, int room, const Settings& settings,
                  Diagnostics& diagnostics) {
  const Room& r = scene.rooms.at(static_cast<std::size_t>(room));
  const Polygon2& outline = r.footprint;
  CalcGrid grid;
  grid.room = room;
  const double workPlane = r.calculation.workPlaneHeight.value_or(settings.workPlaneHeight);
  grid.workPlaneZ = r.floorZ + workPlane;
  if (r.height > 0 && workPlane >= r.height)
    diagnostics.warn(
        fmt::format("room \"{}\": the work plane ({:.2f} m) is at or above the ceiling ({:.2f} m); "
                    "lower the work-plane height (the project's or the room's workplane_height)",
                    r.name, workPlane, r.height));

  // Axes along the longest edge, so rotated rectangular rooms get rectangular grids.
  std::size_t longest = 0;
  for (std::size_t i = 0; i < outline.size(); ++i)
    if ((outline[(i + 1) % outline.size()] - outline[i]).norm() >
        (outline[(longest + 1) % outline.size()] - outline[longest]).norm())
      longest = i;
  grid.axisU = (outline[(longest + 1) % outline.size()] - outline[longest]).normalized();
  grid.axisV = Vec2(-grid.axisU.y(), grid.axisU.x());
  double minU = std::numeric_limits<double>::max(), maxU = -minU, minV = minU, maxV = -minU;
  for (const Vec2& p : outline) {
    minU = std::min(minU, p.dot(grid.axisU));
    maxU = std::max(maxU, p.dot(grid.axisU));
    minV = std::min(minV, p.dot(grid.axisV));
    maxV = std::max(maxV, p.dot(grid.axisV));
  }
  double border = r.calculation.borderZone.value_or(settings.borderZone);
  const double smaller = std::min(maxU - minU, maxV - minV);
  if (2 * border > 0.5 * smaller) {
    const double reduced = 0.25 * smaller;
    diagnostics.warn(
        fmt::format("room \"{}\": border zone {:.2f} m leaves too little of a {:.2f} m "
                    "wide room; {:.2f} m is used",
                    r.name, border, smaller, reduced));
    border = reduced;
  }
  grid.borderZone = border;
  grid.lengthU = maxU - minU - 2 * border;
  grid.lengthV = maxV - minV - 2 * border;
  grid.origin = (minU + border) * grid.axisU + (minV + border) * grid.axisV;
  grid.dimension = gridDimension(grid.lengthU, grid.lengthV);
  grid.maxSpacing = r.calculation.gridSpacing.value_or(
      settings.gridSpacing.value_or(gridSpacing(grid.dimension)));
  grid.countU = gridPointCount(grid.lengthU, grid.maxSpacing, settings.gridRule);
  grid.countV = gridPointCount(grid.lengthV, grid.maxSpacing, settings.gridRule);
  grid.spacingU = grid.lengthU / grid.countU;
  grid.spacingV = grid.lengthV / grid.countV;

  for (int iv = 0; iv < grid.countV; ++iv) {
    for (int iu = 0; iu < grid.countU; ++iu) {
      const Vec2 p = grid.origin + (iu + 0.5) * grid.spacingU * grid.axisU +
                     (iv + 0.5) * grid.spacingV * grid.axisV;
      if (!contains(outline, p)) continue;
      if (distanceToBoundary(outline, p) < border - 1e-9) continue;
      grid.points.emplace_back(p.x(), p.y(), grid.workPlaneZ);
      grid.cells.push_back({iu, iv});
    }
  }
  if (grid.points.empty())
    diagnostics.warn(
        fmt::format("room \"{}\": no calculation point lies inside its footprint", r.name));
  return grid;
}

}  // namespace luxplan::compliance
