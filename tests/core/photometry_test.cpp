// SPDX-License-Identifier: MIT
#include "luxplan/photometry/photometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "../shared_data.h"
#include "luxplan/core/error.h"
#include "luxplan/photometry/formats.h"

namespace luxplan::photometry {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// A full-circle table whose planes and γ nodes carry distinct values, for interpolation tests.
Photometry makeGrid(const std::vector<double>& c, const std::vector<double>& gamma,
                    double (*f)(double, double)) {
  std::vector<std::vector<double>> table(c.size(), std::vector<double>(gamma.size()));
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t g = 0; g < gamma.size(); ++g) table[i][g] = f(c[i], gamma[g]);
  return Photometry(c, gamma, table, Symmetry::None, Metadata{});
}

// Flux by averaging intensity(direction) over a Fibonacci lattice of `count` directions: an
// independent check of the closed-form cell integration and of the direction mapping.
double fibonacciFlux(const Photometry& photometry, int count) {
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  double sum = 0;
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = golden * i;
    sum += photometry.intensity(Vec3(r * std::cos(phi), r * std::sin(phi), z));
  }
  return 4.0 * kPi * sum / count;
}

TEST(Photometry, IsotropicFluxIsExact) {
  const Photometry source = Photometry::isotropic(1000.0);
  // A constant table integrates in closed form: only rounding separates it from 4π·I.
  EXPECT_NEAR(source.flux(), 1000.0, 1e-9 * 1000.0);
  EXPECT_NEAR(source.intensity(0.0, 0.0), 1000.0 / (4.0 * kPi), 1e-12);
  EXPECT_NEAR(source.intensity(123.0, 77.0), 1000.0 / (4.0 * kPi), 1e-12);
  EXPECT_NEAR(source.intensity(Vec3(0.3, -2.0, 5.0)), 1000.0 / (4.0 * kPi), 1e-12);
  EXPECT_EQ(source.symmetry(), Symmetry::Axial);
  EXPECT_EQ(source.metadata().sourceFormat, "built-in");
}

TEST(Photometry, LambertianFluxIsExactAndFollowsCosine) {
  const Photometry source = Photometry::lambertian(2000.0);
  EXPECT_NEAR(source.flux(), 2000.0, 1e-12 * 2000.0);
  const double i0 = source.intensity(0.0, 0.0);
  // Φ = π·I0; scaling the 1° piecewise-linear cosine to the exact flux raises I0 by the
  // chord error of linear interpolation, about Δγ²/12 = 2.5e-5 relative.
  EXPECT_NEAR(i0, 2000.0 / kPi, 1e-4 * i0);
  EXPECT_NEAR(source.intensity(0.0, 60.0), 0.5 * i0, 1e-9 * i0);  // a tabulated node
  EXPECT_NEAR(source.intensity(200.0, 45.5), i0 * std::cos(45.5 * kDeg), 5e-5 * i0);
  EXPECT_EQ(source.intensity(0.0, 90.0), 0.0);
  EXPECT_EQ(source.intensity(0.0, 135.0), 0.0);
  EXPECT_EQ(source.intensity(Vec3(0.0, 0.0, 1.0)), 0.0);
}

TEST(Photometry, BilinearMidwayValuesWithUnevenSteps) {
  const std::vector<double> c{0, 30, 90, 200, 360};
  const std::vector<double> gamma{0, 10, 40, 180};
  const Photometry p =
      makeGrid(c, gamma, [](double cDeg, double g) { return 100.0 + cDeg + 1000.0 * g; });
  // A function linear in C and in γ is reproduced exactly by bilinear interpolation.
  EXPECT_NEAR(p.intensity(15.0, 5.0), 100.0 + 15.0 + 5000.0, 1e-9);
  EXPECT_NEAR(p.intensity(60.0, 25.0), 100.0 + 60.0 + 25000.0, 1e-9);
  EXPECT_NEAR(p.intensity(145.0, 110.0), 100.0 + 145.0 + 110000.0, 1e-9);

  // A product term: midway in a cell the bilinear value is the mean of the four corners.
  const Photometry q = makeGrid(c, gamma, [](double cDeg, double g) { return cDeg * g; });
  const double corners = (30 * 10 + 90 * 10 + 30 * 40 + 90 * 40) / 4.0;
  EXPECT_NEAR(q.intensity(60.0, 25.0), corners, 1e-9);
}

TEST(Photometry, CWrapsAroundTheCircle) {
  const std::vector<double> c{0, 90, 180, 270, 360};
  const std::vector<double> gamma{0, 90, 180};
  // Periodic in C: 0 and 360 carry the same value.
  const Photometry p =
      makeGrid(c, gamma, [](double cDeg, double g) { return 10.0 + std::cos(cDeg * kDeg) + g; });
  EXPECT_NEAR(p.intensity(-45.0, 30.0), p.intensity(315.0, 30.0), 1e-12);
  EXPECT_NEAR(p.intensity(405.0, 30.0), p.intensity(45.0, 30.0), 1e-12);
  EXPECT_NEAR(p.intensity(-720.0, 30.0), p.intensity(0.0, 30.0), 1e-12);
  // Between C270 and C360 the interpolation runs into the C360 (= C0) plane.
  EXPECT_NEAR(p.intensity(315.0, 0.0), 10.0 + 0.5 * (0.0 + 1.0), 1e-12);
}

TEST(Photometry, DirectionMapsToCAndGamma) {
  const std::vector<double> c{0, 90, 180, 270, 360};
  const std::vector<double> gamma{0, 45, 90, 135, 180};
  const Photometry p =
      makeGrid(c, gamma, [](double cDeg, double g) { return 1.0 + cDeg + 1000.0 * g; });
  EXPECT_NEAR(p.intensity(Vec3(0, 0, -1)), p.intensity(0.0, 0.0), 1e-9);     // aim: nadir
  EXPECT_NEAR(p.intensity(Vec3(0, 0, 2)), p.intensity(0.0, 180.0), 1e-9);    // zenith
  EXPECT_NEAR(p.intensity(Vec3(1, 0, 0)), p.intensity(0.0, 90.0), 1e-9);     // C0 = +x
  EXPECT_NEAR(p.intensity(Vec3(0, 1, 0)), p.intensity(90.0, 90.0), 1e-9);    // C90 = +y
  EXPECT_NEAR(p.intensity(Vec3(-1, 0, 0)), p.intensity(180.0, 90.0), 1e-9);  // C180
  EXPECT_NEAR(p.intensity(Vec3(0, -3, 0)), p.intensity(270.0, 90.0), 1e-9);  // C270
  EXPECT_NEAR(p.intensity(Vec3(1, 0, -1)), p.intensity(0.0, 45.0), 1e-9);
  EXPECT_NEAR(p.intensity(Vec3(0, -1, 1)), p.intensity(270.0, 135.0), 1e-9);
}

TEST(Photometry, FluxOfLinearTablesMatchesClosedForm) {
  const std::vector<double> c{0, 20, 45, 90, 180, 300, 360};
  const std::vector<double> gamma{0, 5, 17, 60, 90, 91, 150, 180};
  // I = γ (in rad) is reproduced exactly by the interpolant: Φ = 2π ∫ γ sin γ dγ = 2π².
  const Photometry byGamma = makeGrid(c, gamma, [](double, double g) { return g * kDeg; });
  EXPECT_NEAR(byGamma.flux(), 2.0 * kPi * kPi, 1e-12 * 2.0 * kPi * kPi);
  // I = C (in rad): Φ = ∫ C dC · ∫ sin γ dγ = 2π² · 2.
  const Photometry byC = makeGrid(c, gamma, [](double cDeg, double) { return cDeg * kDeg; });
  EXPECT_NEAR(byC.flux(), 4.0 * kPi * kPi, 1e-12 * 4.0 * kPi * kPi);
}

TEST(Photometry, FluxAgreesWithDirectionSampling) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry p = readIes(LUXPLAN_SHARED_DATA_DIR "/ies/examp1.ies");
  // 200k lattice directions; measured agreement 4e-9 at 100k and 8e-10 at 400k directions.
  EXPECT_NEAR(fibonacciFlux(p, 200000), p.flux(), 1e-7 * p.flux());
}

Photometry quadrantTable() {
  const std::vector<double> c{0, 30, 90};
  const std::vector<double> gamma{0, 45, 90};
  std::vector<std::vector<double>> planes;
  planes.reserve(c.size());
  for (double cDeg : c) planes.push_back({100.0 + cDeg, 50.0 + cDeg, 0.0});
  return Photometry::fromMeasuredPlanes(c, gamma, planes, Symmetry::Quadrant, Metadata{});
}

TEST(Photometry, QuadrantSymmetryMirrorsBothPlanes) {
  const Photometry p = quadrantTable();
  EXPECT_EQ(p.symmetry(), Symmetry::Quadrant);
  EXPECT_EQ(p.cAngles(), (std::vector<double>{0, 30, 90, 150, 180, 210, 270, 330, 360}));
  for (double c : {0.0, 10.0, 30.0, 55.0, 90.0}) {
    for (double g : {0.0, 20.0, 45.0, 80.0}) {
      const double expected = p.intensity(c, g);
      EXPECT_NEAR(p.intensity(180.0 - c, g), expected, 1e-12) << c << " " << g;
      EXPECT_NEAR(p.intensity(180.0 + c, g), expected, 1e-12) << c << " " << g;
      EXPECT_NEAR(p.intensity(360.0 - c, g), expected, 1e-12) << c << " " << g;
    }
  }
  EXPECT_NEAR(p.intensity(30.0, 0.0), 130.0, 1e-12);
  EXPECT_NEAR(p.intensity(60.0, 0.0), 160.0, 1e-12);  // midway between C30 and C90
  // Measured only to γ = 90: nothing above.
  EXPECT_EQ(p.intensity(0.0, 120.0), 0.0);
}

TEST(Photometry, HalfPlaneSymmetries) {
  const std::vector<double> gamma{0, 90, 180};
  {
    const std::vector<double> c{0, 60, 180};
    const Photometry p = Photometry::fromMeasuredPlanes(c, gamma, {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}},
                                                        Symmetry::C0C180, Metadata{});
    for (double cDeg : {0.0, 20.0, 60.0, 120.0, 180.0})
      EXPECT_NEAR(p.intensity(360.0 - cDeg, 45.0), p.intensity(cDeg, 45.0), 1e-12);
    EXPECT_NEAR(p.intensity(300.0, 0.0), 4.0, 1e-12);
  }
  {
    const std::vector<double> c{90, 150, 270};
    const Photometry p = Photometry::fromMeasuredPlanes(c, gamma, {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}},
                                                        Symmetry::C90C270, Metadata{});
    for (double cDeg : {90.0, 120.0, 150.0, 200.0, 270.0})
      EXPECT_NEAR(p.intensity(180.0 - cDeg, 45.0), p.intensity(cDeg, 45.0), 1e-12);
    EXPECT_NEAR(p.intensity(30.0, 0.0), 4.0, 1e-12);  // mirror of C150
    EXPECT_NEAR(p.intensity(0.0, 0.0), p.intensity(180.0, 0.0), 1e-12);
  }
  {
    // A full circle measured to C270 only wraps from C270 back to C0.
    const std::vector<double> c{0, 90, 180, 270};
    const Photometry p = Photometry::fromMeasuredPlanes(
        c, gamma, {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {5, 5, 5}}, Symmetry::None, Metadata{});
    EXPECT_NEAR(p.intensity(315.0, 10.0), 3.0, 1e-12);
    EXPECT_NEAR(p.intensity(360.0, 10.0), 1.0, 1e-12);
  }
}

TEST(Photometry, MeasuredUpperHemisphereOnly) {
  // 90..180 measured: the lower hemisphere is dark and the flux is that of the upper half.
  const Photometry p = Photometry::fromMeasuredPlanes({0.0}, {90, 135, 180}, {{10, 10, 10}},
                                                      Symmetry::Axial, Metadata{});
  EXPECT_EQ(p.intensity(0.0, 45.0), 0.0);
  EXPECT_NEAR(p.intensity(77.0, 150.0), 10.0, 1e-12);
  // 2π·I over the upper half, plus the 1e-4° edge step below 90°: ~1e-6 relative.
  EXPECT_NEAR(p.flux(), 2.0 * kPi * 10.0, 2e-6 * 2.0 * kPi * 10.0);
}

TEST(Photometry, PeakAndScaled) {
  const Photometry p = quadrantTable();
  EXPECT_DOUBLE_EQ(p.peakIntensity(), 190.0);
  Metadata metadata;
  metadata.declaredFluxLm = 1000.0;
  metadata.inputPowerW = 10.0;
  const Photometry source =
      Photometry::fromMeasuredPlanes({0.0}, {0, 180}, {{5, 5}}, Symmetry::Axial, metadata);
  const Photometry doubled = source.scaled(2.0);
  EXPECT_NEAR(doubled.flux(), 2.0 * source.flux(), 1e-12 * source.flux());
  EXPECT_DOUBLE_EQ(doubled.intensity(10.0, 20.0), 10.0);
  EXPECT_DOUBLE_EQ(doubled.metadata().declaredFluxLm, 2000.0);
  EXPECT_DOUBLE_EQ(doubled.metadata().inputPowerW, 20.0);
  EXPECT_DOUBLE_EQ(doubled.peakIntensity(), 10.0);
}

TEST(Photometry, SymmetryNames) {
  EXPECT_STREQ(toString(Symmetry::None), "none");
  EXPECT_STREQ(toString(Symmetry::Axial), "axial");
  EXPECT_STREQ(toString(Symmetry::C0C180), "C0-C180");
  EXPECT_STREQ(toString(Symmetry::C90C270), "C90-C270");
  EXPECT_STREQ(toString(Symmetry::Quadrant), "quadrant");
}

TEST(ReadFile, DispatchesOnExtensionCaseInsensitively) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  EXPECT_EQ(readFile(LUXPLAN_SHARED_DATA_DIR "/ies/3.IES").metadata().sourceFormat,
            "IES LM-63-2002");
  EXPECT_EQ(readFile(LUXPLAN_SHARED_DATA_DIR "/ldt/sample_05.ldt").metadata().sourceFormat,
            "EULUMDAT");
  EXPECT_THROW(readFile("luminaire.txt"), luxplan::Error);
  EXPECT_THROW(readFile("/nonexistent/luminaire.ies"), luxplan::Error);
}

// The table of formats is what the CLI's help, the GUI's dialogs and the error list.
TEST(Formats, OneTableNamesEveryFormatAndItsExtensions) {
  ASSERT_EQ(formats().size(), 2u);
  EXPECT_STREQ(formatOf("a/B.LDT")->name, "EULUMDAT");
  EXPECT_STREQ(formatOf("lamp.Ies")->name, "IES LM-63");
  EXPECT_EQ(formatOf("lamp.txt"), nullptr);
  EXPECT_EQ(formatOf("ies"), nullptr);
  EXPECT_EQ(extensionsInWords(), ".ies or .ldt");
  EXPECT_EQ(namesInWords(), "IES LM-63 or EULUMDAT");
  EXPECT_EQ(fileDialogFilter(), "Photometry (*.ies *.IES *.ldt *.LDT)");
  try {
    readFile("luminaire.txt");
    FAIL() << "a .txt file was read";
  } catch (const luxplan::Error& e) {
    EXPECT_STREQ(e.what(),
                 "luminaire.txt: unknown photometry file type '.txt' (expected .ies or .ldt)");
  }
}

}  // namespace
}  // namespace luxplan::photometry
