// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "../shared_data.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Vec3 directionOf(double cDeg, double gammaDeg) {
  return {std::sin(gammaDeg * kDeg) * std::cos(cDeg * kDeg),
          std::sin(gammaDeg * kDeg) * std::sin(cDeg * kDeg), -std::cos(gammaDeg * kDeg)};
}

// A full-circle (Symmetry::None) table of `intensity` at every `cStepDeg` × `gammaStepDeg` node.
Photometry tabulate(double cStepDeg, double gammaStepDeg,
                    const std::function<double(const Vec3&)>& intensity) {
  std::vector<double> c, gamma;
  for (int i = 0; i * cStepDeg <= 360.0 + 1e-9; ++i) c.push_back(i * cStepDeg);
  for (int g = 0; g * gammaStepDeg <= 180.0 + 1e-9; ++g) gamma.push_back(g * gammaStepDeg);
  std::vector<std::vector<double>> table(c.size(), std::vector<double>(gamma.size()));
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t g = 0; g < gamma.size(); ++g)
      table[i][g] = intensity(directionOf(c[i], gamma[g]));
  return Photometry(c, gamma, table, Symmetry::None, Metadata{});
}

// I = 1000 cd · cos^n θ within 90° of `axis`, zero beyond: a beam whose crossings are closed form.
std::function<double(const Vec3&)> cosineLobe(double n, const Vec3& axis) {
  return [n, axis](const Vec3& d) { return 1000.0 * std::pow(std::max(0.0, d.dot(axis)), n); };
}

// Angle from the lobe's axis at which cos^n falls to `fraction`.
double lobeHalfAngleDeg(double n, double fraction) {
  return std::acos(std::pow(fraction, 1.0 / n)) / kDeg;
}

// How far linear interpolation between nodes `stepDeg` apart can move the crossing of
// f = cos^n θ at `crossingDeg`: the chord misses f by at most h²/8 · max|f''| over the step, and
// a miss e moves the crossing by e / |f'| (to first order). In degrees.
double crossingShiftDeg(double n, double crossingDeg, double stepDeg) {
  double maxCurvature = 0;
  for (int k = -10; k <= 10; ++k) {
    const double theta = (crossingDeg + k * stepDeg / 10.0) * kDeg;
    const double c = std::cos(theta), s = std::sin(theta);
    maxCurvature = std::max(
        maxCurvature, std::abs(n * (n - 1) * std::pow(c, n - 2) * s * s - n * std::pow(c, n)));
  }
  const double theta = crossingDeg * kDeg;
  const double slope = n * std::pow(std::cos(theta), n - 1) * std::sin(theta);
  const double h = stepDeg * kDeg;
  return h * h / 8.0 * maxCurvature / slope / kDeg;
}

constexpr double kN = 10;  // cos^10: beam 2 · 21.0°, field 2 · 37.4°

TEST(Summary, CosinePowerDownlightMatchesClosedForm) {
  const Photometry p = tabulate(15.0, 2.5, cosineLobe(kN, {0, 0, -1}));
  const Summary s = summarize(p);
  const double beamHalf = lobeHalfAngleDeg(kN, 0.5), fieldHalf = lobeHalfAngleDeg(kN, 0.1);
  EXPECT_DOUBLE_EQ(s.peakIntensityCd, 1000.0);
  EXPECT_EQ(s.peakCDeg, 0.0);
  EXPECT_EQ(s.peakGammaDeg, 0.0);
  EXPECT_EQ(s.symmetry, Symmetry::None);
  // Each side's crossing is off by at most the 2.5° chord's error (0.021° and 0.083° here;
  // measured 0.012° and 0.010°).
  const double beamTolerance = 2 * crossingShiftDeg(kN, beamHalf, 2.5);
  const double fieldTolerance = 2 * crossingShiftDeg(kN, fieldHalf, 2.5);
  EXPECT_NEAR(s.beamAngleDeg, 2 * beamHalf, beamTolerance);
  EXPECT_NEAR(s.fieldAngleDeg, 2 * fieldHalf, fieldTolerance);
  // C90-C270 is a tabulated plane of the same rotationally symmetric table.
  EXPECT_NEAR(s.beamAngleCrossDeg, s.beamAngleDeg, 1e-9);
  EXPECT_NEAR(s.fieldAngleCrossDeg, s.fieldAngleDeg, 1e-9);
}

TEST(Summary, TiltedFloodMeasuresFromItsPeak) {
  // The downlight tilted to aim at γ = 60° in C0, lighting γ 0..150 of C0 and nothing of C180:
  // measured from the nadir in C0-C180 (the old rule) beam and field were 0. Along C0-C180
  // the lobe is cos^n(γ − 60) on the same 2.5° nodes, so the figures equal the downlight's.
  const Photometry downlight = tabulate(5.0, 2.5, cosineLobe(kN, {0, 0, -1}));
  const Photometry flood = tabulate(5.0, 2.5, cosineLobe(kN, directionOf(0.0, 60.0)));
  const Summary d = summarize(downlight), s = summarize(flood);
  EXPECT_NEAR(s.peakIntensityCd, 1000.0, 1e-9);
  EXPECT_EQ(s.peakCDeg, 0.0);
  EXPECT_EQ(s.peakGammaDeg, 60.0);
  EXPECT_NEAR(s.beamAngleDeg, d.beamAngleDeg, 1e-9);
  EXPECT_NEAR(s.fieldAngleDeg, d.fieldAngleDeg, 1e-9);
  // Across, the lobe is cos^n t along a great circle that cuts the 5° × 2.5° cells obliquely;
  // a bilinear cell's error is that of a chord of its diagonal (5.6°) at most (bounds 0.29° and
  // 0.86°, measured 0.001° and 0.38°).
  const double beamHalf = lobeHalfAngleDeg(kN, 0.5), fieldHalf = lobeHalfAngleDeg(kN, 0.1);
  const double diagonal = std::hypot(5.0, 2.5);
  EXPECT_NEAR(s.beamAngleCrossDeg, 2 * beamHalf, 2 * crossingShiftDeg(kN, beamHalf, diagonal));
  EXPECT_NEAR(s.fieldAngleCrossDeg, 2 * fieldHalf, 2 * crossingShiftDeg(kN, fieldHalf, diagonal));

  // Aimed above the horizontal (γ = 100°) in C90, as a wall-washer lighting upwards.
  const Summary up = summarize(tabulate(5.0, 2.5, cosineLobe(kN, directionOf(90.0, 100.0))));
  EXPECT_EQ(up.peakCDeg, 90.0);
  EXPECT_EQ(up.peakGammaDeg, 100.0);
  EXPECT_NEAR(up.beamAngleDeg, d.beamAngleDeg, 1e-9);
  EXPECT_NEAR(up.fieldAngleDeg, d.fieldAngleDeg, 1e-9);
  EXPECT_NEAR(up.beamAngleCrossDeg, 2 * beamHalf, 2 * crossingShiftDeg(kN, beamHalf, diagonal));
}

TEST(Summary, BatwingBeamIsOneLobeAndItsFieldSpansBoth) {
  // Rotationally symmetric, I = cos^n(γ − 35°): the peak ring at γ = 35°, cos^n 35° = 13.6 %
  // at the nadir. 50 % is reached on both sides of one lobe; 10 % is not reached at the nadir,
  // so the field runs on through it to the far side of the opposite lobe, 2 (35° + 37.4°).
  std::vector<double> gamma, plane;
  for (int g = 0; g <= 72; ++g) {
    gamma.push_back(2.5 * g);
    const double fromPeak = std::abs(2.5 * g - 35.0);
    plane.push_back(fromPeak < 90.0 ? 1000.0 * std::pow(std::cos(fromPeak * kDeg), kN) : 0.0);
  }
  const Photometry p =
      Photometry::fromMeasuredPlanes({0.0}, gamma, {plane}, Symmetry::Axial, Metadata{});
  const Summary s = summarize(p);
  const double beamHalf = lobeHalfAngleDeg(kN, 0.5), fieldHalf = lobeHalfAngleDeg(kN, 0.1);
  EXPECT_EQ(s.peakCDeg, 0.0);  // of the whole ring, the first C-plane
  EXPECT_EQ(s.peakGammaDeg, 35.0);
  EXPECT_EQ(s.symmetry, Symmetry::Axial);
  EXPECT_NEAR(s.beamAngleDeg, 2 * beamHalf, 2 * crossingShiftDeg(kN, beamHalf, 2.5));
  EXPECT_NEAR(s.fieldAngleDeg, 2 * (35.0 + fieldHalf), 2 * crossingShiftDeg(kN, fieldHalf, 2.5));
  // Across: along the great circle through (C0, 35°) perpendicular to C0, cos γ = cos 35° cos t,
  // so I falls to a fraction where γ = 35° + half angle: t = acos(cos(35° + half) / cos 35°).
  // A γ error e there moves t by e / (dγ/dt), dγ/dt = cos 35° sin t / sin γ (0.72 and 0.80).
  auto across = [](double half) {
    return std::acos(std::cos((35.0 + half) * kDeg) / std::cos(35.0 * kDeg)) / kDeg;
  };
  auto slope = [&](double half) {
    const double t = across(half) * kDeg;
    return std::cos(35.0 * kDeg) * std::sin(t) / std::sin((35.0 + half) * kDeg);
  };
  EXPECT_NEAR(s.beamAngleCrossDeg, 2 * across(beamHalf),
              2 * crossingShiftDeg(kN, beamHalf, 2.5) / slope(beamHalf));
  EXPECT_NEAR(s.fieldAngleCrossDeg, 2 * across(fieldHalf),
              2 * crossingShiftDeg(kN, fieldHalf, 2.5) / slope(fieldHalf));
}

TEST(Summary, UplightPeakAtTheZenith) {
  const Photometry down = tabulate(15.0, 2.5, cosineLobe(kN, {0, 0, -1}));
  const Photometry up = tabulate(15.0, 2.5, cosineLobe(kN, {0, 0, 1}));
  const Summary d = summarize(down), s = summarize(up);
  EXPECT_EQ(s.peakCDeg, 0.0);
  EXPECT_EQ(s.peakGammaDeg, 180.0);
  // The same nodes mirrored through the horizontal: the downlight's figures, in both planes.
  EXPECT_NEAR(s.beamAngleDeg, d.beamAngleDeg, 1e-9);
  EXPECT_NEAR(s.fieldAngleDeg, d.fieldAngleDeg, 1e-9);
  EXPECT_NEAR(s.beamAngleCrossDeg, d.beamAngleDeg, 1e-9);
  EXPECT_NEAR(s.fieldAngleCrossDeg, d.fieldAngleDeg, 1e-9);
}

TEST(Summary, IsotropicKeepsItsDeclaredRatio) {
  const Summary summary = summarize(Photometry::isotropic(100.0));
  EXPECT_DOUBLE_EQ(summary.lightOutputRatio, 1.0);
  EXPECT_NEAR(summary.integratedFluxLm, 100.0, 1e-9);
  // Never falls below half: the whole circle, clamped to 180 (the old rule added the two
  // 180° half angles from the nadir and gave 360).
  EXPECT_EQ(summary.beamAngleDeg, 180.0);
  EXPECT_EQ(summary.fieldAngleDeg, 180.0);
  EXPECT_EQ(summary.beamAngleCrossDeg, 180.0);
  EXPECT_EQ(summary.fieldAngleCrossDeg, 180.0);
  EXPECT_EQ(summary.peakCDeg, 0.0);
  EXPECT_EQ(summary.peakGammaDeg, 0.0);
}

TEST(Summary, DarkAndSingleValueTablesStayFinite) {
  const std::vector<double> c{0, 90, 180, 270, 360};
  std::vector<double> gamma;
  for (int g = 0; g <= 180; g += 10) gamma.push_back(g);
  std::vector<std::vector<double>> dark(c.size(), std::vector<double>(gamma.size(), 0.0));
  const Summary none = summarize(Photometry(c, gamma, dark, Symmetry::None, Metadata{}));
  EXPECT_EQ(none.peakIntensityCd, 0.0);
  EXPECT_EQ(none.integratedFluxLm, 0.0);
  for (double angle : {none.beamAngleDeg, none.fieldAngleDeg, none.beamAngleCrossDeg,
                       none.fieldAngleCrossDeg, none.peakCDeg, none.peakGammaDeg})
    EXPECT_EQ(angle, 0.0);

  // One lit node, (C90, γ40), on a 10° γ grid: half-way (50 %) and 9/10 of the way (10 %) to
  // each zero neighbour in C90.
  std::vector<std::vector<double>> single = dark;
  single[1][4] = 100.0;
  const Summary one = summarize(Photometry(c, gamma, single, Symmetry::None, Metadata{}));
  EXPECT_EQ(one.peakCDeg, 90.0);
  EXPECT_EQ(one.peakGammaDeg, 40.0);
  EXPECT_NEAR(one.beamAngleDeg, 10.0, 1e-9);
  EXPECT_NEAR(one.fieldAngleDeg, 18.0, 1e-9);
  for (double angle : {one.beamAngleCrossDeg, one.fieldAngleCrossDeg}) {
    EXPECT_TRUE(std::isfinite(angle));
    EXPECT_GT(angle, 0.0);
    EXPECT_LE(angle, 180.0);
  }

  // One lit node at the nadir: every C-plane falls from it over the first 10° step.
  std::vector<std::vector<double>> nadir = dark;
  for (auto& plane : nadir) plane[0] = 100.0;
  const Summary spot = summarize(Photometry(c, gamma, nadir, Symmetry::None, Metadata{}));
  EXPECT_NEAR(spot.beamAngleDeg, 10.0, 1e-9);
  EXPECT_NEAR(spot.beamAngleCrossDeg, 10.0, 1e-9);
  EXPECT_NEAR(spot.fieldAngleDeg, 18.0, 1e-9);
}

TEST(Summary, BeamAndFieldAnglesOfALinearFalloff) {
  // I = 1000 − 10γ to 100°: 50 % at γ = 50°, 10 % at γ = 90°, on both sides of the nadir.
  std::vector<double> gamma, plane;
  for (int g = 0; g <= 180; g += 10) {
    gamma.push_back(g);
    plane.push_back(std::max(0.0, 1000.0 - 10.0 * g));
  }
  Metadata metadata;
  metadata.declaredFluxLm = 5000.0;
  metadata.inputPowerW = 40.0;
  const Photometry p =
      Photometry::fromMeasuredPlanes({0.0}, gamma, {plane}, Symmetry::Axial, metadata);
  const Summary summary = summarize(p);
  EXPECT_NEAR(summary.beamAngleDeg, 100.0, 1e-9);
  EXPECT_NEAR(summary.fieldAngleDeg, 180.0, 1e-9);
  EXPECT_NEAR(summary.beamAngleCrossDeg, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(summary.peakIntensityCd, 1000.0);
  EXPECT_DOUBLE_EQ(summary.integratedFluxLm, p.flux());
  EXPECT_DOUBLE_EQ(summary.declaredFluxLm, 5000.0);
  // No declared LOR: integrated / declared.
  EXPECT_DOUBLE_EQ(summary.lightOutputRatio, p.flux() / 5000.0);
  EXPECT_DOUBLE_EQ(summary.efficacyLmPerW, p.flux() / 40.0);
}

TEST(Summary, AsymmetricPlaneSumsBothHalfAngles) {
  // C0 falls to half at γ = 20°, C180 at γ = 40°: beam = 20 + 40.
  const std::vector<double> gamma{0, 40, 80, 180};
  const Photometry p = Photometry::fromMeasuredPlanes(
      {0, 180}, gamma, {{100, 0, 0, 0}, {100, 50 - 1e-9, 0, 0}}, Symmetry::C0C180, Metadata{});
  const Summary summary = summarize(p);
  EXPECT_NEAR(summary.beamAngleDeg, 20.0 + 40.0, 1e-6);
  EXPECT_NEAR(summary.fieldAngleDeg, 36.0 + (40.0 + 40.0 * 0.8), 1e-6);
  EXPECT_EQ(summary.symmetry, Symmetry::C0C180);
  EXPECT_DOUBLE_EQ(summary.efficacyLmPerW, 0.0);  // power unknown
}

TEST(Summary, AsymmetricStreetLightFromItsTable) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  // ASA 15M R2, an IES type II full-cutoff street light (C0-C180 symmetric, γ 0..90 in 2.5°).
  // Its 6019 cd peak is at C65, γ 62.5°. Read off the table by hand, in C65:
  //   50 % (3009.5 cd): γ 70 → 72.5 is 3308 → 1901 cd, crossing at 70.5304°;
  //                     γ 25 → 22.5 is 3138 → 2871 cd, crossing at 23.7968°;
  //   beam 70.5304 − 23.7968 = 46.7336°.
  //   10 % (601.9 cd): γ 75 → 77.5 is 734 → 256 cd, crossing at 75.6909°; towards the nadir
  //   C65 stays above it (1666 cd at γ 0) and C245 (the file's C115) falls below it between
  //   γ 67.5 and 70 (813 → 262 cd) at 68.4578°: field 75.6909 + 68.4578 = 144.1487°.
  // Across (C65 ± 90 through the peak), an independent script sampling the bilinear table every
  // 0.01° gives 22.871° and 69.881°; the two samplings differ by their 0.1° and 0.01° chords.
  const Summary s = summarize(readFile(LUXPLAN_SHARED_DATA_DIR "/ies/ASA_15M_R2.ies"));
  EXPECT_DOUBLE_EQ(s.peakIntensityCd, 6019.0);
  EXPECT_EQ(s.peakCDeg, 65.0);
  EXPECT_EQ(s.peakGammaDeg, 62.5);
  EXPECT_EQ(s.symmetry, Symmetry::C0C180);
  // The file stops at γ 90, where the table steps to zero over 1e-4° — no part of these walks.
  EXPECT_NEAR(s.beamAngleDeg, 46.7336, 1e-4);
  EXPECT_NEAR(s.fieldAngleDeg, 144.1487, 1e-4);
  EXPECT_NEAR(s.beamAngleCrossDeg, 22.871, 0.02);
  EXPECT_NEAR(s.fieldAngleCrossDeg, 69.881, 0.02);
}

TEST(Summary, DirectIndirectPendantPeaksInC90) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  // examp1.ies (the built-in default luminaire): 778 cd at the nadir, its 1065.2 cd peak at
  // C90, γ 25°. The old rule measured 78.5° against C0-C180's own peak from the nadir.
  // From the table (2.5° steps, an independent script): 92.839° and 106.806° in C90-C270,
  // 70.663° and 92.449° across.
  const Summary s = summarize(readFile(LUXPLAN_SHARED_DATA_DIR "/ies/examp1.ies"));
  EXPECT_EQ(s.peakCDeg, 90.0);
  EXPECT_EQ(s.peakGammaDeg, 25.0);
  EXPECT_NEAR(s.beamAngleDeg, 92.839, 1e-3);
  EXPECT_NEAR(s.fieldAngleDeg, 106.806, 1e-3);
  EXPECT_NEAR(s.beamAngleCrossDeg, 70.663, 0.02);
  EXPECT_NEAR(s.fieldAngleCrossDeg, 92.449, 0.02);
}

TEST(Summary, NadirPeakFilesKeepTheirC0C180Figures) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  // Peaks at the nadir: the peak plane is C0-C180, and beam and field are what the old rule gave
  // (to the last bit: luxplan's output before this rule); across is C90-C270, as an independent
  // script walking the tables finds it.
  struct Expected {
    const char* file;
    double beam, field, beamCross, fieldCross;
  };
  for (const Expected& e :
       {Expected{"/ies/3.IES", 105.2563, 161.8861, 108.0582, 162.4194},
        Expected{"/ies/5.IES", 108.0, 162.0, 105.0, 161.375},
        Expected{"/ies/7.IES", 87.1154, 137.9286, 87.1154, 137.9286},
        Expected{"/ldt/fluorescent_luminaire.ldt", 113.0, 171.0, 115.4545, 162.4},
        Expected{"/ldt/sample_01.ldt", 29.5959, 79.8162, 59.3429, 85.4156},
        Expected{"/ldt/sample_05.ldt", 15.3216, 40.3458, 15.3216, 40.3458},
        // Lit to γ 90 in C90-C270 above 10 %: 2 × 90, the clamp's edge.
        Expected{"/ldt/symmetry_to_c0c180.ldt", 26.0732, 128.4030, 25.4705, 180.0}}) {
    SCOPED_TRACE(e.file);
    const Summary s = summarize(readFile(std::string(LUXPLAN_SHARED_DATA_DIR) + e.file));
    EXPECT_EQ(s.peakCDeg, 0.0);
    EXPECT_EQ(s.peakGammaDeg, 0.0);
    // Expected values rounded to 4 decimals.
    EXPECT_NEAR(s.beamAngleDeg, e.beam, 1e-4);
    EXPECT_NEAR(s.fieldAngleDeg, e.field, 1e-4);
    EXPECT_NEAR(s.beamAngleCrossDeg, e.beamCross, 1e-4);
    EXPECT_NEAR(s.fieldAngleCrossDeg, e.fieldCross, 1e-4);
  }
}

}  // namespace
}  // namespace luxplan::photometry
