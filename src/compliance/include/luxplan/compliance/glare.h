// SPDX-License-Identifier: MIT
// Discomfort glare in a room from its real layout: the CIE 117 observer method (docs/glare.md).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "luxplan/compliance/grid.h"
#include "luxplan/compliance/verdict.h"
#include "luxplan/core/scene.h"

namespace luxplan::compliance {

/// One observer: an eye and a horizontal unit direction of view. A room's observers come eye
/// by eye, the views of an eye together, and `eyeIndex` numbers the eyes from 0.
struct GlareObserver {
  Vec3 eye = Vec3::Zero();
  Vec3 direction = Vec3(1, 0, 0);
  std::size_t eyeIndex = 0;
  std::string name;  ///< the project's name of the position (NamedObserver); empty on the lattice
};

/// The observers of a room: the grid's points closest to a lattice of `settings.spacing` along
/// its axes (so inside the border zone and outside furniture), then the positions the room
/// names (RoomCalculation::observers), their eyes at the room's eye height (its own, else
/// `settings.eyeHeight`). Each looks along the room's main axes +u, +v, −u, −v and, with a
/// `viewStepDeg` under 90, every step between them; a named one with a view looks only there.
std::vector<GlareObserver> glareObservers(const Scene& scene, const CalcGrid& grid,
                                          const GlareSettings& settings);

/// The eyes of a room's observers, in the order of their `eyeIndex`.
std::vector<Vec3> eyesOf(std::span<const GlareObserver> observers);

/// What one observer sees: Σ L²ω/p² (CIE 117) over the luminaires with visible[i] != 0 that are
/// ahead of the eye and above it, within the Guth table's field; each luminaire's luminance and
/// solid angle from its photometry towards the eye and its luminous area seen from there.
struct ObserverGlare {
  double ugrSum = 0;
  /// Luminaires in view whose photometry gives no luminous area (their luminance is unknown).
  std::vector<std::size_t> withoutArea;
};
ObserverGlare observerGlare(std::span<const Luminaire> luminaires, const GlareObserver& observer,
                            std::span<const std::uint8_t> visible);

/// The UGR a sum and a background luminance L_b (cd/m²) give, never below 0 (an observer who
/// sees no luminaire rates 0; values under 10 are reported as "< 10").
double observerUgr(double ugrSum, double backgroundLuminance);

/// A room's glare verdict: the largest UGR over its observers against UGR_L.
struct RoomGlare {
  std::optional<double> limit;    ///< UGR_L of the room's requirement row
  std::optional<double> maximum;  ///< the largest UGR over the observers; nullopt when not rated
  GlareObserver worst;            ///< where and in which direction the maximum is
  /// The observers (positions × directions, four directions an eye, as glareObservers gives
  /// them) and the background luminance L_b each had, cd/m² (empty when not rated).
  std::vector<GlareObserver> views;
  std::vector<double> backgrounds;
  /// Fail above UGR_L; Unknown when not rated (no interreflections, so no L_b; a luminaire in
  /// view with no luminous area; no observer), with the reason in `note`.
  Verdict verdict = Verdict::NotRequired;
  std::string note;
};

/// The verdict of `glare` against its limit: NotRequired without one, Unknown when not rated,
/// else Pass when the maximum is at most the limit.
Verdict glareVerdict(const RoomGlare& glare);

/// Judges the observers of one room: `sums[i]` and `backgrounds[i]` (L_b, cd/m²) belong to
/// `observers[i]`. `unrated` non-empty marks the room Unknown with that reason.
RoomGlare judgeGlare(std::optional<double> limit, std::span<const GlareObserver> observers,
                     std::span<const double> sums, std::span<const double> backgrounds,
                     const std::string& unrated);

/// Direct cylindrical illuminance at `point` (lx): for each luminaire with visible[i] != 0,
/// I sin ε / (π d²), with d its distance and ε the angle of its light from the vertical (the
/// mean over all horizontal directions of the vertical illuminance it gives).
double directCylindricalIlluminance(std::span<const Luminaire> luminaires, const Vec3& point,
                                    std::span<const std::uint8_t> visible);

/// Cylindrical illuminance Ēz and modelling (EN 12464-1:2021) on a room's observer eyes,
/// maintained lx.
struct CylindricalIlluminance {
  std::size_t points = 0;
  double mean = 0;               ///< Ēz, lx
  double minimum = 0;            ///< lowest Ez, lx
  double uniformity = 0;         ///< U0,z = min / mean
  double horizontal = 0;         ///< Ēh at the same points and height, lx
  double modelling = 0;          ///< Ēz / Ēh (0.30–0.60 is advised)
  std::optional<double> target;  ///< required Ēz (the room's target_Ez), lx
  Verdict verdict = Verdict::NotRequired;
};

/// The verdict of `c` against its target: NotRequired without one, Unknown with no point.
Verdict cylindricalVerdict(const CylindricalIlluminance& c);

/// Statistics of Ez and Eh at a room's points (already maintained), judged against `target`.
CylindricalIlluminance cylindricalStatistics(std::span<const double> cylindrical,
                                             std::span<const double> horizontal,
                                             std::optional<double> target);

}  // namespace luxplan::compliance
