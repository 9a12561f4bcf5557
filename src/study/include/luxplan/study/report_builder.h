// SPDX-License-Identifier: MIT
// Fills the report model from an analysis: the one place where analysis results become report data.
#pragma once

#include <string>

#include "luxplan/core/diagnostics.h"
#include "luxplan/io/project.h"
#include "luxplan/report/model.h"
#include "luxplan/study/analysis.h"

namespace luxplan::study {

/// What the report says about how the numbers were made, beyond the project and the result.
struct ReportContext {
  std::string command;  ///< "analyze" or "design"
  bool interreflections = true;
  transport::RadiositySettings radiosity;
  std::string part;  ///< the part of the building analysed (describe()); empty: the whole
};

/// The report of `result` for `project` (whose scene holds the luminaires analysed).
report::Report buildReport(const io::Project& project, const AnalysisResult& result,
                           const ReportContext& context, const Diagnostics& diagnostics);

/// The date of the calculation, YYYY-MM-DD in UTC; SOURCE_DATE_EPOCH (seconds) when set, so
/// that a report can be reproduced byte for byte.
std::string reportDate();

}  // namespace luxplan::study
