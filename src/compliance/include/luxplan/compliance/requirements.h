// SPDX-License-Identifier: MIT
// Lighting requirements per room type (data/requirements/en12464-1.json, compiled in).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace luxplan::compliance {

/// One row of the requirements table.
struct Requirement {
  std::string type;  ///< room type key ("office", "corridor", "residential.kitchen")
  std::string task;  ///< the task or activity the row is for
  double maintainedIlluminance = 0;  ///< required Em on the task area, lx
  double uniformity = 0;             ///< required U0 = Emin / Em
  std::optional<double>
      ugrLimit;  ///< UGR_L (checked against the rooms' CIE 117 rating, docs/glare.md)
  std::optional<double> colourRendering;  ///< minimum Ra of the luminaires (checked)
  bool withinStandard = true;             ///< false for guidance values outside EN 12464-1's scope
  std::string reference;  ///< where the row comes from (standard, edition, table/ref. no.)
  std::optional<double> wallIlluminance;  ///< required mean maintained illuminance on the walls, lx
  std::optional<double>
      ceilingIlluminance;  ///< required mean maintained illuminance on the ceiling, lx
  std::optional<double> wallCeilingUniformity;  ///< U0 on walls and ceiling (informative here)
  std::string wallCeilingReference;             ///< where the wall and ceiling values come from
};

/// The compiled-in table.
const std::vector<Requirement>& requirementsTable();
/// The row for `type`, or nullopt when the table has none.
std::optional<Requirement> findRequirement(const std::string& type);
/// The row applied to rooms whose type is unknown or unspecified.
const Requirement& fallbackRequirement();

}  // namespace luxplan::compliance
