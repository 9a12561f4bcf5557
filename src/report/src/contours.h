// SPDX-License-Identifier: MIT
// Isolux lines of a work-plane grid by marching squares.
#pragma once

#include <vector>

#include "luxplan/report/model.h"

namespace luxplan::report::detail {

/// A straight piece of an isoline, in plan coordinates (m).
struct ContourSegment {
  Vec2 a, b;
};

/// The pieces of the isoline E = `level` (lx) through the squares of four grid points that all
/// exist (missing points, outside the room or inside furniture, leave holes). Linear
/// interpolation along square edges; saddles resolved by the mean of the four corners.
std::vector<ContourSegment> isoline(const Grid& grid, double level);

/// Contour levels: a round step (1, 2 or 5 × 10^k lx) giving at most `maxLevels` levels strictly
/// between `lo` and `hi`.
std::vector<double> contourLevels(double lo, double hi, int maxLevels);

/// The smallest round number (1, 2, 2.5 or 5 × 10^k) at or above `value` (> 0).
double roundUp(double value);

}  // namespace luxplan::report::detail
