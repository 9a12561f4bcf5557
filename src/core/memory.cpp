// SPDX-License-Identifier: MIT
#include "luxplan/core/memory.h"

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
