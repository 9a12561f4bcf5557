// SPDX-License-Identifier: MIT
// The baselines the paper compares against: a uniform array per room, and Lin et al. 2013's
// hierarchical clamping with emittance-weighted k-means.
#pragma once

#include <cstdint>
#include <vector>

#include "luxplan/optimize/design.h"
#include "weighted_problem.h"

namespace luxplan::optimize::detail {

// A regular array of `n` cells in room `room`, each the room's candidate nearest its array
// point: ny rows of nx, the shape whose cells are closest to square on the room's candidates'
// bounding box, every row full but the middle one, which holds what is left, evenly spaced (a
// row left short at one end would leave a dark corner).
std::vector<std::uint32_t> arrayCells(const transport::CandidateSet& cs, std::size_t room, int n);

// The uniform-array baseline: per room an array of `perRoom[r]` cells (arrayCells), one common
// output per room by NNLS.
DesignResult uniformArray(const transport::TransportOperator& op, const Weighted& w,
                          const DesignSettings& s, const std::vector<int>& perRoom);

// The Lin et al. 2013 baseline. Cells are grouped into a hierarchy of cubes (2^l cells a side);
// from the coarsest level with at most 256 cubes down to single cells, NNLS over the active
// cubes (each stands for the mean of its cells' columns) switches cubes off (clamping) and the
// lit ones are subdivided. The lit cells of the finest level are then clustered to k by
// emittance-weighted k-means, each cluster becoming the lit cell nearest its centroid.
std::vector<std::uint32_t> lin2013Cells(const transport::TransportOperator& op, const Weighted& w,
                                        const DesignSettings& s);

}  // namespace luxplan::optimize::detail
