// SPDX-License-Identifier: MIT
#include "glare_estimate.h"

#include <algorithm>

namespace luxplan::study::detail {

std::vector<std::uint8_t> hiddenFromEyes(const transport::RayCaster& caster,
                                         std::span<const compliance::GlareObserver> observers,
                                         std::span<const Luminaire> luminaires) {
  const std::vector<Vec3> eyes = compliance::eyesOf(observers);
  std::vector<transport::Segment> segments;
  segments.reserve(eyes.size() * luminaires.size());
  for (const Vec3& eye : eyes)
    for (const Luminaire& l : luminaires) segments.push_back({l.position, eye});
  std::vector<std::uint8_t> blocked(segments.size(), 0);
  caster.occluded(segments, blocked);
  return blocked;
}

GlareModel glareModel(const compliance::RoomGlare& glare, double flux) {
  GlareModel model;
  if (!glare.limit || !glare.maximum || glare.backgrounds.size() != glare.views.size() ||
      !(flux > 0))
    return model;
  model.limit = *glare.limit;
  model.observers = glare.views;
  model.backgrounds = glare.backgrounds;
  model.flux = flux;
  return model;
}

double estimatedUgr(const GlareModel& model, std::span<const Luminaire> lights, double flux,
                    const transport::RayCaster& caster) {
  if (model.observers.empty() || lights.empty()) return 0;
  const std::vector<std::uint8_t> blocked = hiddenFromEyes(caster, model.observers, lights);
  const double scale = flux / model.flux;
  std::vector<std::uint8_t> visible(lights.size());
  double worst = 0;
  for (std::size_t o = 0; o < model.observers.size(); ++o) {
    for (std::size_t i = 0; i < lights.size(); ++i)
      visible[i] = !blocked[model.observers[o].eyeIndex * lights.size() + i];
    const compliance::ObserverGlare seen =
        compliance::observerGlare(lights, model.observers[o], visible);
    worst = std::max(worst, compliance::observerUgr(seen.ugrSum, model.backgrounds[o] * scale));
  }
  return worst;
}

}  // namespace luxplan::study::detail
