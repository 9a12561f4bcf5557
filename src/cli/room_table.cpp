// SPDX-License-Identifier: MIT
#include "room_table.h"

#include <fmt/format.h>

#include "luxplan/photometry/ugr.h"
#include "terminal.h"

namespace luxplan::cli {

std::string roomTableText(const Scene& scene, const study::AnalysisResult& result) {
  // Mean wall / ceiling lx where the room has a requirement for them, with the target.
  auto surfaces = [](const compliance::RoomResult& r) -> std::string {
    if (r.targetWallIlluminance <= 0 && r.targetCeilingIlluminance <= 0) return "-";
    auto one = [](const compliance::SurfaceResult& s, bool checked, bool pass) {
      if (!s.computed) return std::string("-");
      return fmt::format("{:.0f}{}", s.average, checked && !pass ? "!" : "");
    };
    return one(r.walls, r.wallsChecked, r.passWalls) + "/" +
           one(r.ceiling, r.ceilingChecked, r.passCeiling);
  };
  // Ra: lowest / required, "?" for a luminaire that gives none, "-" where none is required.
  auto colourRendering = [](const compliance::ColourRendering& c) -> std::string {
    if (!c.required) return "-";
    const std::string lowest = c.unknown > 0 || !c.lowest ? "?" : fmt::format("{:.0f}", *c.lowest);
    if (c.verdict == compliance::Verdict::Fail)
      return fmt::format("{:.0f}/{:.0f}!", *c.lowest, *c.required);
    return fmt::format("{}/{:.0f}", lowest, *c.required);
  };
  // UGR: max / limit, "<10" under 10, "?" where it cannot be rated, "-" where none is required.
  auto glare = [](const compliance::RoomGlare& g) -> std::string {
    if (!g.limit) return "-";
    if (!g.maximum) return fmt::format("?/{:.0f}", *g.limit);
    return fmt::format("{}/{:.0f}{}", photometry::formatUgr(*g.maximum), *g.limit,
                       g.verdict == compliance::Verdict::Fail ? "!" : "");
  };
  Table table({"room", "area m²", "Em lx", "Emin lx", "Emax lx", "U0", "target Em", "target U0",
               "walls/ceiling lx", "Ra", "UGR", "verdict"});
  for (const auto& r : result.rooms) {
    const Room& room = scene.rooms[static_cast<std::size_t>(r.room)];
    table.addRow({room.label(), fmt::format("{:.1f}", r.areaM2), fmt::format("{:.0f}", r.average),
                  fmt::format("{:.0f}", r.minimum), fmt::format("{:.0f}", r.maximum),
                  fmt::format("{:.2f}", r.uniformity), fmt::format("{:.0f}", r.targetIlluminance),
                  fmt::format("{:.2f}", r.targetUniformity), surfaces(r),
                  colourRendering(r.colourRendering), glare(r.glare), r.pass ? "pass" : "FAIL"});
  }
  return table.render();
}

}  // namespace luxplan::cli
