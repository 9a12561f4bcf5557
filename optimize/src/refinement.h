// SPDX-License-Identifier: MIT
// Nelder–Mead refinement of a layout's positions (NLopt), with the emittances fitted by NNLS at
// every step (hybrid) or refined with them (joint).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "luxplan/optimize/design.h"
#include "weighted_problem.h"

namespace luxplan::optimize::detail {

// The refinement with the cost's room terms given (a room's problem adds its background), on
// the samples [first, last): `goal` and the terms' rows are those rows, the result's
// illuminance is at every sample.
DesignResult refineWith(const transport::TransportOperator& op, const Goal& goal,
                        const DesignSettings& s, const RoomTerms& terms,
                        const std::vector<Vec3>& start, const std::vector<std::int32_t>& rooms,
                        bool hybrid, std::size_t first, std::size_t last);

// The refined layout where it costs no more than the coarse one; the refinement's record either
// way.
void adoptRefinement(DesignResult& result, DesignResult refined);

}  // namespace luxplan::optimize::detail
