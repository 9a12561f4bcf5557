// SPDX-License-Identifier: MIT
// Reading a photometry file by its extension, and the figures a designer reads off it.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "luxplan/core/error.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Step in degrees along the cross plane when it is no C-plane (peak off the poles): the
// bilinear interpolant along an oblique great circle is smooth within a cell, so a crossing
// found on chords of 0.1° lies within a few 1e-4° of the interpolant's own.
constexpr double kCrossStepDeg = 0.1;

// One sample of the intensity along a great circle: position in degrees, intensity in cd.
struct CircleSample {
  double angleDeg;
  double intensityCd;
};

// The great circle made of the C-plane `cDeg` and its opposite `cDeg` + 180, as a signed angle
// s in [-180, 180]: s ≥ 0 is γ = s in `cDeg`, s < 0 is γ = −s in the opposite plane. Sampled at
// the tabulated γ, between which the interpolant is linear along a C-plane, so a crossing found
// on these chords is the interpolant's exactly. Both ends are the zenith.
std::vector<CircleSample> cPlaneCircle(const Photometry& photometry, double cDeg) {
  const std::vector<double>& gamma = photometry.gammaAngles();
  std::vector<CircleSample> circle;
  circle.reserve(2 * gamma.size() - 1);
  for (std::size_t g = gamma.size() - 1; g >= 1; --g)
    circle.push_back({-gamma[g], photometry.intensity(cDeg + 180.0, gamma[g])});
  for (double angle : gamma) circle.push_back({angle, photometry.intensity(cDeg, angle)});
  return circle;
}

// Angle in degrees from circle[start] along the closed circle (step +1 or −1) to where the
// intensity first falls below `threshold` cd, interpolated linearly between samples; 180 when
// it does not fall below within half the circle. The first and last samples are the same
// direction, so the walk passes from one to the other without moving.
double reachBelow(const std::vector<CircleSample>& circle, std::size_t start, int step,
                  double threshold) {
  const auto count = static_cast<std::ptrdiff_t>(circle.size());
  auto index = static_cast<std::ptrdiff_t>(start);
  double offset = 0.0;  // 360 per turn past the ends
  const double origin = circle[start].angleDeg;
  double previousDistance = 0.0;
  double previous = circle[start].intensityCd;
  if (previous < threshold) return 0.0;
  while (previousDistance < 180.0) {
    index += step;
    if (index == count) {
      index = 1;
      offset += 360.0;
    } else if (index < 0) {
      index = count - 2;
      offset -= 360.0;
    }
    const double distance =
        std::abs(circle[static_cast<std::size_t>(index)].angleDeg + offset - origin);
    const double current = circle[static_cast<std::size_t>(index)].intensityCd;
    if (current < threshold) {
      const double t = (previous - threshold) / (previous - current);
      return std::min(180.0, previousDistance + t * (distance - previousDistance));
    }
    previousDistance = distance;
    previous = current;
  }
  return 180.0;
}

// Full angle in degrees, 0..180, over which the intensity stays at or above `threshold` cd on
// both sides of circle[start].
double fullAngle(const std::vector<CircleSample>& circle, std::size_t start, double threshold) {
  return std::min(
      180.0, reachBelow(circle, start, +1, threshold) + reachBelow(circle, start, -1, threshold));
}

// The great circle through the peak direction perpendicular to the peak's C-plane, sampled
// every kCrossStepDeg from t = −180 to 180 (t = 0 at the peak); it crosses the C-planes
// obliquely, so it is sampled rather than walked on the table.
std::vector<CircleSample> crossCircle(const Photometry& photometry, double cDeg, double gammaDeg) {
  const double c = cDeg * kDegToRad, gamma = gammaDeg * kDegToRad;
  const Vec3 peak(std::sin(gamma) * std::cos(c), std::sin(gamma) * std::sin(c), -std::cos(gamma));
  const Vec3 across(-std::sin(c), std::cos(c), 0.0);  // normal to the C-plane
  const int perSide = static_cast<int>(std::lround(180.0 / kCrossStepDeg));
  std::vector<CircleSample> circle;
  circle.reserve(static_cast<std::size_t>(2 * perSide + 1));
  for (int k = -perSide; k <= perSide; ++k) {
    const double t = k * kCrossStepDeg;
    const Vec3 direction = std::cos(t * kDegToRad) * peak + std::sin(t * kDegToRad) * across;
    circle.push_back({t, photometry.intensity(direction)});
  }
  return circle;
}

}  // namespace

Summary summarize(const Photometry& photometry) {
  const Metadata& metadata = photometry.metadata();
  Summary summary;
  summary.integratedFluxLm = photometry.flux();
  summary.declaredFluxLm = metadata.declaredFluxLm;
  summary.lightOutputRatio = metadata.lightOutputRatio;
  if (summary.lightOutputRatio == 0.0 && summary.declaredFluxLm > 0.0)
    summary.lightOutputRatio = summary.integratedFluxLm / summary.declaredFluxLm;
  summary.inputPowerW = metadata.inputPowerW;
  if (summary.inputPowerW > 0.0)
    summary.efficacyLmPerW = summary.integratedFluxLm / summary.inputPowerW;
  summary.symmetry = photometry.symmetry();
  if (photometry.cAngles().empty()) return summary;

  // The peak node; of equal ones the lowest γ, then the lowest C, so that a flat top or a
  // rotationally symmetric ring reports one direction, the same every time.
  const std::vector<double>& cAngles = photometry.cAngles();
  const std::vector<double>& gamma = photometry.gammaAngles();
  const auto& candela = photometry.candela();
  double peak = 0.0;
  std::size_t peakC = 0, peakGamma = 0;
  for (std::size_t g = 0; g < gamma.size(); ++g)
    for (std::size_t c = 0; c + 1 < cAngles.size(); ++c)  // the last plane, C360, is C0
      if (candela[c][g] > peak) {
        peak = candela[c][g];
        peakC = c;
        peakGamma = g;
      }
  summary.peakIntensityCd = photometry.peakIntensity();
  if (peak <= 0.0) return summary;  // a dark table: no direction, no beam
  summary.peakGammaDeg = gamma[peakGamma];
  // At the nadir or zenith every C-plane passes through the peak; the C0-C180 / C90-C270 pair
  // is then the one designers quote.
  const bool atPole = peakGamma == 0 || peakGamma + 1 == gamma.size();
  summary.peakCDeg = atPole ? 0.0 : cAngles[peakC];

  const std::vector<CircleSample> peakPlane = cPlaneCircle(photometry, summary.peakCDeg);
  const std::size_t peakSample = gamma.size() - 1 + peakGamma;  // s = γ_peak in the peak's plane
  summary.beamAngleDeg = fullAngle(peakPlane, peakSample, 0.5 * peak);
  summary.fieldAngleDeg = fullAngle(peakPlane, peakSample, 0.1 * peak);

  if (atPole) {
    const std::vector<CircleSample> crossPlane = cPlaneCircle(photometry, summary.peakCDeg + 90.0);
    summary.beamAngleCrossDeg = fullAngle(crossPlane, peakSample, 0.5 * peak);
    summary.fieldAngleCrossDeg = fullAngle(crossPlane, peakSample, 0.1 * peak);
  } else {
    const std::vector<CircleSample> crossPlane =
        crossCircle(photometry, summary.peakCDeg, summary.peakGammaDeg);
    const std::size_t middle = crossPlane.size() / 2;  // t = 0
    summary.beamAngleCrossDeg = fullAngle(crossPlane, middle, 0.5 * peak);
    summary.fieldAngleCrossDeg = fullAngle(crossPlane, middle, 0.1 * peak);
  }
  return summary;
}

}  // namespace luxplan::photometry
