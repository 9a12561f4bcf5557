// SPDX-License-Identifier: MIT
// Form factors from a differential area to polygons (closed form, no visibility).
#pragma once

#include "luxplan/core/geometry.h"

namespace luxplan::transport {

/// Form factor from a differential area at `x` with unit normal `n` to the triangle a-b-c
/// (either orientation), by Lambert's contour integral; the part of the triangle behind the
/// plane of `n` is clipped away. Dimensionless, in [0, 1].
double pointToTriangleFormFactor(const Vec3& x, const Vec3& n, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace luxplan::transport
