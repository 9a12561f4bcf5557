// SPDX-License-Identifier: MIT
// The compliance report as an A4 PDF with vector text and drawings.
#pragma once

#include <string>

#include "luxplan/report/model.h"

namespace luxplan::report {

/// The PDF document (its bytes): cover, summary (one row per room, failing rooms marked FAIL in
/// red), one section per room (false-colour plan of the work-plane grid with isolux lines,
/// outline, furniture, luminaires, colour scale in lx, and its numbers), luminaire schedule and
/// calculation settings. Runs Qt headless (QT_QPA_PLATFORM=offscreen unless set) and creates a
/// QGuiApplication when the program has none. Numbers are rounded as printed: lx to 1 lx,
/// U0 to 0.01, areas to 0.1 m², power to 0.1 W.
std::string renderPdf(const Report& report);

}  // namespace luxplan::report
