// SPDX-License-Identifier: MIT
// Floor-plan JSON (*.plan.json) import: rooms as polygons, walls, openings and furniture,
// turned into 3D interior geometry. The format is documented in docs/plan-format.md.
#pragma once

#include <filesystem>

#include "luxplan/core/diagnostics.h"
#include "luxplan/core/scene.h"

namespace luxplan::io {

/// Reads a floor plan and generates walls, floors, ceilings, reveals of openings, door leaves,
/// glazing and furniture, with every room. Throws luxplan::Error naming the file and the JSON
/// pointer of the offending value.
Scene readPlan(const std::filesystem::path& file, Diagnostics& diagnostics);

}  // namespace luxplan::io
