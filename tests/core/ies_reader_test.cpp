// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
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

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
const std::string kIesDir = LUXPLAN_SHARED_DATA_DIR "/ies";

// The error readIes throws for `text`, written to a temporary file.
Error iesError(const std::string& name, const std::string& text) {
  return luxplan::testing::errorOf([](const std::filesystem::path& f) { readIes(f); }, name, text);
}

// The zonal-lumen sum of a table (each node's intensity times the solid angle of the cell
// around it), the method photometric reports use; independent of the reader's integration.
double zonalFlux(const Photometry& p) {
  const auto& c = p.cAngles();
  const auto& g = p.gammaAngles();
  double flux = 0;
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    // Plane i owns [mid(i-1, i), mid(i, i+1)], C0 also the wrap-around half-cell below C360.
    double width = 0.5 * (c[i + 1] - c[i]);
    width += i == 0 ? 0.5 * (c.back() - c[c.size() - 2]) : 0.5 * (c[i] - c[i - 1]);
    for (std::size_t k = 0; k < g.size(); ++k) {
      const double lo = k == 0 ? 0.0 : 0.5 * (g[k - 1] + g[k]);
      const double hi = k + 1 == g.size() ? 180.0 : 0.5 * (g[k] + g[k + 1]);
      flux += p.candela()[i][k] * width * kDeg * (std::cos(lo * kDeg) - std::cos(hi * kDeg));
    }
  }
  return flux;
}

// A small LM-63-2002 file: `candela(h, v)` at every (horizontal, vertical) angle.
std::string syntheticIes(int photometricType, const std::vector<double>& vertical,
                         const std::vector<double>& horizontal,
                         const std::function<double(double, double)>& candela) {
  std::ostringstream out;
  out << "IESNA:LM-63-2002\n[TEST] synthetic\n[LUMCAT] SYN-1\nTILT=NONE\n";
  out << "1 1000 1 " << vertical.size() << " " << horizontal.size() << " " << photometricType
      << " 2 0.1 0.2 0\n1 1 10\n";
  for (double v : vertical) out << v << " ";
  out << "\n";
  for (double h : horizontal) out << h << " ";
  out << "\n";
  for (double h : horizontal) {
    for (double v : vertical) out << candela(h, v) << " ";
    out << "\n";
  }
  return out.str();
}

std::vector<double> range(double first, double last, double step) {
  std::vector<double> values;
  for (double value = first; value <= last + 1e-9; value += step) values.push_back(value);
  return values;
}

TEST(IesReader, ParsesEveryFile) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kIesDir)) {
    SCOPED_TRACE(entry.path().string());
    const Photometry p = readIes(entry.path());
    EXPECT_GT(p.flux(), 0.0);
    EXPECT_EQ(p.cAngles().front(), 0.0);
    EXPECT_EQ(p.cAngles().back(), 360.0);
    ++count;
  }
  EXPECT_EQ(count, 8);
}

TEST(IesReader, Examp1HeaderAndTable) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry p = readIes(kIesDir + "/examp1.ies");
  const Metadata& m = p.metadata();
  EXPECT_EQ(m.sourceFormat, "IES LM-63-1995");  // first line "IESNA95"
  EXPECT_EQ(m.name, "251602SN-12EO");
  EXPECT_EQ(m.manufacturer, "Ledalite Architectural Products  604-888-6811");
  EXPECT_EQ(p.symmetry(), Symmetry::Quadrant);
  EXPECT_DOUBLE_EQ(m.declaredFluxLm, 2 * 2900.0);
  EXPECT_DOUBLE_EQ(m.inputPowerW, 63.7);
  EXPECT_DOUBLE_EQ(m.lightOutputRatio, 0.0);
  EXPECT_NEAR(m.widthM, 0.85 * 0.3048, 1e-12);  // feet
  EXPECT_NEAR(m.lengthM, 4.04 * 0.3048, 1e-12);
  EXPECT_NEAR(m.heightM, 0.292 * 0.3048, 1e-12);
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 0.0), 778.4);
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 2.5), 777.6);
  EXPECT_DOUBLE_EQ(p.intensity(22.5, 2.5), 778.7);  // second plane
  // Quadrant symmetry: I(C) = I(180 − C) = I(180 + C) = I(360 − C).
  for (double c : {22.5, 45.0, 67.5, 30.0})
    for (double g : {2.5, 40.0, 120.0}) {
      EXPECT_DOUBLE_EQ(p.intensity(180.0 - c, g), p.intensity(c, g));
      EXPECT_DOUBLE_EQ(p.intensity(180.0 + c, g), p.intensity(c, g));
      EXPECT_DOUBLE_EQ(p.intensity(360.0 - c, g), p.intensity(c, g));
    }
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 180.0), 801.4);  // the file measures the upper hemisphere
}

TEST(IesReader, Examp1FluxAgreesWithZonalSumAndGivesItsEfficiency) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry p = readIes(kIesDir + "/examp1.ies");
  // The file declares 2 × 2900 lm of lamps but no efficiency; what it implies is its table.
  // The zonal-lumen sum of the same 2.5° table differs from the exact bilinear integral by
  // the curvature of the distribution over a step: measured 5296.29 vs 5296.65 lm (7e-5).
  EXPECT_NEAR(p.flux(), zonalFlux(p), 3e-4 * p.flux());
  EXPECT_NEAR(p.flux(), 5296.65, 0.01);
  const Summary summary = summarize(p);
  EXPECT_NEAR(summary.lightOutputRatio, 5296.65 / 5800.0, 1e-5);  // 0.913
  EXPECT_NEAR(summary.efficacyLmPerW, 5296.65 / 63.7, 1e-3);
}

TEST(IesReader, AbsolutePhotometryMatchesTheLabsLumens) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  // 5.IES and 7.IES are absolute (lumens per lamp −1) and state the lab's integrated flux in
  // [_ABSOLUTELUMENS], rounded to 1 lm. Measured: 753.64 vs 754 (−0.05 %), 531.80 vs 532
  // (−0.04 %): the rounding (≤ 0.1 %) and the 2.5° discretisation (a few 0.01 %).
  const Photometry five = readIes(kIesDir + "/5.IES");
  EXPECT_EQ(five.metadata().declaredFluxLm, 0.0);
  EXPECT_EQ(five.symmetry(), Symmetry::Quadrant);
  EXPECT_NEAR(five.flux(), 754.0, 0.002 * 754.0);
  EXPECT_DOUBLE_EQ(five.metadata().inputPowerW, 9.39);
  EXPECT_EQ(five.metadata().name,
            "BOA2-10D10+BOA2LED-40N / BOA2P-10D10-40N-S (TRIMLESS RECESSED / PENDENT)");
  EXPECT_EQ(five.metadata().manufacturer, "RAB LIGHTING INC.");

  const Photometry seven = readIes(kIesDir + "/7.IES");
  EXPECT_EQ(seven.symmetry(), Symmetry::Axial);
  EXPECT_NEAR(seven.flux(), 532.0, 0.002 * 532.0);
  EXPECT_NEAR(seven.metadata().widthM, -0.453125 * 0.3048, 1e-12);  // round opening

  const Summary summary = summarize(seven);
  EXPECT_EQ(summary.declaredFluxLm, 0.0);
  EXPECT_EQ(summary.lightOutputRatio, 0.0);  // no lamp flux, no ratio
  EXPECT_NEAR(summary.efficacyLmPerW, seven.flux() / 8.64, 1e-9);
}

TEST(IesReader, MultiplierAndFullCircle) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry p = readIes(kIesDir + "/3.IES");
  EXPECT_EQ(p.symmetry(), Symmetry::None);
  EXPECT_EQ(p.metadata().declaredFluxLm, 0.0);
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 0.0), 4895.584 * 1.0043784);
  EXPECT_DOUBLE_EQ(p.intensity(0.0, 5.0), 4868.42 * 1.0043784);
  EXPECT_DOUBLE_EQ(p.intensity(15.0, 5.0), 4869.76 * 1.0043784);
  EXPECT_DOUBLE_EQ(p.metadata().widthM, 0.21);  // metres
  // No lab value in the file. Photometric Toolbox reports 13359.57 lm for this RAB file
  // (github.com/echowuzangye/CU-calculations-based-on-IES-file, ies/ies_summary.md); we get
  // 13348.44 (−0.08 %), the 5° × 15° table integrated two ways.
  EXPECT_NEAR(p.flux(), 13359.57, 0.002 * 13359.57);
}

TEST(IesReader, LampLumensGiveTheEfficiency) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry p = readIes(kIesDir + "/ASA_15M_R2.ies");
  EXPECT_EQ(p.symmetry(), Symmetry::C0C180);
  EXPECT_DOUBLE_EQ(p.metadata().declaredFluxLm, 13000.0);
  for (double c : {10.0, 45.0, 100.0, 177.5})
    EXPECT_DOUBLE_EQ(p.intensity(360.0 - c, 60.0), p.intensity(c, 60.0));
  // Relative photometry without a declared efficiency: the integrated flux over the lamp
  // flux is the luminaire's efficiency; measured 9560.83 lm, 0.735 — plausible for a full
  // cutoff area light. The zonal sum agrees to 1e-5.
  EXPECT_NEAR(p.flux(), zonalFlux(p), 1e-4 * p.flux());
  EXPECT_NEAR(summarize(p).lightOutputRatio, 9560.83 / 13000.0, 1e-5);
}

TEST(IesReader, UnitsAndRoundOpenings) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const Photometry feet = readIes(kIesDir + "/imperial_units.ies");
  EXPECT_NEAR(feet.metadata().widthM, 0.12 * 0.3048, 1e-12);
  EXPECT_NEAR(feet.metadata().lengthM, 0.34 * 0.3048, 1e-12);
  EXPECT_NEAR(feet.metadata().heightM, 0.56 * 0.3048, 1e-12);
  const Photometry round = readIes(kIesDir + "/round_opening_with_height.ies");
  EXPECT_DOUBLE_EQ(round.metadata().widthM, -0.12);  // negative: a round opening
  EXPECT_DOUBLE_EQ(round.metadata().lengthM, 0.0);
  EXPECT_DOUBLE_EQ(round.metadata().heightM, 0.34);
  EXPECT_DOUBLE_EQ(round.intensity(0.0, 0.0), 2200.0);
  EXPECT_EQ(readIes(kIesDir + "/label_lines.ies").metadata().name, "BD0150");
}

TEST(IesReader, KeywordFallbacksForTheName) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string text = readText(kIesDir + "/7.IES");
  const std::string noLumcat = replaced(text, "[LUMCAT]DLED6R8Y\r\n", "");
  EXPECT_EQ(readIes(writeTemp("no_lumcat.ies", noLumcat)).metadata().name.substr(0, 33),
            "FABRICATED METAL FRAME WITH FABRI");
  std::string bare = replaced(noLumcat, "[LUMINAIRE]", "[LUMINAIRE_X]");
  EXPECT_EQ(readIes(writeTemp("bare_name.ies", bare)).metadata().name, "bare_name");
}

TEST(IesReader, TiltIncludeIsParsedAndSkipped) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string text = readText(kIesDir + "/examp1.ies");
  const std::string included =
      replaced(text, "TILT=NONE\n", "TILT=INCLUDE\n1\n3\n0 45 90\n1.0 0.95, 0.9\n");
  const Photometry a = readIes(kIesDir + "/examp1.ies");
  const Photometry b = readIes(writeTemp("tilt_include.ies", included));
  EXPECT_EQ(a.candela(), b.candela());

  const Error error = iesError("tilt_bad.ies", replaced(included, "1\n3\n", "1\n3000000\n"));
  EXPECT_EQ(error.line(), 17);
}

TEST(IesReader, TiltFileIsAClearError) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string text =
      replaced(readText(kIesDir + "/examp1.ies"), "TILT=NONE", "TILT=lamp_tilt.dat");
  const Error error = iesError("tilt_file.ies", text);
  EXPECT_EQ(error.line(), 15);
  EXPECT_NE(error.message().find("TILT file 'lamp_tilt.dat' is not supported"), std::string::npos)
      << error.what();
  EXPECT_NE(std::string(error.what()).find("tilt_file.ies:15"), std::string::npos);
}

TEST(IesReader, TruncatedFileNamesWhatIsMissing) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  std::string text = readText(kIesDir + "/examp1.ies");
  // Drop the last three lines: 13 + 12 + 11 of the 73 × 5 values.
  for (int i = 0; i < 3; ++i) text.erase(text.rfind('\n', text.size() - 2) + 1);
  const Error error = iesError("truncated.ies", text);
  EXPECT_NE(error.message().find("expected 365 candela values, found 329"), std::string::npos)
      << error.what();
  EXPECT_EQ(error.line(), 50);  // the last line

  // Cut inside the angles.
  const std::string header = text.substr(0, text.find(" 52.5 55"));
  const Error early = iesError("truncated_angles.ies", header);
  EXPECT_NE(early.message().find("expected 73 vertical angles, found 21"), std::string::npos)
      << early.what();
}

TEST(IesReader, BadNumbersAndCounts) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string text = readText(kIesDir + "/examp1.ies");
  const std::string counts = "2 2900 1.0 73 5 1 1 0.85 4.04 .292";
  struct Case {
    const char* name;
    std::string text;
    int line;
    const char* message;
  };
  const std::vector<Case> cases{
      {"non_numeric.ies", replaced(text, "778.4 777.6", "778.4 77x.6"), 24, "not a number"},
      {"nan.ies", replaced(text, "778.4 777.6", "778.4 nan"), 24, "not a finite number"},
      {"inf.ies", replaced(text, "1.0 1.0 63.7", "1.0 1.0 inf"), 17, "not a finite number"},
      {"negative_count.ies", replaced(text, counts, "2 2900 1.0 -73 5 1 1 0.85 4.04 .292"), 16,
       "number of vertical angles is -73"},
      {"zero_count.ies", replaced(text, counts, "2 2900 1.0 73 0 1 1 0.85 4.04 .292"), 16,
       "number of horizontal angles is 0"},
      {"absurd_count.ies", replaced(text, counts, "2 2900 1.0 73000 5 1 1 0.85 4.04 .292"), 16,
       "number of vertical angles is 73000"},
      {"zero_lamps.ies", replaced(text, counts, "0 2900 1.0 73 5 1 1 0.85 4.04 .292"), 16,
       "number of lamps is 0"},
      {"fractional_count.ies", replaced(text, counts, "2 2900 1.0 72.5 5 1 1 0.85 4.04 .292"), 16,
       "not a whole number"},
      {"type_a.ies", replaced(text, counts, "2 2900 1.0 73 5 3 1 0.85 4.04 .292"), 16, "Type A"},
      {"units.ies", replaced(text, counts, "2 2900 1.0 73 5 1 3 0.85 4.04 .292"), 16,
       "units type is 3"},
      {"not_ascending.ies", replaced(text, "0 2.5 5 7.5", "0 5 2.5 7.5"), 18, "not ascending"},
      {"h_not_ascending.ies", replaced(text, "0 22.5 45 67.5 90", "0 45 22.5 67.5 90"), 23,
       "horizontal angles not ascending"},
      {"negative_candela.ies", replaced(text, "778.4 777.6", "778.4 -777.6"), 24,
       "negative candela"},
      {"odd_symmetry.ies", replaced(text, "0 22.5 45 67.5 90", "0 22.5 45 67.5 100"), 23,
       "match no LM-63 symmetry"},
      {"leftover.ies", text + "1 2 3\n", 54, "3 numbers left over"},
      {"no_tilt.ies", replaced(text, "TILT=NONE", "TILTED"), 53, "no TILT= line"},
      // Each factor finite, their product not (it aborted in the Photometry constructor).
      {"multiplier_overflow.ies", replaced(text, counts, "2 2900 1e306 73 5 1 1 0.85 4.04 .292"),
       24, "= inf cd"},
      {"multiplier_absurd.ies", replaced(text, counts, "2 2900 1e7 73 5 1 1 0.85 4.04 .292"), 24,
       "cd (at most 1e+09 cd)"},
      {"lumens_absurd.ies", replaced(text, counts, "2 2e8 1.0 73 5 1 1 0.85 4.04 .292"), 16,
       "lumens per lamp is 2e+08"},
      {"width_absurd.ies", replaced(text, counts, "2 2900 1.0 73 5 1 1 850 4.04 .292"), 16,
       "luminous width is 259.08 m"},
      {"watts_absurd.ies", replaced(text, "1.0 1.0 63.7", "1.0 1.0 6.37e7"), 17,
       "input watts is 6.37e+07"},
      // Finite, and an efficacy or light output ratio of 1e300 from them.
      {"watts_tiny.ies", replaced(text, "1.0 1.0 63.7", "1.0 1.0 1e-300"), 17,
       "input watts is 1e-300"},
      {"lumens_tiny.ies", replaced(text, counts, "2 1e-300 1.0 73 5 1 1 0.85 4.04 .292"), 16,
       "lumens per lamp is 1e-300"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Error error = iesError(c.name, c.text);
    EXPECT_EQ(error.line(), c.line) << error.what();
    EXPECT_NE(error.message().find(c.message), std::string::npos) << error.what();
    EXPECT_NE(error.file().find(c.name), std::string::npos);
  }
}

// Manufacturers' files are Windows-1252 more often than UTF-8: the names come out as UTF-8.
TEST(IesReader, Windows1252TextBecomesUtf8) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string text = readText(kIesDir + "/examp1.ies");
  const Photometry latin =
      readIes(writeTemp("latin.ies", replaced(replaced(text, "Ledalite Architectural Products",
                                                       "Leuchten M\xfcller \xb5 \x93GmbH\x94"),
                                              "251602SN-12EO", "Caf\xe9 30\xb0")));
  EXPECT_EQ(latin.metadata().manufacturer,
            "Leuchten M\u00fcller \u00b5 \u201cGmbH\u201d  604-888-6811");
  EXPECT_EQ(latin.metadata().name, "Caf\u00e9 30\u00b0");
  const Photometry utf8 = readIes(writeTemp("utf8.ies", replaced(text, "Ledalite", "M\u00fcller")));
  EXPECT_EQ(utf8.metadata().manufacturer, "M\u00fcller Architectural Products  604-888-6811");
}

TEST(IesReader, CommasSeparateNumbersToo) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string text = readText(kIesDir + "/examp1.ies");
  const std::string commas = replaced(text, "0 22.5 45 67.5 90", "0,22.5, 45 ,67.5,90");
  EXPECT_EQ(readIes(writeTemp("commas.ies", commas)).candela(),
            readIes(kIesDir + "/examp1.ies").candela());
}

TEST(IesReader, BallastLampFactorOnlyBefore1995) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::string text = readText(kIesDir + "/imperial_units.ies");
  const std::string halved = replaced(text, "1.0 1.0 15", "1.0 0.5 15");
  const std::string body = halved.substr(halved.find('\n') + 1);
  // LM-63-1995 on: the second value is "future use" and ignored.
  EXPECT_DOUBLE_EQ(readIes(writeTemp("f1995.ies", halved)).intensity(0.0, 0.0), 2200.0);
  // 1986 (no version line) and 1991: the ballast-lamp photometric factor applies.
  const Photometry v1986 = readIes(writeTemp("f1986.ies", body));
  EXPECT_EQ(v1986.metadata().sourceFormat, "IES LM-63-1986");
  EXPECT_DOUBLE_EQ(v1986.intensity(0.0, 0.0), 1100.0);
  const Photometry v1991 = readIes(writeTemp("f1991.ies", "IESNA91\r\n" + body));
  EXPECT_EQ(v1991.metadata().sourceFormat, "IES LM-63-1991");
  EXPECT_DOUBLE_EQ(v1991.intensity(0.0, 0.0), 1100.0);
  const Photometry v2019 = readIes(writeTemp("f2019.ies", "IESNA:LM-63-2019\r\n" + body));
  EXPECT_EQ(v2019.metadata().sourceFormat, "IES LM-63-2019");
  EXPECT_DOUBLE_EQ(v2019.intensity(0.0, 0.0), 2200.0);
}

TEST(IesReader, HalfCircleAboutC90C270AndWrappedFullCircle) {
  const auto gamma = range(0, 180, 10);
  const Photometry half = readIes(
      writeTemp("c90c270.ies", syntheticIes(1, gamma, range(90, 270, 30),
                                            [](double h, double v) { return 1000.0 + h + v; })));
  EXPECT_EQ(half.symmetry(), Symmetry::C90C270);
  for (double c : {90.0, 120.0, 135.0, 180.0, 250.0, 270.0})
    EXPECT_NEAR(half.intensity(180.0 - c, 40.0), half.intensity(c, 40.0), 1e-9) << c;
  EXPECT_NEAR(half.intensity(60.0, 40.0), 1000.0 + 120.0 + 40.0, 1e-9);

  const Photometry wrapped = readIes(writeTemp(
      "c0c355.ies",
      syntheticIes(1, gamma, range(0, 345, 15), [](double h, double v) { return 100.0 + h + v; })));
  EXPECT_EQ(wrapped.symmetry(), Symmetry::None);
  EXPECT_NEAR(wrapped.intensity(352.5, 0.0), 100.0 + 0.5 * 345.0, 1e-9);  // C345 → C360 = C0
  EXPECT_NEAR(wrapped.intensity(360.0, 0.0), 100.0, 1e-9);
}

TEST(IesReader, TypeBLambertianBecomesCosineInTypeC) {
  // I = I0 cos H cos V is I0 cos γ about the photometric axis, whatever the axis convention.
  const Photometry p = readIes(
      writeTemp("type_b_cosine.ies",
                syntheticIes(2, range(-90, 90, 5), range(-90, 90, 5), [](double h, double v) {
                  return 1000.0 * std::cos(h * kDeg) * std::cos(v * kDeg);
                })));
  // Bilinear interpolation of cos H cos V at 5° is off by up to I0·(5° in rad)²/8 ≈ 0.95 cd
  // per axis, so by 1.9 cd at most.
  for (double c : {0.0, 33.0, 90.0, 200.0})
    for (double g : {0.0, 20.0, 55.0, 85.0})
      EXPECT_NEAR(p.intensity(c, g), 1000.0 * std::cos(g * kDeg), 1.95) << c << " " << g;
  EXPECT_EQ(p.intensity(0.0, 120.0), 0.0);  // behind the luminaire: V beyond ±90
  // Φ = π·I0, less the chord error of interpolating cos H cos V at 5° and then the 1° Type C
  // grid: measured −1.3e-3.
  EXPECT_NEAR(p.flux(), kPi * 1000.0, 2e-3 * kPi * 1000.0);
  EXPECT_EQ(p.symmetry(), Symmetry::None);
}

TEST(IesReader, TypeBAxisConvention) {
  // H > 0 is towards +y (C90), V > 0 towards +x (C0), H = V = 0 is the aim (−z).
  const Photometry p = readIes(
      writeTemp("type_b_axes.ies",
                syntheticIes(2, range(-90, 90, 10), range(-90, 90, 10), [](double h, double v) {
                  return 1000.0 + 5.0 * v + (h > 0 ? 200.0 : 0.0) * std::sin(h * kDeg);
                })));
  EXPECT_NEAR(p.intensity(Vec3(0, 0, -1)), 1000.0, 1e-9);
  // C0, γ 30: H = 0, V = +30.
  EXPECT_NEAR(p.intensity(0.0, 30.0), 1150.0, 1e-9);
  EXPECT_NEAR(p.intensity(180.0, 30.0), 850.0, 1e-9);
  // C90, γ 30: H = +30, V = 0; C270: H = −30.
  EXPECT_NEAR(p.intensity(90.0, 30.0), 1000.0 + 200.0 * std::sin(30 * kDeg), 1.0);
  EXPECT_NEAR(p.intensity(270.0, 30.0), 1000.0, 1e-9);

  // Lateral symmetry: H from 0 only, mirrored about the C0–C180 plane.
  const Photometry lateral = readIes(
      writeTemp("type_b_lateral.ies",
                syntheticIes(2, range(-90, 90, 10), range(0, 90, 10),
                             [](double h, double v) { return 1000.0 + 5.0 * v + 2.0 * h; })));
  EXPECT_EQ(lateral.symmetry(), Symmetry::C0C180);
  EXPECT_NEAR(lateral.intensity(90.0, 30.0), 1060.0, 1e-9);
  EXPECT_NEAR(lateral.intensity(270.0, 30.0), 1060.0, 1e-9);
}

// LM-63 has no Ra field: a CRI keyword some makers add, else "CRI 80" in the lamp text; a file
// with neither gives none.
TEST(IesReader, ColourRenderingFromKeywordsOrLampText) {
  auto withKeyword = [](const std::string& line) {
    return parseIes("IESNA:LM-63-2002\n" + line +
                        "\nTILT=NONE\n1 1000 1 3 1 1 2 0.3 0.6 0\n1 1 10\n0 90 180\n0\n100 50 0\n",
                    "k.ies");
  };
  EXPECT_DOUBLE_EQ(*withKeyword("[_CRI] 92").metadata().colourRendering, 92);
  EXPECT_DOUBLE_EQ(*withKeyword("[LAMP] LED module 4000K CRI80").metadata().colourRendering, 80);
  EXPECT_DOUBLE_EQ(*withKeyword("[OTHER] Ra > 90, UGR < 19").metadata().colourRendering, 90);
  EXPECT_FALSE(withKeyword("[LAMP] LED 4000K track light").metadata().colourRendering);
  EXPECT_DOUBLE_EQ(*withKeyword("[_CCT] 3500").metadata().colourTemperatureK, 3500);
  EXPECT_FALSE(withKeyword("[_CRI] 92").metadata().colourTemperatureK);
  const Photometry p = withKeyword("[LUMCAT] X");
  EXPECT_FALSE(p.metadata().colourRendering);
  EXPECT_EQ(p.metadata().luminousArea.shape, LuminousArea::Shape::Box);
  EXPECT_DOUBLE_EQ(p.metadata().luminousArea.sizeX, 0.6);  // the length, along 0–180
}

}  // namespace
}  // namespace luxplan::photometry
