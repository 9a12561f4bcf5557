// SPDX-License-Identifier: MIT
// The per-room table `analyze` and `design` print.
#pragma once

#include <string>

#include "luxplan/study/analysis.h"

namespace luxplan::cli {

/// The per-room table `analyze` prints: area, Em, Emin, Emax, U0, targets, verdict.
std::string roomTableText(const Scene& scene, const study::AnalysisResult& result);

}  // namespace luxplan::cli
