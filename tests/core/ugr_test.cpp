// SPDX-License-Identifier: MIT
// The glare rating: CIE 117's formula and position index, luminous areas, and CIE 190's UGR
// table against the tables DIALux and Relux print for the same file.
#include "luxplan/photometry/ugr.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "luxplan/core/error.h"
#include "luxplan/photometry/photometry.h"
#include "test_files.h"

namespace luxplan::photometry {
namespace {

const std::string kData = std::string(LUXPLAN_SOURCE_DIR) + "/data/photometry/";

TEST(GuthPositionIndex, TableNodesExactly) {
  EXPECT_DOUBLE_EQ(*guthPositionIndex(0.0, 0.0), 1.00);  // on the line of sight, at eye level
  EXPECT_DOUBLE_EQ(*guthPositionIndex(1.0, 1.0), 7.00);
  EXPECT_DOUBLE_EQ(*guthPositionIndex(0.5, 2.0), 5.80);
  EXPECT_DOUBLE_EQ(*guthPositionIndex(0.3, 0.3), 1.97);   // 0.3 / 0.1 is 2.9999…: still the node
  EXPECT_DOUBLE_EQ(*guthPositionIndex(1.9, 3.0), 16.00);  // the far corner
  EXPECT_DOUBLE_EQ(*guthPositionIndex(1.8, 0.4), 16.00);  // the first H/R 1.8 the table gives
}

TEST(GuthPositionIndex, BilinearBetweenNodes) {
  EXPECT_NEAR(*guthPositionIndex(0.05, 0.0), (1.00 + 1.26) / 2, 1e-12);
  EXPECT_NEAR(*guthPositionIndex(0.0, 0.25), (1.12 + 1.22) / 2, 1e-12);
  // H/R 1.25, T/R 1.15: the four nodes 9.00, 9.90 (T/R 1.1) and 9.20, 10.00 (T/R 1.2).
  EXPECT_NEAR(*guthPositionIndex(1.25, 1.15), (9.00 + 9.90 + 9.20 + 10.00) / 4, 1e-12);
}

TEST(GuthPositionIndex, OutsideTheTableOrNextToAnEmptyCellIsLeftOut) {
  EXPECT_FALSE(guthPositionIndex(0.5, 3.01));  // far to the side
  EXPECT_FALSE(guthPositionIndex(1.95, 1.0));  // nearly overhead
  EXPECT_FALSE(guthPositionIndex(1.8, 0.0));   // a cell the table leaves empty
  EXPECT_FALSE(guthPositionIndex(1.75, 0.1));  // between 1.7 and an empty 1.8
  EXPECT_FALSE(guthPositionIndex(-0.1, 0.0));
  EXPECT_FALSE(guthPositionIndex(std::nan(""), 0.0));
}

// One luminaire of luminance L = I / A seen at distance r under solid angle ω = A / r²:
// UGR = 8 log10(0.25 / L_b · L² ω / p²), written out.
TEST(UnifiedGlareRating, OneLuminaireClosedForm) {
  const double intensity = 2000, area = 0.36, distance = 3.5, lb = 25;
  const double p = *guthPositionIndex(0.5, 0.5);  // 2.91
  const double luminance = intensity / area, omega = area / (distance * distance);
  const double expected = 8 * std::log10(0.25 / lb * luminance * luminance * omega / (p * p));
  EXPECT_NEAR(unifiedGlareRating(ugrTerm(intensity, area, distance, p), lb), expected, 1e-12);
  EXPECT_NEAR(expected,
              8 * std::log10(0.25 / 25 * 2000.0 * 2000 / (0.36 * 3.5 * 3.5 * 2.91 * 2.91)), 1e-12);
  EXPECT_NEAR(ugrFluxCorrection(2000, 1000), 8 * std::log10(2.0), 1e-15);
}

TEST(LuminousArea, ProjectedAreasOfTheShapes) {
  const double pi = std::numbers::pi;
  // A box 0.6 m along C0, 0.3 m along C90 with a 0.1 m side facing C0 only.
  LuminousArea box = LuminousArea::fromEulumdat(0.3, 0.6, 0.1, 0, 0, 0);
  EXPECT_EQ(box.shape, LuminousArea::Shape::Box);
  EXPECT_DOUBLE_EQ(box.sizeX, 0.6);  // EULUMDAT's width lies along C0
  EXPECT_NEAR(box.projectedArea(0, 0), 0.18, 1e-15);
  EXPECT_NEAR(box.projectedArea(0, 90), 0.3 * 0.1, 1e-15);  // the side, face on
  EXPECT_NEAR(box.projectedArea(180, 90), 0.0, 1e-15);      // its back has no height
  EXPECT_NEAR(box.projectedArea(0, 60), 0.18 * 0.5 + 0.03 * std::sin(pi / 3), 1e-15);
  // IES: length along 0–180.
  const LuminousArea ies = LuminousArea::fromIes(0.3, 0.6, 0);
  EXPECT_DOUBLE_EQ(ies.sizeX, 0.6);
  EXPECT_DOUBLE_EQ(ies.sizeY, 0.3);
  // Round: a disc of 0.2 m with a 0.05 m cylindrical side.
  const LuminousArea disc = LuminousArea::fromIes(-0.2, 0, 0.05);
  EXPECT_EQ(disc.shape, LuminousArea::Shape::Disc);
  EXPECT_NEAR(disc.projectedArea(37, 30), pi * 0.01 * std::cos(pi / 6) + 0.2 * 0.05 * 0.5, 1e-15);
  const LuminousArea sphere = LuminousArea::fromIes(-0.2, 0, -0.2);
  EXPECT_EQ(sphere.shape, LuminousArea::Shape::Sphere);
  EXPECT_NEAR(sphere.projectedArea(10, 80), pi * 0.01, 1e-15);
  // An ellipsoid of three equal axes is that sphere.
  const LuminousArea round = LuminousArea::fromIes(-0.2, 0.2, -0.2);
  EXPECT_EQ(round.shape, LuminousArea::Shape::Ellipsoid);
  EXPECT_NEAR(round.projectedArea(10, 80), pi * 0.01, 1e-15);
  // A horizontal tube 1.2 m long along C0, 0.05 m across: side on, and from its end.
  const LuminousArea tube = LuminousArea::fromIes(0, 1.2, -0.05);
  EXPECT_EQ(tube.shape, LuminousArea::Shape::CylinderAlongX);
  EXPECT_NEAR(tube.projectedArea(90, 90), 1.2 * 0.05, 1e-15);
  EXPECT_NEAR(tube.projectedArea(0, 90), pi / 4 * 0.0025, 1e-15);
  EXPECT_NEAR(tube.projectedArea(0, 0), 1.2 * 0.05, 1e-15);
  EXPECT_TRUE(LuminousArea::fromIes(0, 0, 0).empty());
  EXPECT_TRUE(LuminousArea::fromEulumdat(0, 0, 0, 0, 0, 0).empty());
}

// The rows of a reference table: 19 × 10 numbers, "<10.0" read as 10 with a flag.
struct ReferenceCell {
  double value;
  bool below10;
};
std::vector<std::vector<ReferenceCell>> readReference(const std::string& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in) << file;
  std::vector<std::vector<ReferenceCell>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<ReferenceCell> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      const bool below = cell.find('<') != std::string::npos;
      row.push_back({std::stod(below ? cell.substr(cell.find('<') + 1) : cell), below});
    }
    rows.push_back(row);
  }
  return rows;
}

struct Differences {
  double median = 0, max = 0;
};
Differences compare(const UgrTable& table, const std::string& reference, double tolerance) {
  const auto rows = readReference(reference);
  EXPECT_EQ(rows.size(), 19u);
  std::vector<double> differences;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), 10u);
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const double ours = c < 5 ? table.crosswise[r][c] : table.endwise[r][c - 5];
      const ReferenceCell& theirs = rows[r][c];
      // "<10" matches any value below 10.
      const double d = theirs.below10 && ours < theirs.value ? 0.0 : std::abs(ours - theirs.value);
      differences.push_back(d);
      EXPECT_LE(d, tolerance) << reference << " row " << r << " column " << c << ": " << ours
                              << " vs " << theirs.value;
    }
  }
  std::sort(differences.begin(), differences.end());
  return {differences[differences.size() / 2], differences.back()};
}

// CIE 190 tabular UGR of a real linear LED luminaire (sample_01.ldt, 1480 × 63 mm, 12,334 lm)
// against the tables DIALux and Relux print for it (data/photometry/reference, MIT). Their own
// difference is up to a few tenths; issue 19 asks for 0.5 of Relux and 1.0 of DIALux in every
// cell. Measured: Relux median 0.08, max 0.18; DIALux median 0.28, max 0.85 (DIALux prints
// lower values than Relux throughout); the bounds below are those with a little room.
TEST(UgrTable, Sample01MatchesDialuxAndRelux) {
  const Photometry p = readEulumdat(kData + "sample_01.ldt");
  const UgrTable table = ugrTable(p, "sample_01.ldt");
  EXPECT_DOUBLE_EQ(table.fluxLm, 12334);
  EXPECT_DOUBLE_EQ(table.spacingToHeight, 0.25);
  const Differences relux = compare(table, kData + "reference/ugr_table_01_Relux.csv", 0.25);
  const Differences dialux = compare(table, kData + "reference/ugr_table_01_Dialux.csv", 0.9);
  EXPECT_LE(relux.median, 0.12);
  EXPECT_LE(dialux.median, 0.35);
  std::printf(
      "UGR table of sample_01.ldt: vs Relux median %.2f max %.2f, vs DIALux median %.2f max %.2f\n",
      relux.median, relux.max, dialux.median, dialux.max);
  std::printf("4H×8H 70/50/20: crosswise %.1f endwise %.1f\n", table.referenceCrosswise(),
              table.referenceEndwise());
}

// L² grows with Φ², L_b with Φ: the table of a luminaire with twice the lamps is 8 log10 2 higher
// in every cell, which is CIE 190's flux correction.
TEST(UgrTable, FluxCorrectionIsExact) {
  const Photometry p = readEulumdat(kData + "sample_01.ldt");
  const UgrTable one = ugrTable(p, "sample_01.ldt");
  const UgrTable two = ugrTable(p.scaled(2.0), "sample_01.ldt");
  EXPECT_DOUBLE_EQ(two.fluxLm, 2 * one.fluxLm);
  for (int r = 0; r < UgrTable::kRooms; ++r)
    for (int s = 0; s < UgrTable::kReflectanceSets; ++s) {
      EXPECT_NEAR(two.crosswise[r][s] - one.crosswise[r][s],
                  ugrFluxCorrection(two.fluxLm, one.fluxLm), 1e-9);
      EXPECT_NEAR(two.endwise[r][s] - one.endwise[r][s], ugrFluxCorrection(two.fluxLm, one.fluxLm),
                  1e-9);
    }
}

// A round downlight looks the same crosswise and endwise; brighter walls lower the rating.
TEST(UgrTable, RoundDownlightIsTheSameFromBothSidesAndLowerWithBrighterRooms) {
  const Photometry p = readEulumdat(kData + "sample_05.ldt");
  const UgrTable table = ugrTable(p, "sample_05.ldt");
  for (int r = 0; r < UgrTable::kRooms; ++r)
    for (int s = 0; s < UgrTable::kReflectanceSets; ++s) {
      EXPECT_NEAR(table.crosswise[r][s], table.endwise[r][s], 1e-9);
      if (s > 0) {
        EXPECT_LT(table.crosswise[r][0], table.crosswise[r][s]) << r << " " << s;
      }
    }
}

TEST(UgrTable, FilesItDoesNotApplyToAreRefusedByName) {
  // An up-light: all of its light above the horizontal.
  std::vector<double> c = {0, 360}, gamma = {0, 90, 95, 180};
  std::vector<std::vector<double>> up(2, std::vector<double>{0, 0, 100, 100});
  Metadata m;
  m.luminousArea = LuminousArea::fromIes(0.3, 0.3, 0);
  const Photometry upLight(c, gamma, up, Symmetry::Axial, m);
  try {
    (void)ugrTable(upLight, "uplight.ies");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "uplight.ies");
    EXPECT_NE(e.message().find("does not apply"), std::string::npos) << e.what();
  }
  // A point opening (IES 0 0 0): no luminance to rate.
  const Photometry point(c, gamma,
                         std::vector<std::vector<double>>(2, std::vector<double>{100, 100, 0, 0}),
                         Symmetry::Axial, Metadata{});
  try {
    (void)ugrTable(point, "point.ies");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("no luminous area"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace luxplan::photometry
