// SPDX-License-Identifier: MIT
// Luminaire layouts: {"luminaires":[{"id","position","photometry","flux_lm","aim","spin_deg"}]}.
#pragma once

#include <filesystem>
#include <vector>

#include "luxplan/core/diagnostics.h"
#include "luxplan/core/scene.h"
#include "luxplan/io/json_file.h"

namespace luxplan::io {

/// Reads a luminaire file; photometry paths are relative to it.
std::vector<Luminaire> readLuminaireFile(const std::filesystem::path& file,
                                         Diagnostics& diagnostics);

/// Parses the luminaire array at `key` of `object`; photometry paths are relative to `baseDir`.
/// Each entry: id (string), position [x,y,z] in m, photometry ("isotropic", "lambertian" or an
/// .ies/.ldt path), flux_lm (required for the built-ins; rescales a measured photometry),
/// aim [x,y,z] (default straight down), spin_deg (default 0), power_w (default: the file's).
std::vector<Luminaire> parseLuminaires(const JsonObject& object, const std::string& key,
                                       const std::filesystem::path& baseDir,
                                       Diagnostics& diagnostics);

}  // namespace luxplan::io
