// SPDX-License-Identifier: MIT
// Handing freed memory back to the system.
#pragma once

namespace luxplan {

/// Returns the allocator's free memory to the system. glibc keeps freed memory for reuse, so a
/// stage that frees a large working set while it allocates its result (the low-rank builder
/// copying its blocks out) counts both in the process's resident size; called as it goes, the
/// peak is what is live. A no-op on other C libraries. Called after the radiosity walks too, it
/// raised the 99-room design's peak (3.22 → 3.79 GB, one run each), so it is not sprinkled.
void releaseFreedMemory();

}  // namespace luxplan
