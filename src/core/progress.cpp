// SPDX-License-Identifier: MIT
#include "luxplan/core/progress.h"

namespace luxplan {

void Progress::report(std::string_view stage, double fraction) {
  if (m_sink) m_sink(stage, fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction));
}

Progress& Progress::none() {
  thread_local Progress silent;
  return silent;
}

}  // namespace luxplan
