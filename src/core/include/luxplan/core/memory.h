// SPDX-License-Identifier: MIT
// Handing freed memory back to the system.
#pragma once

namespace luxplan {

/// Returns the allocator's free memory to the system. glibc keeps freed memory for reuse, so a
/// stage that frees a large working set while it allocates its result (the low-rank builder
/// copying its blocks out) counts both in the process's resident size; called as it goes, the
/// peak is what is live. Called where a stage has freed much and the next allocates anew (the
/// operator built, a design's forward check begun); each call walks the allocator's free lists
/// (the office floor's design 1.4 % slower in all, 15 % lower peak). A no-op on other C
/// libraries.
void releaseFreedMemory();

}  // namespace luxplan
