// SPDX-License-Identifier: MIT
// A small report with known numbers: two rooms on a regular grid, one of them failing.
#pragma once

#include <string>

#include "luxplan/report/model.h"

namespace luxplan::report::testing {

/// Room "Office A" passes (Em 550 lx on a field E = 400 + 50 x), "Store B" fails its Em.
Report sampleReport();

/// Output of `command` (stdout); empty when it cannot run.
std::string runCommand(const std::string& command);

}  // namespace luxplan::report::testing
