// SPDX-License-Identifier: MIT
// Every seed and every fixed crash of the core readers' fuzz targets, replayed.
#include <gtest/gtest.h>

#include "fuzz_targets.h"
#include "replay.h"

namespace luxplan::fuzz {
namespace {

class FuzzReplay : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, SavedInputsReturnNormally) {
  replaySavedInputs(GetParam().name, GetParam().entry);
}

INSTANTIATE_TEST_SUITE_P(Core, FuzzReplay,
                         ::testing::ValuesIn(coreTargets().begin(), coreTargets().end()),
                         [](const ::testing::TestParamInfo<Target>& param) {
                           return std::string(param.param.name);
                         });

}  // namespace
}  // namespace luxplan::fuzz
