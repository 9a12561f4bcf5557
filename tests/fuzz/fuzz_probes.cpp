// SPDX-License-Identifier: MIT
#include "fuzz_probes.h"

#include "luxplan/core/error.h"
#include "luxplan/study/analysis.h"
#include "scratch.h"

namespace luxplan::fuzz {

int fuzzProbes(const std::uint8_t* data, std::size_t size) {
  const auto path = writeScratch("fuzz.csv", {reinterpret_cast<const char*>(data), size});
  try {
    (void)study::readProbes(path);
  } catch (const luxplan::Error&) {
  }
  return 0;
}

}  // namespace luxplan::fuzz
