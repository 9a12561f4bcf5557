// SPDX-License-Identifier: MIT
// The false-colour plan of a room's work-plane grid with isolux lines, outline, furniture,
// luminaires, a colour scale in lx and a scale bar.
#pragma once

#include <QColor>
#include <vector>

#include "luxplan/report/model.h"
#include "page_writer.h"

namespace luxplan::report::detail {

/// The false colour of `e` lx on a scale from 0 to `top` lx.
QColor falseColour(double e, double top);

/// Draws the plan of `room` into the box (x, y, w, h) in mm of the current page; `luminaires` is
/// the report's whole layout (those listed in room.luminaireIds are drawn). Returns the height
/// in mm actually used.
double drawRoomPlan(PageWriter& page, const RoomResult& room,
                    const std::vector<Luminaire>& luminaires, double x, double y, double w,
                    double h);

}  // namespace luxplan::report::detail
