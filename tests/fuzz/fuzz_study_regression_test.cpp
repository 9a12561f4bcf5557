// SPDX-License-Identifier: MIT
// The saved inputs of the probes CSV fuzz target, replayed.
#include <gtest/gtest.h>

#include "fuzz_probes.h"
#include "replay.h"

namespace luxplan::fuzz {
namespace {

TEST(FuzzReplay, ProbesSavedInputsReturnNormally) { replaySavedInputs("probes", &fuzzProbes); }

}  // namespace
}  // namespace luxplan::fuzz
