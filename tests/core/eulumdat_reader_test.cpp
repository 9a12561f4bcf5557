// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../shared_data.h"
#include "luxplan/core/error.h"
#include "luxplan/photometry/photometry.h"
#include "test_files.h"

namespace luxplan::photometry {
namespace {

using luxplan::testing::readText;
using luxplan::testing::replaced;
using luxplan::testing::writeTemp;

const std::string kLdtDir = LUXPLAN_SHARED_DATA_DIR "/ldt";

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

// sample_05.ldt with some of its 1-based lines replaced.
std::string sample05With(const std::vector<std::pair<int, std::string>>& changes) {
  auto lines = splitLines(readText(kLdtDir + "/sample_05.ldt"));
  for (const auto& [line, value] : changes) lines.at(static_cast<std::size_t>(line - 1)) = value;
  return joinLines(lines);
}
std::string sample05With(int line, const std::string& value) {
  return sample05With({{line, value}});
}

Error ldtError(const std::string& name, const std::string& text) {
  return luxplan::testing::errorOf([](const std::filesystem::path& f) { readEulumdat(f); }, name,
                                   text);
}

struct LampSet {
  int lamps = 1;
  double fluxLm = 1000;
  double watts = 10;
};

// A EULUMDAT file; `planes` holds the stored planes in file order, `cAngles` all Mc angles.
std::string syntheticLdt(int isym, const std::vector<double>& cAngles,
                         const std::vector<double>& gamma,
                         const std::vector<std::vector<double>>& planes,
                         const std::vector<LampSet>& sets = {LampSet{}}, double lorl = 80.0) {
  std::ostringstream out;
  out << "ACME\n1\n" << isym << "\n" << cAngles.size() << "\n0\n" << gamma.size() << "\n0\n";
  out << "R1\nSynthetic\nSYN-1\nsyn.ldt\n2025-01-01\n100\n100\n50\n90\n90\n10\n10\n10\n10\n";
  out << "100\n" << lorl << "\n1\n0\n" << sets.size() << "\n";
  for (const LampSet& set : sets)
    out << set.lamps << "\nLED\n" << set.fluxLm << "\n3000 K\n80\n" << set.watts << "\n";
  for (int i = 0; i < 10; ++i) out << "0.5\n";
  for (double c : cAngles) out << c << "\n";
  for (double g : gamma) out << g << "\n";
  for (const auto& plane : planes)
    for (double value : plane) out << value << "\n";
  return out.str();
}

TEST(EulumdatReader, ParsesEveryFile) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kLdtDir)) {
    // reference/ beside the files holds other programs' tables of them (SOURCES.md).
    if (!entry.is_regular_file() || entry.path().extension() != ".ldt") continue;
    SCOPED_TRACE(entry.path().string());
    const Photometry p = readEulumdat(entry.path());
    EXPECT_GT(p.flux(), 0.0);
    EXPECT_EQ(p.metadata().sourceFormat, "EULUMDAT");
    ++count;
  }
  EXPECT_EQ(count, 4);
}

TEST(EulumdatReader, AxialSample05) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry p = readEulumdat(kLdtDir + "/sample_05.ldt");
  const Metadata& m = p.metadata();
  EXPECT_EQ(p.symmetry(), Symmetry::Axial);
  EXPECT_EQ(m.name, "sample_05");
  EXPECT_EQ(m.manufacturer, "company");
  EXPECT_DOUBLE_EQ(m.declaredFluxLm, 1014.0);
  EXPECT_DOUBLE_EQ(m.lightOutputRatio, 1.001);
  EXPECT_DOUBLE_EQ(m.inputPowerW, 12.1);
  EXPECT_DOUBLE_EQ(m.lengthM, 0.075);  // luminous area, mm → m
  EXPECT_DOUBLE_EQ(m.heightM, 0.083);
  // cd/klm × 1014 lm / 1000.
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 0.0), 5089.3 * 1.014);
  EXPECT_DOUBLE_EQ(p.intensity(123.0, 5.0), 3651.866667 * 1.014);

  // Integrated luminaire flux vs lamp flux × LORL = 1015.0 lm. This 15° beam is tabulated
  // at 5° γ steps, too coarse for its nadir peak (5089 → 3652 → 1571 cd/klm at 0, 5, 10°):
  // the same table integrates to 1.0244 (bilinear, ours), 1.0146 (zonal sum), 0.986
  // (trapezoid in I sin γ) and 1.007 (cubic) times the declared flux. The 2.4 % is the
  // table's, not the integration's; the pin below guards the integration itself.
  const double declared = m.declaredFluxLm * m.lightOutputRatio;
  EXPECT_NEAR(p.flux() / declared, 1.0, 0.03);
  EXPECT_NEAR(p.flux(), 1039.805, 0.01);
}

TEST(EulumdatReader, QuadrantFluorescentAgreesWithItsLor) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry p = readEulumdat(kLdtDir + "/fluorescent_luminaire.ldt");
  const Metadata& m = p.metadata();
  EXPECT_EQ(p.symmetry(), Symmetry::Quadrant);
  EXPECT_EQ(m.name, "fluorescent_luminaire");  // name and number lines are empty
  EXPECT_DOUBLE_EQ(m.declaredFluxLm, 8100.0);
  EXPECT_DOUBLE_EQ(m.lightOutputRatio, 0.403);
  EXPECT_DOUBLE_EQ(m.inputPowerW, 120.0);
  // γ 0..90 only: nothing above 90°.
  EXPECT_EQ(p.intensity(0.0, 95.0), 0.0);
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 90.0), 10.0 * 8.1);
  for (double c : {15.0, 40.0, 75.0})
    EXPECT_DOUBLE_EQ(p.intensity(180.0 + c, 30.0), p.intensity(c, 30.0));
  // Measured 3262.74 lm vs 8100 × 0.403 = 3264.3 lm (−0.05 %); LORL has 3 digits (±0.12 %).
  EXPECT_NEAR(p.flux() / (m.declaredFluxLm * m.lightOutputRatio), 1.0, 0.003);
}

TEST(EulumdatReader, QuadrantSample01AgreesWithItsLor) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry p = readEulumdat(kLdtDir + "/sample_01.ldt");
  EXPECT_EQ(p.symmetry(), Symmetry::Quadrant);
  EXPECT_DOUBLE_EQ(p.metadata().declaredFluxLm, 12334.0);
  EXPECT_DOUBLE_EQ(p.metadata().inputPowerW, 66.8);
  // Measured 12417.1 lm vs 12334 lm × 1.00 (+0.67 %; zonal sum of the same table +0.41 %):
  // a 30° beam at 5° γ steps, the discretisation seen in sample_05, smaller.
  EXPECT_NEAR(p.flux() / 12334.0, 1.0, 0.01);
}

TEST(EulumdatReader, AbsolutePhotometryDeclaresNoLampFlux) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  // symmetry_to_c0c180.ldt: −2 lamps, i.e. absolute photometry; the 1000 lm field is the
  // luminaire's flux and the values are cd/klm of it (× 1000 / 1000 here). We report no lamp
  // flux (declaredFluxLm = 0). This dummy file's table integrates to 3140.8 lm, so its 1000 lm
  // is not consistent with its own intensities under any reading.
  const Photometry p = readEulumdat(kLdtDir + "/symmetry_to_c0c180.ldt");
  EXPECT_EQ(p.metadata().declaredFluxLm, 0.0);
  EXPECT_DOUBLE_EQ(p.metadata().lightOutputRatio, 1.0);
  EXPECT_EQ(p.symmetry(), Symmetry::C0C180);
  EXPECT_EQ(p.metadata().manufacturer, "ACME Inc.");
  EXPECT_EQ(p.metadata().name, "Dummy LDT file");
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 0.0), 2200.0);
  for (double c : {10.0, 45.0, 90.0, 170.0})
    EXPECT_DOUBLE_EQ(p.intensity(360.0 - c, 20.0), p.intensity(c, 20.0));
  EXPECT_NEAR(p.flux(), 3140.83, 0.01);
  EXPECT_EQ(summarize(p).lightOutputRatio, 1.0);
}

TEST(EulumdatReader, Isym3StoresC270ThroughC0ToC90) {
  const std::vector<double> c{0, 45, 90, 135, 180, 225, 270, 315};
  const std::vector<double> gamma{0, 90, 180};
  // Stored planes: C270, C315, C0, C45, C90 (spec: Mc1 = 3·Mc/4 + 1, Mc2 = Mc1 + Mc/2).
  const std::vector<std::vector<double>> planes{
      {270, 270, 270}, {315, 315, 315}, {1000, 1000, 1000}, {45, 45, 45}, {90, 90, 90}};
  const Photometry p = readEulumdat(writeTemp("isym3.ldt", syntheticLdt(3, c, gamma, planes)));
  EXPECT_EQ(p.symmetry(), Symmetry::C90C270);
  // cd/klm × 1000 lm / 1000 = the stored values.
  EXPECT_DOUBLE_EQ(p.intensity(270.0, 45.0), 270.0);
  EXPECT_DOUBLE_EQ(p.intensity(315.0, 45.0), 315.0);
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 45.0), 1000.0);
  EXPECT_DOUBLE_EQ(p.intensity(45.0, 45.0), 45.0);
  EXPECT_DOUBLE_EQ(p.intensity(90.0, 45.0), 90.0);
  // Mirrored about the C90–C270 plane: I(C) = I(180 − C).
  EXPECT_DOUBLE_EQ(p.intensity(135.0, 45.0), 45.0);
  EXPECT_DOUBLE_EQ(p.intensity(180.0, 45.0), 1000.0);
  EXPECT_DOUBLE_EQ(p.intensity(225.0, 45.0), 315.0);
}

TEST(EulumdatReader, Isym2And4ExpandByMirroring) {
  const std::vector<double> c{0, 45, 90, 135, 180, 225, 270, 315};
  const std::vector<double> gamma{0, 90, 180};
  const Photometry half = readEulumdat(writeTemp(
      "isym2.ldt",
      syntheticLdt(2, c, gamma, {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}, {5, 5, 5}})));
  EXPECT_EQ(half.symmetry(), Symmetry::C0C180);
  EXPECT_DOUBLE_EQ(half.intensity(315.0, 10.0), 2.0);
  EXPECT_DOUBLE_EQ(half.intensity(180.0, 10.0), 5.0);
  const Photometry quarter = readEulumdat(
      writeTemp("isym4.ldt", syntheticLdt(4, c, gamma, {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}})));
  EXPECT_EQ(quarter.symmetry(), Symmetry::Quadrant);
  EXPECT_DOUBLE_EQ(quarter.intensity(135.0, 10.0), 2.0);
  EXPECT_DOUBLE_EQ(quarter.intensity(225.0, 10.0), 2.0);
  EXPECT_DOUBLE_EQ(quarter.intensity(315.0, 10.0), 2.0);
  EXPECT_DOUBLE_EQ(quarter.intensity(180.0, 10.0), 1.0);
}

TEST(EulumdatReader, NonEquidistantAnglesAndNoSymmetry) {
  // Dc = Dg = 0: angles listed one by one, unevenly.
  const std::vector<double> c{0, 10, 30, 90, 200, 300};
  const std::vector<double> gamma{0, 5, 20, 60, 120, 180};
  std::vector<std::vector<double>> planes;
  for (double cDeg : c) {
    std::vector<double> plane;
    plane.reserve(gamma.size());
    for (double g : gamma) plane.push_back(100.0 + cDeg + 2.0 * g);
    planes.push_back(plane);
  }
  const Photometry p = readEulumdat(writeTemp("uneven.ldt", syntheticLdt(0, c, gamma, planes)));
  EXPECT_EQ(p.symmetry(), Symmetry::None);
  EXPECT_DOUBLE_EQ(p.intensity(30.0, 20.0), 100.0 + 30.0 + 40.0);
  EXPECT_NEAR(p.intensity(145.0, 40.0), 100.0 + 145.0 + 80.0, 1e-9);  // linear: exact
  // Between C300 and C360 (= C0) the table wraps.
  EXPECT_NEAR(p.intensity(330.0, 0.0), 100.0 + 0.5 * 300.0, 1e-9);
}

TEST(EulumdatReader, LampSetsAddUp) {
  const std::vector<double> c{0};
  const std::vector<double> gamma{0, 90, 180};
  const Photometry p = readEulumdat(writeTemp(
      "two_sets.ldt",
      syntheticLdt(1, c, gamma, {{100, 50, 0}}, {{2, 600.0, 20.0}, {1, 400.0, 8.5}}, 75.0)));
  EXPECT_DOUBLE_EQ(p.metadata().declaredFluxLm, 1000.0);
  EXPECT_DOUBLE_EQ(p.metadata().inputPowerW, 28.5);
  EXPECT_DOUBLE_EQ(p.metadata().lightOutputRatio, 0.75);
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 0.0), 100.0);  // cd/klm × 1000 lm
  EXPECT_EQ(p.metadata().name, "Synthetic");
}

TEST(EulumdatReader, CrLfAndTrailingBlankLines) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  std::string crlf;
  for (char ch : readText(kLdtDir + "/sample_05.ldt")) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  crlf += "\r\n\r\n  \r\n";
  EXPECT_EQ(readEulumdat(writeTemp("crlf.ldt", crlf)).candela(),
            readEulumdat(kLdtDir + "/sample_05.ldt").candela());
}

TEST(EulumdatReader, Errors) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  auto lines = splitLines(readText(kLdtDir + "/sample_05.ldt"));
  lines.resize(lines.size() - 10);
  const std::string truncated = joinLines(lines);
  lines.resize(50);
  const std::string veryShort = joinLines(lines);
  struct Case {
    const char* name;
    std::string text;
    int line;
    const char* message;
  };
  const std::vector<Case> cases{
      {"truncated.ldt", truncated, 130, "expected 37 intensity values, found 27"},
      {"very_short.ldt", veryShort, 50, "expected 24 C angles, found 8"},
      {"non_numeric.ldt", sample05With(4, "2x4"), 4, "is not a number"},
      {"nan.ldt", sample05With(110, "nan"), 110, "not a finite number"},
      {"isym.ldt", sample05With(3, "5"), 3, "Isym is 5"},
      {"mc_zero.ldt", sample05With(4, "0"), 4, "Mc is 0"},
      {"mc_absurd.ldt", sample05With(4, "240000"), 4, "Mc is 240000"},
      {"ng_absurd.ldt", sample05With(6, "99999"), 6, "Ng is 99999"},
      {"negative.ldt", sample05With(105, "-3651.8"), 105, "negative luminous intensity"},
      {"c_order.ldt", sample05With(45, "10"), 45, "C angles not ascending"},
      {"gamma_order.ldt", sample05With(70, "5"), 70, "gamma angles not ascending"},
      {"no_flux.ldt", sample05With(29, "0"), 32, "no luminous flux"},
      {"isym4_counts.ldt", sample05With(3, "4"), 140, "expected 259 intensity values, found 37"},
      {"isym2_angles.ldt", sample05With({{3, "2"}, {55, "181"}}), 55, "needs C angle 180"},
      // Each factor finite, their product not (it aborted in the Photometry constructor).
      {"conversion_overflow.ldt", sample05With(24, "1e306"), 104, "= inf cd"},
      {"conversion_absurd.ldt", sample05With(24, "1e6"), 104, "cd (at most 1e+09 cd)"},
      {"flux_absurd.ldt", sample05With(29, "2e8"), 29,
       "total luminous flux of lamp set 1 is 2e+08 lm"},
      {"watts_absurd.ldt", sample05With(32, "2e6"), 32, "wattage of lamp set 1 is 2e+06 W"},
      {"area_absurd.ldt", sample05With(16, "2e5"), 16,
       "length/diameter of luminous area is 200000 mm"},
      {"lorl_absurd.ldt", sample05With(23, "1e5"), 23, "LORL is 100000 %"},
      {"watts_tiny.ldt", sample05With(32, "1e-300"), 32, "wattage of lamp set 1 is 1e-300 W"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Error error = ldtError(c.name, c.text);
    EXPECT_EQ(error.line(), c.line) << error.what();
    EXPECT_NE(error.message().find(c.message), std::string::npos) << error.what();
  }
}

// Manufacturers' files are Windows-1252 more often than UTF-8: the names come out as UTF-8.
TEST(EulumdatReader, Windows1252TextBecomesUtf8) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry latin =
      readEulumdat(writeTemp("latin.ldt", sample05With({{1, "J\xe4ger & S\xf6hne \x80"},
                                                        {9,
                                                         "Stra\xdf"
                                                         "e 30\xb0"}})));
  EXPECT_EQ(latin.metadata().manufacturer, "J\u00e4ger & S\u00f6hne \u20ac");
  EXPECT_EQ(latin.metadata().name, "Stra\u00dfe 30\u00b0");
  // Already UTF-8: unchanged.
  const Photometry utf8 = readEulumdat(writeTemp("utf8.ldt", sample05With(1, "J\u00e4ger \u00b5")));
  EXPECT_EQ(utf8.metadata().manufacturer, "J\u00e4ger \u00b5");
}

// Ra from the colour rendering field of the lamp sets (a number or a CIE group); "0", as the
// shared files write it, gives none. The luminous area is a disc with a cylindrical side.
TEST(EulumdatReader, ColourRenderingAndLuminousArea) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry plain = readEulumdat(kLdtDir + "/sample_05.ldt");
  EXPECT_FALSE(plain.metadata().colourRendering);
  const LuminousArea& area = plain.metadata().luminousArea;
  EXPECT_EQ(area.shape, LuminousArea::Shape::Disc);
  EXPECT_DOUBLE_EQ(area.sizeX, 0.075);
  EXPECT_DOUBLE_EQ(area.heightC0, 0.083);
  const auto group = writeTemp("group.ldt", sample05With(31, "1A"));
  EXPECT_DOUBLE_EQ(*readEulumdat(group).metadata().colourRendering, 90);
  const auto number = writeTemp("number.ldt", sample05With(31, "Ra 83"));
  EXPECT_DOUBLE_EQ(*readEulumdat(number).metadata().colourRendering, 83);
  const auto synthetic =
      writeTemp("synthetic.ldt", syntheticLdt(1, {0}, {0, 90, 180}, {{100, 50, 0}}));
  EXPECT_DOUBLE_EQ(*readEulumdat(synthetic).metadata().colourRendering, 80);
}

// The colour temperature from the first lamp set's colour appearance, as the IFC export writes
// it; "0", as the shared files write it, gives none.
TEST(EulumdatReader, ColourTemperatureFromTheColourAppearance) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  EXPECT_FALSE(readEulumdat(kLdtDir + "/sample_05.ldt").metadata().colourTemperatureK);
  EXPECT_DOUBLE_EQ(
      *readEulumdat(writeTemp("cct.ldt", sample05With(30, "3000 K"))).metadata().colourTemperatureK,
      3000);
  EXPECT_DOUBLE_EQ(
      *readEulumdat(writeTemp("code.ldt", sample05With(30, "840"))).metadata().colourTemperatureK,
      4000);
}

TEST(ColourTemperature, KelvinAndCieCodesAsFilesWriteThem) {
  EXPECT_DOUBLE_EQ(*parseColourTemperature("3000"), 3000);
  EXPECT_DOUBLE_EQ(*parseColourTemperature("4000 K"), 4000);
  EXPECT_DOUBLE_EQ(*parseColourTemperature("6500K"), 6500);
  EXPECT_DOUBLE_EQ(*parseColourTemperature("830"), 3000);
  EXPECT_DOUBLE_EQ(*parseColourTemperature("927"), 2700);
  for (const char* none : {"", "0", "WW", "100", "12 W", "123456", "999", "30000"})
    EXPECT_FALSE(parseColourTemperature(none)) << none;
}

TEST(ColourRendering, NumbersAndGroupsAsFilesWriteThem) {
  EXPECT_DOUBLE_EQ(*parseColourRendering("80"), 80);
  EXPECT_DOUBLE_EQ(*parseColourRendering(" Ra>=90 "), 90);
  EXPECT_DOUBLE_EQ(*parseColourRendering("CRI95"), 95);
  EXPECT_DOUBLE_EQ(*parseColourRendering("80-89"), 80);
  EXPECT_DOUBLE_EQ(*parseColourRendering("\u2265 80"), 80);
  EXPECT_DOUBLE_EQ(*parseColourRendering("1b"), 80);
  EXPECT_DOUBLE_EQ(*parseColourRendering("2A"), 70);
  EXPECT_DOUBLE_EQ(*parseColourRendering("3"), 40);
  for (const char* none : {"", "0", "-", "n/a", "2025", "5"})
    EXPECT_FALSE(parseColourRendering(none)) << none;
}

}  // namespace
}  // namespace luxplan::photometry
