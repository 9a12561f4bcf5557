// SPDX-License-Identifier: MIT
// The libFuzzer binary fuzz_<target>: CMake names the entry in LUXPLAN_FUZZ_ENTRY.
#include "fuzz_probes.h"
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return luxplan::fuzz::LUXPLAN_FUZZ_ENTRY(data, size);
}
