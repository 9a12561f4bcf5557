// SPDX-License-Identifier: MIT
// The report's numbers as JSON and CSV: the same values the PDF shows, unrounded.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "luxplan/report/model.h"

namespace luxplan::report {

/// One room as JSON: the keys `luxplan analyze --json` writes per room (name, storey, type,
/// area_m2, points, Em_lx, Emin_lx, Emax_lx, U0, target_Em_lx, target_U0, pass, requirement,
/// grid, walls, ceiling, ...). With `withPoints`, grid.points_xyz_E lists [x, y, z, E_lx] of every
/// grid point (m, maintained lx).
nlohmann::json roomJson(const RoomResult& room, bool withPoints);

/// The whole report as JSON: project, settings, rooms (with their points), luminaires,
/// luminaire types, warnings and the overall verdict.
nlohmann::json reportJson(const Report& report);

/// One row per room (header first): the summary numbers of the PDF, unrounded.
std::string roomsCsv(const Report& report);

/// One row per work-plane grid point: room, iu, iv, x, y, z (m), E_lx (maintained).
std::string pointsCsv(const Report& report);

}  // namespace luxplan::report
