// SPDX-License-Identifier: MIT
// The glare observer fields a room entry may carry, in a project file and in a plan: read in
// one place so both formats take the same keys with the same checks. Internal to io.
#pragma once

#include "luxplan/core/diagnostics.h"
#include "luxplan/core/scene.h"
#include "luxplan/io/json_file.h"

namespace luxplan::io::detail {

/// Reads "eye_height" (the observers' eyes above the floor, below the ceiling) and
/// "glare_observers" ([{"name", "at": [x, y], "view_deg"}], each inside the room's footprint)
/// of `entry` into `room`, whose footprint and height are set. Lengths are in the entry's unit,
/// `metresPerUnit` m each.
void readObserverFields(const JsonObject& entry, Room& room, double metresPerUnit,
                        Diagnostics& diagnostics);

}  // namespace luxplan::io::detail
