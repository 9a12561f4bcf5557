// SPDX-License-Identifier: MIT
#include "luxplan/photometry/luminaire.h"

#include "luxplan/core/error.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {

double intensityTowards(const Luminaire& luminaire, const Vec3& direction) {
  LUXPLAN_CHECK(luminaire.photometry != nullptr);
  return luminaire.photometry->intensity(luminaire.localToWorld().transpose() * direction);
}

std::optional<double> colourRendering(const Luminaire& luminaire) {
  if (luminaire.colourRenderingOverride) return luminaire.colourRenderingOverride;
  return luminaire.photometry ? luminaire.photometry->metadata().colourRendering : std::nullopt;
}

}  // namespace luxplan::photometry
