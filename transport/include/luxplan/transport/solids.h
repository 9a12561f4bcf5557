// SPDX-License-Identifier: MIT
// Which points lie inside closed furniture (a work-plane point inside a cupboard measures nothing).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "luxplan/core/scene.h"
#include "luxplan/transport/ray_caster.h"

namespace luxplan::transport {

/// For each point, 1 when it lies inside a piece of furniture: the first surface straight up and
/// those in at least two of the four horizontal axis directions are furniture faces seen from
/// behind (outward normals pointing away from the point); two, because furniture in a corner
/// shares two sides with the walls. Open furniture (a table top, a single board) has no inside.
std::vector<std::uint8_t> insideFurniture(const Scene& scene, const RayCaster& caster,
                                          std::span<const Vec3> points);

}  // namespace luxplan::transport
