// SPDX-License-Identifier: MIT
#include "luxplan/core/version.h"

namespace luxplan {

const char* version() { return LUXPLAN_VERSION; }

}  // namespace luxplan
