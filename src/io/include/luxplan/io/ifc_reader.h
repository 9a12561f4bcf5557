// SPDX-License-Identifier: MIT
// IFC import (IFC2X3 and IFC4, STEP physical files): body geometry with openings cut, surface
// roles by element class, storeys, and rooms from IfcSpace. Lengths in m, z up.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "luxplan/core/diagnostics.h"
#include "luxplan/core/scene.h"

namespace luxplan::io {

/// Choices the IFC file does not make.
struct IfcOptions {
  /// Leave door leaves out (doorways open) instead of closing each door opening with its leaf.
  bool openDoors = false;
};

/// What the reader found in the file besides the scene, for `luxplan info` and the tests.
struct IfcReport {
  std::string schema;           ///< FILE_SCHEMA ("IFC4", "IFC2X3")
  std::string lengthUnit;       ///< the file's length unit ("m", "mm", "foot")
  double metresPerUnit = 1.0;   ///< m per file length unit
  std::size_t entityCount = 0;  ///< entity instances in the file
  /// Products by IFC class ("IfcWallStandardCase" → 13), including spaces and openings.
  std::map<std::string, int> elementCounts;
  /// Representation items left out: "#1234 IFCADVANCEDBREP" (one per item).
  std::vector<std::string> unsupported;
  /// Per room (parallel to Scene::rooms): the floor area the file states in an
  /// IfcElementQuantity, m², and the quantity's name; nullopt when it states none.
  std::vector<std::optional<double>> declaredFloorArea;
  std::vector<std::string> declaredFloorAreaName;
  /// Per room: the floor area of its footprint polygon, m².
  std::vector<double> footprintArea;
  /// Per room: the area of its footprint grown to the centre lines of the walls around it, m²:
  /// each edge with a wall right outside moved out to the wall's centre line, the others kept
  /// (Revit's room area "at wall center"). nullopt when the grown outline crosses itself.
  std::vector<std::optional<double>> wallCentreArea;
  /// Per room: the floor area measured on the geometry by the rule the stated quantity follows,
  /// m²: the footprint's for the IFC base quantities (GrossFloorArea, NetFloorArea, ...), the
  /// wall centre area for 'GSA BIM Area'. nullopt when the file states no area, or the rule's
  /// outline crosses itself.
  std::vector<std::optional<double>> ruleArea;
  /// Per room: that rule, "space outline" or "wall centre"; empty when the file states no area.
  std::vector<std::string> ruleAreaName;
  double loadSeconds = 0;  ///< wall time of the whole import, s
};

/// Reads an IFC file. Throws luxplan::Error (file, line, #id) on malformed input; unsupported
/// representations, failed opening cuts and unknown room types become warnings.
Scene readIfc(const std::filesystem::path& file, const IfcOptions& options,
              Diagnostics& diagnostics, IfcReport* report = nullptr);

/// The requirements-table room type for an IFC space name ("Schlafzimmer", "Kitchen", ...), in
/// English or German; empty when no keyword matches.
std::string roomTypeFromName(const std::string& name);

}  // namespace luxplan::io
