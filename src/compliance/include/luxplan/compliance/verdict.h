// SPDX-License-Identifier: MIT
// The verdict on one requirement of a room.
#pragma once

namespace luxplan::compliance {

enum class Verdict {
  Pass,
  Fail,
  Unknown,      ///< the inputs do not determine it (a file gives no Ra): shown, never a pass
  NotRequired,  ///< the requirement has no value for it
};
const char* toString(Verdict verdict);

}  // namespace luxplan::compliance
