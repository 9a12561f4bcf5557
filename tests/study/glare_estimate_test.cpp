// SPDX-License-Identifier: MIT
// The glare rating of the count search (src/study/src/glare_estimate.h) against the forward
// analysis it comes from: at the analysed layout it is that analysis's UGR, and it follows the
// lights' output as the CIE 117 formula does.
#include "glare_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "luxplan/photometry/photometry.h"
#include "luxplan/study/study.h"

namespace luxplan::study::detail {
namespace {

const std::filesystem::path kApartment =
    std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data/apartment/apartment.luxplan.json";

double fluxOf(const std::vector<Luminaire>& lights) {
  double flux = 0;
  for (const Luminaire& l : lights) flux += l.photometry->flux();
  return flux;
}

// Every rated room of the apartment: the model of its analysed glare rates the analysed layout
// at the analysis's UGR, to rounding. Every light at twice its output and the flux with it: the
// sum Σ L²ω/p² grows 4 times and L_b 2 times, so every view's UGR, and the worst, by 8 log10 2.
TEST(GlareEstimate, RatesTheAnalysedLayoutAsTheAnalysisDidAndFollowsTheOutput) {
  auto study = Study::open(kApartment);
  const auto result = study->analyze(Progress::none());
  const Scene& scene = study->scene();
  const transport::RayCaster caster(scene);
  std::vector<Luminaire> doubled = scene.luminaires;
  for (Luminaire& l : doubled)
    l.photometry = std::make_shared<const photometry::Photometry>(l.photometry->scaled(2.0));
  const double flux = fluxOf(scene.luminaires);
  int rated = 0;
  for (const compliance::RoomResult& room : result->rooms) {
    SCOPED_TRACE(scene.rooms[static_cast<std::size_t>(room.room)].name);
    if (!room.glare.maximum || !(*room.glare.maximum > 0)) continue;
    compliance::RoomGlare glare = room.glare;
    glare.limit = 19;  // residential rows give none; the model is made for rooms with a limit
    const GlareModel model = glareModel(glare, flux);
    ASSERT_EQ(model.observers.size(), room.glare.views.size());
    EXPECT_NEAR(estimatedUgr(model, scene.luminaires, flux, caster), *room.glare.maximum, 1e-9);
    EXPECT_NEAR(estimatedUgr(model, doubled, 2 * flux, caster),
                *room.glare.maximum + 8 * std::log10(2.0), 1e-9);
    ++rated;
  }
  // 4 of its 9 rooms have an observer who sees a luminaire ahead, above the eye, in the Guth field.
  EXPECT_GE(rated, 4);
  // A room without a limit has no model: nothing to rate its designs against.
  EXPECT_TRUE(glareModel(result->rooms.front().glare, flux).observers.empty());
}

}  // namespace
}  // namespace luxplan::study::detail
