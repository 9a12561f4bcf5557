// SPDX-License-Identifier: MIT
// Discomfort glare: the CIE 117 Unified Glare Rating, the Guth position index, and the CIE 190
// tabular method that gives a luminaire's UGR table (docs/glare.md).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {

/// The Guth position index p of CIE 117:1995 Table 4.1 for a luminaire H above the observer's
/// eye, R ahead along the (horizontal) line of sight and T to its side; arguments H/R and |T|/R.
/// Bilinear between the table's nodes (0.1 apart, H/R 0..1.9, T/R 0..3), exact at a node.
/// std::nullopt outside the table or next to a cell it leaves empty (a luminaire nearly
/// overhead): such a luminaire is out of the field of view of the formula and is left out, as
/// CIE 117 and the lighting programs do.
std::optional<double> guthPositionIndex(double heightOverAhead, double sideOverAhead);

/// One luminaire's term L²ω/p² of the UGR sum (cd²·sr/m⁴), from its intensity I towards the eye
/// (cd), its luminous area projected towards the eye A (m²), its distance r (m) and its position
/// index p: L = I/A, ω = A/r², so the term is I²/(A r² p²).
inline double ugrTerm(double intensityCd, double projectedAreaM2, double distanceM,
                      double positionIndex) {
  return intensityCd * intensityCd /
         (projectedAreaM2 * distanceM * distanceM * positionIndex * positionIndex);
}

/// CIE 117 UGR = 8 log10((0.25 / L_b) Σ L²ω/p²) from the sum and the background luminance L_b
/// (cd/m²). Both must be positive.
double unifiedGlareRating(double ugrSum, double backgroundLuminance);

/// A UGR as the lighting programs print it: one decimal, "<10" below 10 (the UGR scale of
/// EN 12464-1 starts at 10).
std::string formatUgr(double ugr);

/// The correction CIE 190 (eq. 2) adds to a table's values for lamps of flux Φ instead of the
/// flux Φ_table it was computed for: 8 log10(Φ / Φ_table). Exact: L² scales with Φ², L_b with Φ.
double ugrFluxCorrection(double fluxLm, double tableFluxLm);

/// A luminaire's UGR table by the CIE 190:2010 tabular method: the 19 standard rooms of CIE 190
/// (X across × Y along the line of sight, in units of H = 2 m, the luminaires' height above the
/// eye), a square array of luminaires at spacing S = spacingToHeight × H, the observer seated at
/// the middle of one wall looking horizontally along Y; crosswise (the luminaire's C0 plane along
/// the line of sight: a linear EULUMDAT luminaire seen across its length) and endwise (turned by
/// 90°), for the 5 reflectance sets of ceiling / walls / work plane. L_b comes from the
/// indirect illuminance at the eye by CIE 190's flux-fraction method (its Tables 4 and 5).
struct UgrTable {
  static constexpr int kRooms = 19;
  static constexpr int kReflectanceSets = 5;
  /// X and Y of each row in units of H, in CIE 190's order (2H×2H, 2H×3H, … 12H×8H).
  static const std::array<std::array<int, 2>, kRooms> kRoomSizes;
  /// Ceiling, walls and work plane reflectance in % of each column: 70/50/20, 70/30/20,
  /// 50/50/20, 50/30/20, 30/30/20.
  static const std::array<std::array<int, 3>, kReflectanceSets> kReflectances;
  /// The row of the reference room 4H×8H (EN 12464-1's catalogue value, with 70/50/20).
  static constexpr int kReferenceRoom = 10;

  using Rows = std::array<std::array<double, kReflectanceSets>, kRooms>;
  Rows crosswise{};
  Rows endwise{};
  double spacingToHeight = 0.25;
  /// The lamp flux the values are for, lm: the file's declared lamp flux, or for absolute
  /// photometry the luminaire's integrated flux. Add ugrFluxCorrection(Φ, fluxLm) for another.
  double fluxLm = 0;

  double referenceCrosswise() const { return crosswise[kReferenceRoom][0]; }
  double referenceEndwise() const { return endwise[kReferenceRoom][0]; }
};

/// The CIE 190 table of `photometry` at `spacingToHeight` (0.25 as catalogues print; CIE 190's
/// worked examples use 1). Throws luxplan::Error naming `source` when the file gives no
/// luminous area, or when no luminaire of a standard room sends light towards the eye (an
/// up-light: a UGR table does not apply).
UgrTable ugrTable(const Photometry& photometry, const std::string& source,
                  double spacingToHeight = 0.25);

}  // namespace luxplan::photometry
