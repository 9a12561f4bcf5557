// SPDX-License-Identifier: MIT
// What a placed luminaire (core's Luminaire: a position, an aim, a spin) emits through its
// photometry. Core holds the photometry opaquely; reading it is this module's.
#pragma once

#include <optional>

#include "luxplan/core/geometry.h"
#include "luxplan/core/scene.h"

namespace luxplan::photometry {

/// Intensity in cd the luminaire emits towards the unit world direction `direction`: its
/// photometry seen through its aim and spin. The luminaire must have a photometry.
double intensityTowards(const Luminaire& luminaire, const Vec3& direction);

/// Ra of the luminaire: its override (the luminaire file's "ra"), else what its photometry file
/// gives; nullopt when neither says.
std::optional<double> colourRendering(const Luminaire& luminaire);

}  // namespace luxplan::photometry
