// SPDX-License-Identifier: MIT
// Photometry: the (C, γ) intensity table, its interpolation and its flux.
#include "luxplan/photometry/photometry.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <utility>

#include "luxplan/core/error.h"

namespace luxplan::photometry {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
// Two angles closer than this (in degrees) are the same grid line.
constexpr double kAngleTolerance = 1e-9;
// Width in degrees of the step from the last measured γ to zero outside the measured range;
// its flux is below 1e-6 of the edge intensity's.
constexpr double kGammaEdgeDeg = 1e-4;

bool strictlyAscending(const std::vector<double>& angles) {
  return std::adjacent_find(angles.begin(), angles.end(), std::greater_equal<double>()) ==
         angles.end();
}

// Index i of the interval [angles[i], angles[i+1]] holding `angle` and the fraction within it;
// `angle` must lie in [angles.front(), angles.back()]. The last i with angles[i] ≤ angle, at
// most the last interval's.
std::pair<std::size_t, double> locate(const std::vector<double>& angles, double angle) {
  const auto upper = std::upper_bound(angles.begin() + 1, angles.end() - 1, angle);
  const auto i = static_cast<std::size_t>(upper - angles.begin()) - 1;
  const double width = angles[i + 1] - angles[i];
  const double t = std::clamp((angle - angles[i]) / width, 0.0, 1.0);
  return {i, t};
}

// Bins per degree of the interval starts (Photometry::m_cStart, m_gammaStart).
constexpr double kStartBins = 4.0;

// For each bin b of [0, angles.back()], the interval locate() gives at its lower edge b /
// kStartBins.
std::vector<std::uint32_t> intervalStarts(const std::vector<double>& angles) {
  std::vector<std::uint32_t> start(static_cast<std::size_t>(angles.back() * kStartBins) + 1);
  for (std::size_t b = 0; b < start.size(); ++b)
    start[b] =
        static_cast<std::uint32_t>(locate(angles, static_cast<double>(b) / kStartBins).first);
  return start;
}

// locate() from the interval of the angle's bin: a step or two forward instead of a search.
std::pair<std::size_t, double> locateFrom(const std::vector<double>& angles,
                                          const std::vector<std::uint32_t>& start, double angle) {
  const auto bin = std::min(start.size() - 1, static_cast<std::size_t>(angle * kStartBins));
  std::size_t i = start[bin];
  while (i + 2 < angles.size() && angles[i + 1] <= angle) ++i;
  const double width = angles[i + 1] - angles[i];
  const double t = std::clamp((angle - angles[i]) / width, 0.0, 1.0);
  return {i, t};
}

double wrapDegrees(double angle) {
  double wrapped = std::fmod(angle, 360.0);
  if (wrapped < 0) wrapped += 360.0;
  // fmod of a tiny negative number plus 360 can round to exactly 360.
  return wrapped >= 360.0 ? 0.0 : wrapped;
}

// Flux of a table: per (C, γ) cell, the exact integral of the bilinear interpolant over
// dC sin γ dγ. The C integral of a bilinear function is the mean of its two C edges times ΔC;
// the γ integral uses ∫ sin γ dγ and ∫ (γ − a)/h sin γ dγ in closed form, so a constant table
// integrates to 4π·I up to rounding.
double integrateFlux(const std::vector<double>& c, const std::vector<double>& gamma,
                     const std::vector<std::vector<double>>& candela) {
  // Weights of the lower and upper γ node of every γ interval.
  std::vector<double> lowerWeight(gamma.size() - 1), upperWeight(gamma.size() - 1);
  for (std::size_t g = 0; g + 1 < gamma.size(); ++g) {
    const double a = gamma[g] * kDegToRad, b = gamma[g + 1] * kDegToRad, h = b - a;
    const double total = std::cos(a) - std::cos(b);
    const double upper = (std::sin(b) - std::sin(a)) / h - std::cos(b);
    upperWeight[g] = upper;
    lowerWeight[g] = total - upper;
  }
  double flux = 0;
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    const double halfWidth = 0.5 * (c[i + 1] - c[i]) * kDegToRad;
    double planeSum = 0;
    for (std::size_t g = 0; g + 1 < gamma.size(); ++g) {
      const double lower = candela[i][g] + candela[i + 1][g];
      const double upper = candela[i][g + 1] + candela[i + 1][g + 1];
      planeSum += lowerWeight[g] * lower + upperWeight[g] * upper;
    }
    flux += halfWidth * planeSum;
  }
  return flux;
}

// Maps a C angle in [0, 360] onto the part of the circle `symmetry` says was measured.
double foldC(Symmetry symmetry, double c) {
  switch (symmetry) {
    case Symmetry::None:
    case Symmetry::Axial:
      return c;
    case Symmetry::C0C180:
      return c <= 180.0 ? c : 360.0 - c;
    case Symmetry::C90C270:
      if (c >= 90.0 && c <= 270.0) return c;
      return c < 90.0 ? 180.0 - c : 540.0 - c;
    case Symmetry::Quadrant: {
      const double half = c <= 180.0 ? c : 360.0 - c;
      return half <= 90.0 ? half : 180.0 - half;
    }
  }
  return c;
}

// The images of a measured angle under the mirror planes of `symmetry`, in [0, 360].
std::vector<double> mirrorImages(Symmetry symmetry, double c) {
  switch (symmetry) {
    case Symmetry::None:
    case Symmetry::Axial:
      return {c};
    case Symmetry::C0C180:
      return {c, 360.0 - c};
    case Symmetry::C90C270:
      return {c, wrapDegrees(180.0 - c)};
    case Symmetry::Quadrant:
      return {c, 180.0 - c, 180.0 + c, 360.0 - c};
  }
  return {c};
}

}  // namespace

const char* toString(Symmetry symmetry) {
  switch (symmetry) {
    case Symmetry::None:
      return "none";
    case Symmetry::Axial:
      return "axial";
    case Symmetry::C0C180:
      return "C0-C180";
    case Symmetry::C90C270:
      return "C90-C270";
    case Symmetry::Quadrant:
      return "quadrant";
  }
  return "unknown";
}

Photometry::Photometry(std::vector<double> cAnglesDeg, std::vector<double> gammaAnglesDeg,
                       std::vector<std::vector<double>> candela, Symmetry symmetry,
                       Metadata metadata)
    : m_c(std::move(cAnglesDeg)),
      m_gamma(std::move(gammaAnglesDeg)),
      m_candela(std::move(candela)),
      m_symmetry(symmetry),
      m_metadata(std::move(metadata)) {
  LUXPLAN_CHECK(m_c.size() >= 2 && m_c.front() == 0.0 && m_c.back() == 360.0);
  LUXPLAN_CHECK(m_gamma.size() >= 2 && m_gamma.front() == 0.0 && m_gamma.back() == 180.0);
  LUXPLAN_CHECK(strictlyAscending(m_c) && strictlyAscending(m_gamma));
  LUXPLAN_CHECK(m_candela.size() == m_c.size());
  for (const auto& plane : m_candela) {
    LUXPLAN_CHECK(plane.size() == m_gamma.size());
    for (double value : plane) LUXPLAN_CHECK(std::isfinite(value) && value >= 0.0);
  }
  m_flux = integrateFlux(m_c, m_gamma, m_candela);
  m_cutoffGamma = computeCutoffGamma();
  m_cStart = intervalStarts(m_c);
  m_gammaStart = intervalStarts(m_gamma);
  m_axial = std::all_of(m_candela.begin(), m_candela.end(),
                        [&](const auto& plane) { return plane == m_candela.front(); });
}

Photometry Photometry::isotropic(double fluxLm) {
  LUXPLAN_CHECK(std::isfinite(fluxLm) && fluxLm >= 0.0);
  const double intensity = fluxLm / (4.0 * kPi);
  Metadata metadata;
  metadata.name = "isotropic";
  metadata.sourceFormat = "built-in";
  metadata.declaredFluxLm = fluxLm;
  metadata.lightOutputRatio = 1.0;
  return Photometry({0.0, 360.0}, {0.0, 180.0}, {{intensity, intensity}, {intensity, intensity}},
                    Symmetry::Axial, std::move(metadata));
}

Photometry Photometry::lambertian(double fluxLm) {
  LUXPLAN_CHECK(std::isfinite(fluxLm) && fluxLm >= 0.0);
  // 1° steps; the piecewise-linear cos γ integrates to slightly less than π·I0, so the table is
  // scaled afterwards to give exactly the requested flux.
  std::vector<double> gamma(181);
  std::vector<double> plane(181, 0.0);
  for (int g = 0; g <= 180; ++g) {
    gamma[static_cast<std::size_t>(g)] = g;
    if (g <= 90) plane[static_cast<std::size_t>(g)] = std::cos(g * kDegToRad);
  }
  plane[90] = 0.0;
  Metadata metadata;
  metadata.name = "lambertian";
  metadata.sourceFormat = "built-in";
  Photometry unit({0.0, 360.0}, gamma, {plane, plane}, Symmetry::Axial, metadata);
  const double scale = fluxLm / unit.flux();
  for (auto& row : unit.m_candela)
    for (double& value : row) value *= scale;
  unit.m_flux = fluxLm;
  unit.m_metadata.declaredFluxLm = fluxLm;
  unit.m_metadata.lightOutputRatio = 1.0;
  return unit;
}

Photometry Photometry::fromMeasuredPlanes(std::vector<double> cAnglesDeg,
                                          std::vector<double> gammaAnglesDeg,
                                          std::vector<std::vector<double>> candela,
                                          Symmetry symmetry, Metadata metadata) {
  LUXPLAN_CHECK(!cAnglesDeg.empty() && candela.size() == cAnglesDeg.size());
  LUXPLAN_CHECK(gammaAnglesDeg.size() >= 2 && strictlyAscending(gammaAnglesDeg));
  LUXPLAN_CHECK(gammaAnglesDeg.front() >= 0.0 && gammaAnglesDeg.back() <= 180.0);
  for (const auto& plane : candela) LUXPLAN_CHECK(plane.size() == gammaAnglesDeg.size());

  // γ: the file says nothing is emitted outside its measured range (LM-63: a 0..90 table has
  // no light above 90°), so the intensity steps to zero just past the last measured angle
  // rather than ramping down over a whole step, which would add flux the file does not have.
  {
    std::vector<double> gamma = gammaAnglesDeg;
    std::size_t leading = 0;
    if (gamma.front() > 0.0) {
      std::vector<double> pad{0.0};
      if (gamma.front() > 2.0 * kGammaEdgeDeg) pad.push_back(gamma.front() - kGammaEdgeDeg);
      leading = pad.size();
      gamma.insert(gamma.begin(), pad.begin(), pad.end());
    }
    std::size_t trailing = 0;
    if (gamma.back() < 180.0) {
      if (gamma.back() < 180.0 - 2.0 * kGammaEdgeDeg) {
        gamma.push_back(gamma.back() + kGammaEdgeDeg);
        ++trailing;
      }
      gamma.push_back(180.0);
      ++trailing;
    }
    for (auto& plane : candela) {
      plane.insert(plane.begin(), leading, 0.0);
      plane.insert(plane.end(), trailing, 0.0);
    }
    gammaAnglesDeg = std::move(gamma);
  }

  if (symmetry == Symmetry::Axial) {
    LUXPLAN_CHECK(candela.size() == 1);
    return Photometry({0.0, 360.0}, std::move(gammaAnglesDeg), {candela[0], candela[0]}, symmetry,
                      std::move(metadata));
  }

  LUXPLAN_CHECK(cAnglesDeg.size() >= 2 && strictlyAscending(cAnglesDeg));
  switch (symmetry) {
    case Symmetry::Quadrant:
      LUXPLAN_CHECK(cAnglesDeg.front() == 0.0 && cAnglesDeg.back() == 90.0);
      break;
    case Symmetry::C0C180:
      LUXPLAN_CHECK(cAnglesDeg.front() == 0.0 && cAnglesDeg.back() == 180.0);
      break;
    case Symmetry::C90C270:
      LUXPLAN_CHECK(cAnglesDeg.front() == 90.0 && cAnglesDeg.back() == 270.0);
      break;
    case Symmetry::None:
      LUXPLAN_CHECK(cAnglesDeg.front() == 0.0 && cAnglesDeg.back() <= 360.0);
      if (cAnglesDeg.back() < 360.0) {
        cAnglesDeg.push_back(360.0);
        candela.push_back(candela.front());
      }
      break;
    case Symmetry::Axial:
      break;
  }

  std::vector<double> full;
  for (double c : cAnglesDeg)
    for (double image : mirrorImages(symmetry, c)) full.push_back(image);
  full.push_back(0.0);
  full.push_back(360.0);
  std::sort(full.begin(), full.end());
  full.erase(std::unique(full.begin(), full.end(),
                         [](double a, double b) { return b - a < kAngleTolerance; }),
             full.end());
  full.front() = 0.0;
  full.back() = 360.0;

  std::vector<std::vector<double>> table;
  table.reserve(full.size());
  for (double c : full) {
    const double measured = std::clamp(foldC(symmetry, c), cAnglesDeg.front(), cAnglesDeg.back());
    const auto [i, t] = locate(cAnglesDeg, measured);
    std::vector<double> plane(gammaAnglesDeg.size());
    for (std::size_t g = 0; g < plane.size(); ++g)
      plane[g] = (1.0 - t) * candela[i][g] + t * candela[i + 1][g];
    table.push_back(std::move(plane));
  }
  return Photometry(std::move(full), std::move(gammaAnglesDeg), std::move(table), symmetry,
                    std::move(metadata));
}

double Photometry::intensity(double cDeg, double gammaDeg) const {
  if (m_c.empty()) return 0.0;
  const double c = wrapDegrees(cDeg);
  const double gamma = std::clamp(gammaDeg, 0.0, 180.0);
  const auto [i, u] = locateFrom(m_c, m_cStart, c);
  const auto [g, v] = locateFrom(m_gamma, m_gammaStart, gamma);
  const double lower = (1.0 - u) * m_candela[i][g] + u * m_candela[i + 1][g];
  const double upper = (1.0 - u) * m_candela[i][g + 1] + u * m_candela[i + 1][g + 1];
  return (1.0 - v) * lower + v * upper;
}

double Photometry::intensity(const Vec3& localDirection) const {
  const double length = localDirection.norm();
  LUXPLAN_CHECK(length > 0.0);
  const double gamma = std::acos(std::clamp(-localDirection.z() / length, -1.0, 1.0)) / kDegToRad;
  if (m_axial && !m_c.empty()) {  // no C to find: the first plane's γ interpolation
    const auto [g, v] = locateFrom(m_gamma, m_gammaStart, std::clamp(gamma, 0.0, 180.0));
    return (1.0 - v) * m_candela.front()[g] + v * m_candela.front()[g + 1];
  }
  const double c = std::atan2(localDirection.y(), localDirection.x()) / kDegToRad;
  return intensity(c, gamma);
}

double Photometry::peakIntensity() const {
  double peak = 0.0;
  for (const auto& plane : m_candela)
    for (double value : plane) peak = std::max(peak, value);
  return peak;
}

double Photometry::computeCutoffGamma() const {
  // The interpolant is non-zero up to the next tabulated angle after the last non-zero value.
  std::size_t last = 0;
  bool any = false;
  for (const auto& plane : m_candela)
    for (std::size_t g = 0; g < plane.size(); ++g)
      if (plane[g] > 0) {
        last = std::max(last, g);
        any = true;
      }
  if (!any) return 0.0;
  return m_gamma[std::min(last + 1, m_gamma.size() - 1)];
}

Photometry Photometry::scaled(double factor) const {
  LUXPLAN_CHECK(std::isfinite(factor) && factor >= 0.0);
  Photometry copy = *this;
  for (auto& plane : copy.m_candela)
    for (double& value : plane) value *= factor;
  copy.m_flux *= factor;
  copy.m_cutoffGamma = copy.computeCutoffGamma();
  copy.m_metadata.declaredFluxLm *= factor;
  copy.m_metadata.inputPowerW *= factor;
  return copy;
}

}  // namespace luxplan::photometry
