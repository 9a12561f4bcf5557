// SPDX-License-Identifier: MIT
// Qt needs a QGuiApplication for fonts; a command-line program has none, and no display.
#pragma once

namespace luxplan::report::detail {

/// Makes sure a QGuiApplication exists: sets QT_QPA_PLATFORM=offscreen when unset and creates
/// one (kept for the life of the process) when the program has none.
void ensureGuiApplication();

}  // namespace luxplan::report::detail
