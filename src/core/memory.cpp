// SPDX-License-Identifier: MIT
#include "luxplan/core/memory.h"

// A C library header first: it is what defines __GLIBC__ (tested before any was included, the
// trim was compiled out and every call did nothing).
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace luxplan {

void releaseFreedMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace luxplan
