// SPDX-License-Identifier: MIT
#include "room_observers.h"

#include <fmt/format.h>

#include <cmath>

#include "luxplan/core/limits.h"

namespace luxplan::io::detail {

void readObserverFields(const JsonObject& entry, Room& room, double metresPerUnit,
                        Diagnostics& diagnostics) {
  RoomCalculation& calc = room.calculation;
  if (entry.has("eye_height")) {
    calc.eyeHeight = entry.number("eye_height") * metresPerUnit;
    if (!(*calc.eyeHeight > 0) || *calc.eyeHeight >= room.height)
      entry.fail(
          fmt::format("the eye height must lie between the floor and the ceiling ({:g} m above it)",
                      room.height),
          "eye_height");
  }
  // A project's list replaces its model's (a plan's) list rather than adding to it.
  if (entry.has("glare_observers")) calc.observers.clear();
  entry.forEachObject("glare_observers", [&](const JsonObject& o) {
    NamedObserver named;
    named.name = o.string("name");
    const nlohmann::json& at = o.raw("at");
    if (!at.is_array() || at.size() != 2) o.fail("expected a point [x, y]", "at");
    for (std::size_t i = 0; i < 2; ++i) {
      if (!at[i].is_number() || !std::isfinite(at[i].get<double>()) ||
          std::abs(at[i].get<double>() * metresPerUnit) > limits::kCoordinateM)
        o.fail("expected a finite coordinate", "at/" + std::to_string(i));
      named.at[static_cast<int>(i)] = at[i].get<double>() * metresPerUnit;
    }
    if (!contains(room.footprint, named.at))
      o.fail(fmt::format("({:g}, {:g}) m is not inside room \"{}\"", named.at.x(), named.at.y(),
                         room.name),
             "at");
    if (o.has("view_deg")) named.viewDeg = o.numberIn("view_deg", -360, 360);
    calc.observers.push_back(std::move(named));
    o.finish(diagnostics);
  });
}

}  // namespace luxplan::io::detail
