// SPDX-License-Identifier: MIT
// Wavefront OBJ + MTL import.
#pragma once

#include <filesystem>

#include "luxplan/core/diagnostics.h"
#include "luxplan/core/scene.h"

namespace luxplan::io {

/// Length unit of an OBJ file (OBJ carries none).
enum class LengthUnit { Millimetre, Centimetre, Metre, Foot };
/// Metres per unit.
double metresPer(LengthUnit unit);
/// Parses "mm", "cm", "m", "ft"; throws luxplan::Error naming `context` otherwise.
LengthUnit parseLengthUnit(const std::string& text, const std::string& context);

struct ObjOptions {
  LengthUnit unit = LengthUnit::Metre;
  /// True when the file's y axis is up (the OBJ convention of most modelling tools); it is
  /// turned to luxplan's z up by (x, y, z) -> (x, -z, y).
  bool yUp = true;
};

/// Reads an OBJ file and the MTL libraries it names. Groups and objects become source elements;
/// `usemtl` materials give reflectance ρ = 0.2126 R + 0.7152 G + 0.0722 B from Kd; polygons are
/// triangulated; roles come from the face normal (up: floor, down: ceiling, else wall) unless a
/// group or material name says (door, glass/window, furniture ...). The scene has no rooms.
/// Errors (bad indices, unreadable numbers) throw luxplan::Error with file:line; degenerate faces,
/// a missing MTL or unknown material are warnings.
Scene readObj(const std::filesystem::path& file, const ObjOptions& options,
              Diagnostics& diagnostics);

}  // namespace luxplan::io
