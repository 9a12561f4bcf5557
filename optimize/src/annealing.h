// SPDX-License-Identifier: MIT
// Simulated annealing over candidate cells (Gkaravelis et al. 2015, §4.2): NNLS emittances at
// every state, the coverage index's mutation, independent chains in parallel.
#pragma once

#include "luxplan/core/progress.h"
#include "luxplan/optimize/coverage_index.h"
#include "luxplan/optimize/design.h"
#include "weighted_problem.h"

namespace luxplan::optimize::detail {

// Independent chains in parallel; the best one's cells (columns of `w`), curve and cost go to
// `result`, with every chain's move counts.
void annealChains(const Weighted& w, const CoverageIndex* index, const DesignSettings& s,
                  const RoomTerms& rooms, DesignResult& result, Progress& progress);

}  // namespace luxplan::optimize::detail
