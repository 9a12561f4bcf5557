// SPDX-License-Identifier: MIT
#include "luxplan/compliance/statistics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "luxplan/core/error.h"
#include "luxplan/photometry/luminaire.h"

namespace luxplan::compliance {

RoomResult requirementFor(const Room& room) {
  RoomResult result;
  if (auto row = findRequirement(room.type)) {
    result.requirement = *row;
  } else {
    result.requirement = fallbackRequirement();
    result.requirementFromFallback = true;
  }
  result.targetIlluminance =
      room.calculation.targetIlluminance.value_or(result.requirement.maintainedIlluminance);
  result.targetUniformity =
      room.calculation.targetUniformity.value_or(result.requirement.uniformity);
  result.targetWallIlluminance = room.calculation.targetWallIlluminance.value_or(
      result.requirement.wallIlluminance.value_or(0));
  result.targetCeilingIlluminance = room.calculation.targetCeilingIlluminance.value_or(
      result.requirement.ceilingIlluminance.value_or(0));
  result.targetWallCeilingUniformity = result.requirement.wallCeilingUniformity.value_or(0);
  result.colourRendering.required = room.calculation.targetColourRendering
                                        ? room.calculation.targetColourRendering
                                        : result.requirement.colourRendering;
  if (result.colourRendering.required && *result.colourRendering.required <= 0)
    result.colourRendering.required.reset();
  result.targetUgrLimit = room.calculation.targetUgrLimit ? room.calculation.targetUgrLimit
                                                          : result.requirement.ugrLimit;
  if (result.targetUgrLimit && *result.targetUgrLimit <= 0) result.targetUgrLimit.reset();
  return result;
}

const char* toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::Pass:
      return "pass";
    case Verdict::Fail:
      return "fail";
    case Verdict::Unknown:
      return "unknown";
    case Verdict::NotRequired:
      return "not required";
  }
  return "unknown";
}

namespace {

Verdict judge(const ColourRendering& c) {
  if (!c.required) return Verdict::NotRequired;
  if (c.lowest && *c.lowest < *c.required) return Verdict::Fail;
  if (c.luminaires == 0 || c.unknown > 0) return Verdict::Unknown;
  return Verdict::Pass;
}

}  // namespace

ColourRendering colourRenderingOf(const Scene& scene, int room, std::optional<double> required) {
  ColourRendering c;
  c.required = required;
  for (const Luminaire& l : scene.luminaires) {
    if (scene.roomHolding(l.position) != room) continue;
    ++c.luminaires;
    if (const std::optional<double> ra = photometry::colourRendering(l))
      c.lowest = c.lowest ? std::min(*c.lowest, *ra) : *ra;
    else
      ++c.unknown;
  }
  c.verdict = judge(c);
  return c;
}

namespace {

// Every checked requirement: the work plane, walls and ceiling, and Ra and UGR unless they fail
// (an unknown one is shown as such, and does not fail the room).
bool passes(const RoomResult& r) {
  return r.passWorkPlane && r.passWalls && r.passCeiling &&
         r.colourRendering.verdict != Verdict::Fail && r.glare.verdict != Verdict::Fail &&
         r.cylindrical.verdict != Verdict::Fail;
}

// Em and U0 on the work plane against the targets.
bool workPlanePasses(const RoomResult& r) {
  return r.pointCount > 0 && r.average >= r.targetIlluminance && r.uniformity >= r.targetUniformity;
}

}  // namespace

RoomResult evaluateRoom(const Scene& scene, const CalcGrid& grid,
                        std::span<const double> illuminance, const Settings& settings) {
  LUXPLAN_CHECK(illuminance.size() == grid.points.size());
  const Room& room = scene.rooms.at(static_cast<std::size_t>(grid.room));
  RoomResult result = requirementFor(room);
  result.room = grid.room;
  result.areaM2 = std::abs(signedArea(room.footprint));
  result.pointCount = illuminance.size();
  if (!illuminance.empty()) {
    // Every grid cell has the same area, so the area-weighted mean is the plain mean.
    double sum = 0;
    for (double e : illuminance) sum += e;
    const double mf = settings.maintenanceFactor;
    result.average = mf * sum / static_cast<double>(illuminance.size());
    result.minimum = mf * *std::min_element(illuminance.begin(), illuminance.end());
    result.maximum = mf * *std::max_element(illuminance.begin(), illuminance.end());
    result.uniformity = result.average > 0 ? result.minimum / result.average : 0;
  }
  result.passWorkPlane = workPlanePasses(result);
  result.colourRendering = colourRenderingOf(scene, grid.room, result.colourRendering.required);
  result.pass = passes(result);
  return result;
}

void rejudgeRoom(RoomResult& result, const Room& room, const Settings& settings) {
  RoomResult judged = requirementFor(room);
  judged.room = result.room;
  judged.areaM2 = result.areaM2;
  judged.pointCount = result.pointCount;
  judged.average = result.average;
  judged.minimum = result.minimum;
  judged.maximum = result.maximum;
  judged.uniformity = result.uniformity;
  judged.passWorkPlane = workPlanePasses(judged);
  // The luminaires' Ra stays; the requirement may have changed.
  const std::optional<double> required = judged.colourRendering.required;
  judged.colourRendering = result.colourRendering;
  judged.colourRendering.required = required;
  judged.colourRendering.verdict = judge(judged.colourRendering);
  // The observers' values stay; the limit and the Ēz target may have changed.
  judged.glare = result.glare;
  judged.glare.limit = judged.targetUgrLimit;
  judged.glare.verdict = glareVerdict(judged.glare);
  judged.cylindrical = result.cylindrical;
  judged.cylindrical.target = room.calculation.targetCylindrical;
  judged.cylindrical.verdict = cylindricalVerdict(judged.cylindrical);
  judged.pass = passes(judged);
  if (result.walls.computed || result.ceiling.computed)
    applySurfaceResults(judged, result.walls, result.ceiling, settings);
  result = std::move(judged);
}

void applySurfaceResults(RoomResult& result, const SurfaceResult& walls,
                         const SurfaceResult& ceiling, const Settings& settings) {
  result.walls = walls;
  result.ceiling = ceiling;
  const bool edition2021 = settings.gridRule == GridRule::En12464_2021;
  result.wallsChecked = edition2021 && result.targetWallIlluminance > 0 && walls.computed;
  result.ceilingChecked = edition2021 && result.targetCeilingIlluminance > 0 && ceiling.computed;
  // The mean is checked; U0 on walls and ceiling is informative: its minimum depends on how finely
  // the surfaces are sampled (0.3 m patches see the strips that desks and shelves shade).
  result.passWalls = !result.wallsChecked || walls.average >= result.targetWallIlluminance;
  result.passCeiling = !result.ceilingChecked || ceiling.average >= result.targetCeilingIlluminance;
  result.pass = passes(result);
}

void applyGlare(RoomResult& result, RoomGlare glare, CylindricalIlluminance cylindrical) {
  result.glare = std::move(glare);
  result.cylindrical = cylindrical;
  result.pass = passes(result);
}

std::vector<std::string> failures(const RoomResult& r) {
  std::vector<std::string> out;
  if (r.pointCount == 0) out.push_back("no grid point");
  if (r.pointCount > 0 && r.average < r.targetIlluminance)
    out.push_back(fmt::format("Em {:.0f} of {:.0f} lx", r.average, r.targetIlluminance));
  if (r.pointCount > 0 && r.uniformity < r.targetUniformity)
    out.push_back(fmt::format("U0 {:.2f} of {:.2f}", r.uniformity, r.targetUniformity));
  if (!r.passWalls)
    out.push_back(
        fmt::format("walls {:.0f} of {:.0f} lx", r.walls.average, r.targetWallIlluminance));
  if (!r.passCeiling)
    out.push_back(
        fmt::format("ceiling {:.0f} of {:.0f} lx", r.ceiling.average, r.targetCeilingIlluminance));
  if (r.colourRendering.verdict == Verdict::Fail && r.colourRendering.lowest &&
      r.colourRendering.required)
    out.push_back(fmt::format("Ra {:.0f} under {:.0f}", *r.colourRendering.lowest,
                              *r.colourRendering.required));
  if (r.glare.verdict == Verdict::Fail && r.glare.maximum && r.glare.limit)
    out.push_back(fmt::format("UGR {:.1f} over {:.0f}", *r.glare.maximum, *r.glare.limit));
  if (r.cylindrical.verdict == Verdict::Fail && r.cylindrical.target)
    out.push_back(fmt::format("Ez {:.0f} of {:.0f} lx", r.cylindrical.mean, *r.cylindrical.target));
  return out;
}

bool failsOnLight(const RoomResult& r) {
  return !r.passWorkPlane || !r.passWalls || !r.passCeiling || r.glare.verdict == Verdict::Fail ||
         r.cylindrical.verdict == Verdict::Fail;
}

}  // namespace luxplan::compliance
