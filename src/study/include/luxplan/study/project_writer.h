// SPDX-License-Identifier: MIT
// Writes a project back as a *.luxplan.json file that io::loadProject reads to the same study.
#pragma once

#include <filesystem>
#include <set>
#include <string>

#include "luxplan/io/project.h"

namespace luxplan::study {

/// The project file text for `project` saved as `file`: the geometry source, the luminaires
/// inline (photometry paths relative to `file`), every room's overrides (target Em in lx, target
/// U0, work plane, border and grid in m), and the settings. Rooms named in `declaredRooms` do
/// not come from the geometry and are written with their footprint, floor level and height.
/// With `withTargets` false the rooms' targets are left out (the state the light depends on).
std::string projectJson(const io::Project& project, const std::filesystem::path& file,
                        const std::set<std::string>& declaredRooms, bool withTargets = true);

/// The names of the rooms a project file declares itself (entries with a "polygon"), so that a
/// saved project declares them again; empty for other files or on any read error.
std::set<std::string> declaredRooms(const std::filesystem::path& file);

}  // namespace luxplan::study
