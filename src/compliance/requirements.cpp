// SPDX-License-Identifier: MIT
#include "luxplan/compliance/requirements.h"

#include <nlohmann/json.hpp>

#include "luxplan/core/error.h"

namespace luxplan::compliance {
namespace detail {
extern const char* const kRequirementsJson;
}

namespace {
std::vector<Requirement> parseTable() {
  const auto root = nlohmann::json::parse(detail::kRequirementsJson);
  std::vector<Requirement> rows;
  for (const auto& row : root.at("rows")) {
    Requirement r;
    r.type = row.at("type").get<std::string>();
    r.task = row.at("task").get<std::string>();
    r.maintainedIlluminance = row.at("Em_lx").get<double>();
    r.uniformity = row.at("U0").get<double>();
    if (row.contains("UGR_L")) r.ugrLimit = row.at("UGR_L").get<double>();
    if (row.contains("Ra")) r.colourRendering = row.at("Ra").get<double>();
    r.withinStandard = row.value("within_standard", true);
    r.reference = row.at("source").get<std::string>();
    if (row.contains("E_wall_lx")) r.wallIlluminance = row.at("E_wall_lx").get<double>();
    if (row.contains("E_ceiling_lx")) r.ceilingIlluminance = row.at("E_ceiling_lx").get<double>();
    if (row.contains("U0_wall_ceiling"))
      r.wallCeilingUniformity = row.at("U0_wall_ceiling").get<double>();
    r.wallCeilingReference = row.value("source_wall_ceiling", std::string());
    rows.push_back(std::move(r));
  }
  return rows;
}
}  // namespace

const std::vector<Requirement>& requirementsTable() {
  static const std::vector<Requirement> table = parseTable();
  return table;
}

std::optional<Requirement> findRequirement(const std::string& type) {
  for (const Requirement& r : requirementsTable())
    if (r.type == type) return r;
  return std::nullopt;
}

const Requirement& fallbackRequirement() {
  static const Requirement fallback = [] {
    auto row = findRequirement("unspecified");
    LUXPLAN_CHECK(row.has_value());
    return *row;
  }();
  return fallback;
}

}  // namespace luxplan::compliance
