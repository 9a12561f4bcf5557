// SPDX-License-Identifier: MIT
// CIE 117 UGR, the Guth position index, and the CIE 190:2010 tabular method.
#include "luxplan/photometry/ugr.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "luxplan/core/error.h"

namespace luxplan::photometry {

const std::array<std::array<int, 2>, UgrTable::kRooms> UgrTable::kRoomSizes = {{
    {2, 2}, {2, 3},  {2, 4}, {2, 6}, {2, 8}, {2, 12}, {4, 2},  {4, 3},  {4, 4},  {4, 6},
    {4, 8}, {4, 12}, {8, 4}, {8, 6}, {8, 8}, {8, 12}, {12, 4}, {12, 6}, {12, 8},
}};

const std::array<std::array<int, 3>, UgrTable::kReflectanceSets> UgrTable::kReflectances = {{
    {70, 50, 20},
    {70, 30, 20},
    {50, 50, 20},
    {50, 30, 20},
    {30, 30, 20},
}};

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- CIE 117:1995 Table 4.1: the Guth position index --------------------------------------
// Rows T/R = 0.0, 0.1, … 3.0; columns H/R = 0.0, 0.1, … 1.9. NaN where the table has no value
// (a luminaire almost overhead). The 7.50 at T/R 2.7, H/R 0.6 is as CIE 117 publishes it.
constexpr int kGuthRows = 31, kGuthColumns = 20;
constexpr double kGuthStep = 0.1;
constexpr double kGuth[kGuthRows][kGuthColumns] = {
    {1.00, 1.26, 1.53, 1.90,  2.35,  2.86,  3.50,  4.20,  5.00, 6.00,
     7.00, 8.10, 9.25, 10.35, 11.70, 13.15, 14.70, 16.20, kNaN, kNaN},
    {1.05, 1.22, 1.46, 1.80,  2.20,  2.75,  3.40,  4.10,  4.80, 5.80,
     6.80, 8.00, 9.10, 10.30, 11.60, 13.00, 14.60, 16.10, kNaN, kNaN},
    {1.12, 1.30, 1.50, 1.80, 2.20,  2.66,  3.18,  3.88,  4.60, 5.50,
     6.50, 7.60, 8.75, 9.85, 11.20, 12.70, 14.00, 15.70, kNaN, kNaN},
    {1.22, 1.38, 1.60, 1.97, 2.25,  2.70,  3.25,  3.90,  4.60, 5.45,
     6.45, 7.40, 8.40, 9.50, 10.85, 12.10, 13.70, 15.00, kNaN, kNaN},
    {1.32, 1.47, 1.70, 1.96, 2.35,  2.80,  3.30,  3.90,  4.60,  5.40,
     6.40, 7.30, 8.30, 9.40, 10.60, 11.90, 13.20, 14.60, 16.00, kNaN},
    {1.43, 1.60, 1.82, 2.10, 2.48,  2.91,  3.40,  3.98,  4.70,  5.50,
     6.40, 7.30, 8.30, 9.40, 10.50, 11.75, 13.00, 14.40, 15.70, kNaN},
    {1.55, 1.72, 1.98, 2.30, 2.65,  3.10,  3.60,  4.10,  4.80,  5.50,
     6.40, 7.35, 8.40, 9.40, 10.50, 11.70, 13.00, 14.10, 15.40, kNaN},
    {1.70, 1.88, 2.12, 2.48, 2.87,  3.30,  3.78,  4.30,  4.88,  5.60,
     6.50, 7.40, 8.50, 9.50, 10.50, 11.70, 12.85, 14.00, 15.20, kNaN},
    {1.82, 2.00, 2.32, 2.70, 3.08,  3.50,  3.92,  4.50,  5.10,  5.75,
     6.60, 7.50, 8.60, 9.50, 10.60, 11.75, 12.80, 14.00, 15.10, kNaN},
    {1.96, 2.20, 2.54, 2.90, 3.30,  3.70,  4.20,  4.75,  5.30,  6.00,
     6.75, 7.70, 8.70, 9.65, 10.75, 11.80, 12.90, 14.00, 15.00, 16.00},
    {2.11, 2.40, 2.75, 3.10, 3.50,  3.91,  4.40,  5.00,  5.60,  6.20,
     7.00, 7.90, 8.80, 9.75, 10.80, 11.90, 12.95, 14.00, 15.00, 16.00},
    {2.30, 2.55, 2.92, 3.30, 3.72,  4.20,  4.70,  5.25,  5.80,  6.55,
     7.20, 8.15, 9.00, 9.90, 10.95, 12.00, 13.00, 14.00, 15.00, 16.00},
    {2.40, 2.75, 3.12, 3.50,  3.90,  4.35,  4.85,  5.50,  6.05,  6.70,
     7.50, 8.30, 9.20, 10.00, 11.02, 12.10, 13.10, 14.00, 15.00, 16.00},
    {2.55, 2.90, 3.30, 3.70,  4.20,  4.65,  5.20,  5.70,  6.30,  7.00,
     7.70, 8.55, 9.35, 10.20, 11.20, 12.25, 13.20, 14.00, 15.00, 16.00},
    {2.70, 3.10, 3.50, 3.90,  4.35,  4.85,  5.35,  5.85,  6.50,  7.25,
     8.00, 8.70, 9.50, 10.40, 11.40, 12.40, 13.25, 14.05, 15.00, 16.00},
    {2.85, 3.15, 3.65, 4.10,  4.55,  5.00,  5.50,  6.20,  6.80,  7.50,
     8.20, 8.85, 9.70, 10.55, 11.50, 12.50, 13.30, 14.05, 15.02, 16.00},
    {2.95, 3.40, 3.80, 4.25,  4.75,  5.20,  5.75,  6.30,  7.00,  7.65,
     8.40, 9.00, 9.80, 10.80, 11.75, 12.60, 13.40, 14.20, 15.10, 16.00},
    {3.10, 3.55, 4.00,  4.50,  4.90,  5.40,  5.95,  6.50,  7.20,  7.80,
     8.50, 9.20, 10.00, 10.85, 11.85, 12.75, 13.45, 14.20, 15.10, 16.00},
    {3.25, 3.70, 4.20,  4.65,  5.10,  5.60,  6.10,  6.75,  7.40,  8.00,
     8.65, 9.35, 10.10, 11.00, 11.90, 12.80, 13.50, 14.20, 15.10, 16.00},
    {3.43, 3.86, 4.30,  4.75,  5.20,  5.70,  6.30,  6.90,  7.50,  8.17,
     8.80, 9.50, 10.20, 11.00, 12.00, 12.82, 13.55, 14.20, 15.10, 16.00},
    {3.50, 4.00, 4.50,  4.90,  5.35,  5.80,  6.40,  7.10,  7.70,  8.30,
     8.90, 9.60, 10.40, 11.10, 12.00, 12.85, 13.60, 14.30, 15.10, 16.00},
    {3.60, 4.17, 4.65,  5.05,  5.50,  6.00,  6.60,  7.20,  7.82,  8.45,
     9.00, 9.75, 10.50, 11.20, 12.10, 12.90, 13.70, 14.35, 15.10, 16.00},
    {3.75, 4.25, 4.72,  5.20,  5.60,  6.10,  6.70,  7.35,  8.00,  8.55,
     9.15, 9.85, 10.60, 11.30, 12.10, 12.90, 13.70, 14.40, 15.15, 16.00},
    {3.85, 4.35, 4.80,  5.25,  5.70,  6.22,  6.80,  7.40,  8.10,  8.65,
     9.30, 9.90, 10.70, 11.40, 12.20, 12.95, 13.70, 14.40, 15.20, 16.00},
    {3.95, 4.40,  4.90,  5.35,  5.80,  6.30,  6.90,  7.50,  8.20,  8.80,
     9.40, 10.00, 10.80, 11.50, 12.25, 13.00, 13.75, 14.45, 15.20, 16.00},
    {4.00, 4.50,  4.96,  5.40,  5.85,  6.40,  6.95,  7.55,  8.25,  8.85,
     9.50, 10.05, 10.85, 11.55, 12.30, 13.00, 13.80, 14.50, 15.25, 16.00},
    {4.07, 4.55,  5.05,  5.47,  5.95,  6.46,  7.00,  7.65,  8.35,  8.95,
     9.55, 10.10, 10.90, 11.60, 12.32, 13.00, 13.80, 14.50, 15.25, 16.00},
    {4.10, 4.60,  5.10,  5.53,  6.00,  6.50,  7.50,  7.70,  8.40,  9.00,
     9.60, 10.16, 10.92, 11.63, 12.35, 13.00, 13.80, 14.50, 15.25, 16.00},
    {4.15, 4.62,  5.15,  5.56,  6.05,  6.55,  7.08,  7.73,  8.45,  9.05,
     9.65, 10.20, 10.95, 11.65, 12.35, 13.00, 13.80, 14.50, 15.25, 16.00},
    {4.20, 4.65,  5.17,  5.60,  6.07,  6.57,  7.12,  7.75,  8.50,  9.10,
     9.70, 10.23, 10.95, 11.65, 12.35, 13.00, 13.80, 14.50, 15.25, 16.00},
    {4.22, 4.67,  5.20,  5.65,  6.12,  6.60,  7.15,  7.80,  8.55,  9.12,
     9.70, 10.23, 10.95, 11.65, 12.35, 13.00, 13.80, 14.50, 15.25, 16.00},
};

// The cell [i, i+1] of a table axis that holds `value` (in steps of kGuthStep from 0), and the
// fraction within it; a value on a node gets fraction 0 and needs no neighbour beyond the end.
struct AxisCell {
  int index;
  double fraction;
};
std::optional<AxisCell> axisCell(double value, int nodes) {
  const double position = value / kGuthStep;
  // Values that are a node up to rounding (0.3 / 0.1 = 2.9999999999999996) count as the node.
  const double nearest = std::round(position);
  if (std::abs(position - nearest) < 1e-9) {
    if (nearest < 0 || nearest > nodes - 1) return std::nullopt;
    return AxisCell{static_cast<int>(nearest), 0.0};
  }
  if (position < 0 || position > nodes - 1) return std::nullopt;
  const int index = static_cast<int>(std::floor(position));
  return AxisCell{index, position - index};
}

// ---- CIE 190:2010 Tables 4 and 5, by room (the order of UgrTable::kRoomSizes) -------------
// F_GL1..4 (Table 4) weigh the cumulative zonal fluxes to the share of the downward flux that
// reaches the floor directly; they depend on the room index k = XY / (H (X + Y)).
constexpr double kFGL[UgrTable::kRooms][4] = {
    {0.690, 0.109, 0.085, -0.016},  // 2×2, k 1.00
    {0.578, 0.200, 0.127, -0.018},  // 2×3, k 1.20
    {0.528, 0.218, 0.170, -0.017},  // 2×4, k 1.33
    {0.485, 0.215, 0.222, -0.012},  // 2×6, k 1.50
    {0.466, 0.207, 0.249, -0.006},  // 2×8, k 1.60
    {0.448, 0.198, 0.272, 0.005},   // 2×12, k 1.71
    {0.528, 0.218, 0.170, -0.017},  // 4×2, k 1.33
    {0.448, 0.198, 0.272, 0.005},   // 4×3, k 1.71
    {0.338, 0.257, 0.351, -0.018},  // 4×4, k 2.00
    {0.296, 0.203, 0.449, -0.006},  // 4×6, k 2.40
    {0.280, 0.165, 0.499, 0.006},   // 4×8, k 2.67
    {0.264, 0.125, 0.541, 0.027},   // 4×12, k 3.00
    {0.280, 0.165, 0.499, 0.006},   // 8×4, k 2.67
    {0.248, 0.058, 0.628, 0.032},   // 8×6, k 3.43
    {0.239, -0.012, 0.690, 0.058},  // 8×8, k 4.00
    {0.232, -0.084, 0.740, 0.098},  // 8×12, k 4.80
    {0.264, 0.125, 0.541, 0.027},   // 12×4, k 3.00
    {0.239, -0.012, 0.690, 0.058},  // 12×6, k 4.00
    {0.232, -0.084, 0.740, 0.098},  // 12×8, k 4.80
};

// F_T,FW, F_T,WW-1 and F_T,CW (Table 5): the indirect vertical illuminance at the eye per unit
// of flux that first reaches the floor, the walls and the ceiling, per m² of wall, for each
// reflectance set.
constexpr double kFT[UgrTable::kReflectanceSets][UgrTable::kRooms][3] = {
    {// 70/50/20
     {0.220, 0.422, 0.646},
     {0.199, 0.376, 0.571},
     {0.187, 0.351, 0.531},
     {0.174, 0.322, 0.488},
     {0.167, 0.307, 0.466},
     {0.160, 0.290, 0.443},
     {0.187, 0.351, 0.531},
     {0.158, 0.295, 0.439},
     {0.142, 0.265, 0.389},
     {0.124, 0.230, 0.335},
     {0.115, 0.211, 0.307},
     {0.105, 0.190, 0.279},
     {0.115, 0.211, 0.307},
     {0.094, 0.175, 0.247},
     {0.083, 0.155, 0.215},
     {0.071, 0.133, 0.183},
     {0.105, 0.190, 0.279},
     {0.083, 0.153, 0.216},
     {0.071, 0.133, 0.183}},
    {// 70/30/20
     {0.188, 0.217, 0.553},
     {0.173, 0.196, 0.497},
     {0.164, 0.184, 0.465},
     {0.154, 0.171, 0.432},
     {0.149, 0.164, 0.415},
     {0.143, 0.156, 0.397},
     {0.164, 0.184, 0.465},
     {0.142, 0.159, 0.393},
     {0.129, 0.144, 0.351},
     {0.114, 0.127, 0.307},
     {0.106, 0.117, 0.283},
     {0.098, 0.106, 0.259},
     {0.106, 0.117, 0.283},
     {0.088, 0.098, 0.231},
     {0.078, 0.088, 0.203},
     {0.067, 0.076, 0.174},
     {0.098, 0.106, 0.259},
     {0.078, 0.086, 0.204},
     {0.067, 0.076, 0.174}},
    {// 50/50/20
     {0.198, 0.380, 0.445},
     {0.178, 0.338, 0.393},
     {0.166, 0.314, 0.365},
     {0.154, 0.287, 0.335},
     {0.147, 0.273, 0.320},
     {0.141, 0.257, 0.304},
     {0.166, 0.314, 0.364},
     {0.140, 0.263, 0.301},
     {0.125, 0.235, 0.267},
     {0.108, 0.204, 0.230},
     {0.100, 0.187, 0.211},
     {0.091, 0.167, 0.191},
     {0.100, 0.187, 0.211},
     {0.081, 0.154, 0.169},
     {0.071, 0.137, 0.147},
     {0.061, 0.117, 0.125},
     {0.091, 0.167, 0.191},
     {0.071, 0.134, 0.148},
     {0.061, 0.117, 0.125}},
    {// 50/30/20
     {0.172, 0.198, 0.386},
     {0.157, 0.179, 0.346},
     {0.148, 0.167, 0.324},
     {0.138, 0.155, 0.301},
     {0.133, 0.147, 0.288},
     {0.128, 0.140, 0.276},
     {0.148, 0.167, 0.324},
     {0.126, 0.143, 0.272},
     {0.114, 0.129, 0.244},
     {0.100, 0.113, 0.212},
     {0.093, 0.104, 0.196},
     {0.085, 0.094, 0.179},
     {0.093, 0.104, 0.196},
     {0.076, 0.087, 0.158},
     {0.067, 0.078, 0.140},
     {0.058, 0.067, 0.120},
     {0.085, 0.094, 0.179},
     {0.068, 0.077, 0.140},
     {0.058, 0.067, 0.120}},
    {// 30/30/20
     {0.157, 0.181, 0.227},
     {0.141, 0.162, 0.203},
     {0.132, 0.151, 0.190},
     {0.123, 0.139, 0.176},
     {0.118, 0.132, 0.169},
     {0.113, 0.124, 0.161},
     {0.132, 0.151, 0.190},
     {0.112, 0.128, 0.159},
     {0.100, 0.115, 0.142},
     {0.087, 0.101, 0.124},
     {0.081, 0.092, 0.114},
     {0.074, 0.083, 0.104},
     {0.081, 0.092, 0.114},
     {0.066, 0.077, 0.092},
     {0.058, 0.069, 0.081},
     {0.049, 0.059, 0.069},
     {0.074, 0.083, 0.104},
     {0.058, 0.067, 0.081},
     {0.049, 0.059, 0.069}},
};

// CIE 190's standard room: the luminaires 2 m above the seated eye (1.2 m), and left out of the
// sum beyond γ = 85° from their nadir, as CIE 117 advises.
constexpr double kHeightAboveEyeM = 2.0;
constexpr double kLargestGammaDeg = 85.0;

// The fluxes CIE 190 §4.2 takes from the distribution, in lm: 10° zones by their mid-angle
// (5°, 15°, … 175°), each the C-mean intensity at the mid-angle × 2π sin γ Δγ, scaled so that
// all zones add up to the luminaire's flux.
struct ZonalFluxes {
  double toFloorDirect[UgrTable::kRooms];  // Φ_zL: what reaches the floor (work plane) directly
  double downward = 0;                     // below the horizontal
  double upward = 0;                       // above it
};

// The mean over the C circle of the interpolated intensity at `gammaDeg`, trapezoidal over the
// table's planes (between which the interpolant is linear in C).
double meanOverC(const Photometry& p, double gammaDeg) {
  const std::vector<double>& c = p.cAngles();
  if (c.size() < 2) return p.intensity(0.0, gammaDeg);
  double sum = 0;
  double previous = p.intensity(c[0], gammaDeg);
  for (std::size_t i = 1; i < c.size(); ++i) {
    const double current = p.intensity(c[i], gammaDeg);
    sum += 0.5 * (previous + current) * (c[i] - c[i - 1]);
    previous = current;
  }
  return sum / (c.back() - c.front());
}

ZonalFluxes zonalFluxes(const Photometry& p) {
  constexpr int kZones = 18;
  constexpr double kZoneDeg = 10.0;
  double zone[kZones];
  double total = 0;
  for (int z = 0; z < kZones; ++z) {
    const double mid = (z + 0.5) * kZoneDeg;
    zone[z] =
        meanOverC(p, mid) * 2 * std::numbers::pi * std::sin(mid * kDegToRad) * kZoneDeg * kDegToRad;
    total += zone[z];
  }
  ZonalFluxes f;
  if (total <= 0) return f;
  const double scale = p.flux() / total;
  for (double& g : zone) g *= scale;
  double cumulative[9];  // cumulative downward flux to the top of each zone: 10°, 20°, … 90°
  double sum = 0;
  for (int z = 0; z < 9; ++z) cumulative[z] = sum += zone[z];
  f.downward = cumulative[8];
  for (int z = 9; z < kZones; ++z) f.upward += zone[z];
  // The cumulative fluxes at 41.4°, 60°, 75.5° and 90° (CIE 52's zones), the first and third
  // interpolated within their 10° zone as CIE 190 does.
  const double phi1 = cumulative[3] + 0.130 * zone[4];
  const double phi2 = cumulative[5];
  const double phi3 = cumulative[6] + 0.547 * zone[7];
  const double phi4 = cumulative[8];
  for (int r = 0; r < UgrTable::kRooms; ++r)
    f.toFloorDirect[r] =
        phi1 * kFGL[r][0] + phi2 * kFGL[r][1] + phi3 * kFGL[r][2] + phi4 * kFGL[r][3];
  return f;
}

enum class View { Crosswise, Endwise };

// Σ L²ω/p² over the array of luminaires in a room X × Y m at spacing S m, seen from the middle
// of the wall at y = 0, looking along +y. The luminaires are at (x, y, H) with x = ±S/2, ±3S/2 …
// and y = S/2, 3S/2 …; crosswise their C0 axis points back along the line of sight (−y), their
// C90 axis along +x; endwise C0 points along −x and C90 along −y.
double ugrSum(const Photometry& p, const LuminousArea& area, double roomX, double roomY,
              double spacing, View view) {
  const int across = std::max(1, static_cast<int>(std::lround(roomX / spacing)));
  const int along = std::max(1, static_cast<int>(std::lround(roomY / spacing)));
  const double h = kHeightAboveEyeM;
  double sum = 0;
  for (int j = 0; j < along; ++j) {
    const double ahead = (j + 0.5) * spacing;
    for (int i = 0; i < across; ++i) {
      const double side = (i + 0.5) * spacing - 0.5 * across * spacing;
      const std::optional<double> index = guthPositionIndex(h / ahead, std::abs(side) / ahead);
      if (!index) continue;
      const double horizontal = std::hypot(side, ahead);
      const double gammaDeg = std::atan2(horizontal, h) * kRadToDeg;
      if (gammaDeg > kLargestGammaDeg) continue;
      // The direction from the luminaire to the eye is (−side, −ahead, −h); its azimuth in the
      // luminaire's frame:
      const double cDeg = view == View::Crosswise ? std::atan2(-side, ahead) * kRadToDeg
                                                  : std::atan2(ahead, side) * kRadToDeg;
      const double intensity = p.intensity(cDeg, gammaDeg);
      const double projected = area.projectedArea(cDeg, gammaDeg);
      if (intensity <= 0 || projected <= 0) continue;
      sum += ugrTerm(intensity, projected, std::sqrt(horizontal * horizontal + h * h), *index);
    }
  }
  return sum;
}

}  // namespace

std::optional<double> guthPositionIndex(double heightOverAhead, double sideOverAhead) {
  if (!(heightOverAhead >= 0) || !(sideOverAhead >= 0)) return std::nullopt;
  const std::optional<AxisCell> row = axisCell(sideOverAhead, kGuthRows);
  const std::optional<AxisCell> column = axisCell(heightOverAhead, kGuthColumns);
  if (!row || !column) return std::nullopt;
  double value = 0;
  for (int dr = 0; dr <= (row->fraction > 0 ? 1 : 0); ++dr)
    for (int dc = 0; dc <= (column->fraction > 0 ? 1 : 0); ++dc) {
      const double node = kGuth[row->index + dr][column->index + dc];
      if (std::isnan(node)) return std::nullopt;
      value += node * (dr ? row->fraction : 1 - row->fraction) *
               (dc ? column->fraction : 1 - column->fraction);
    }
  return value;
}

double unifiedGlareRating(double ugrSum, double backgroundLuminance) {
  LUXPLAN_CHECK(ugrSum > 0 && backgroundLuminance > 0);
  return 8.0 * std::log10(0.25 / backgroundLuminance * ugrSum);
}

std::string formatUgr(double ugr) {
  return ugr < 10 ? std::string("<10") : fmt::format("{:.1f}", ugr);
}

double ugrFluxCorrection(double fluxLm, double tableFluxLm) {
  LUXPLAN_CHECK(fluxLm > 0 && tableFluxLm > 0);
  return 8.0 * std::log10(fluxLm / tableFluxLm);
}

UgrTable ugrTable(const Photometry& photometry, const std::string& source, double spacingToHeight) {
  const LuminousArea& area = photometry.metadata().luminousArea;
  if (area.empty())
    throw Error(
        source,
        "the file gives no luminous area (its luminous opening is a point), so its luminance and "
        "its UGR table cannot be computed");
  if (!(spacingToHeight >= 0.25 && spacingToHeight <= 4))
    throw Error(
        source,
        fmt::format("a UGR table's spacing-to-height ratio must lie within 0.25..4, not {:g}",
                    spacingToHeight));
  UgrTable table;
  table.spacingToHeight = spacingToHeight;
  const Metadata& m = photometry.metadata();
  table.fluxLm = m.declaredFluxLm > 0 ? m.declaredFluxLm : photometry.flux();
  const ZonalFluxes flux = zonalFluxes(photometry);
  const double h = kHeightAboveEyeM, spacing = spacingToHeight * h;
  for (int r = 0; r < UgrTable::kRooms; ++r) {
    const double roomX = UgrTable::kRoomSizes[r][0] * h, roomY = UgrTable::kRoomSizes[r][1] * h;
    const double count =
        std::max(1L, std::lround(roomX / spacing)) * std::max(1L, std::lround(roomY / spacing));
    // The walls between the eye and the luminaires' plane, m² (CIE 190 eq. 7).
    const double wallArea = 2 * h * (roomX + roomY);
    const double toFloor = flux.toFloorDirect[r];
    const double toWalls = flux.downward - toFloor;
    const double crosswise = ugrSum(photometry, area, roomX, roomY, spacing, View::Crosswise);
    const double endwise = ugrSum(photometry, area, roomX, roomY, spacing, View::Endwise);
    if (!(crosswise > 0) || !(endwise > 0))
      throw Error(
          source,
          fmt::format(
              "no luminaire of the {}H × {}H room sends light towards the observer's eye: a UGR "
              "table does not apply to it (an up-light?)",
              UgrTable::kRoomSizes[r][0], UgrTable::kRoomSizes[r][1]));
    for (int s = 0; s < UgrTable::kReflectanceSets; ++s) {
      const double* ft = kFT[s][r];
      // Indirect vertical illuminance at the eye (CIE 190 eq. 8), lx, and L_b = E / π.
      const double indirect =
          count / wallArea * (toFloor * ft[0] + toWalls * ft[1] + flux.upward * ft[2]);
      const double background = indirect / std::numbers::pi;
      if (!(background > 0))
        throw Error(
            source,
            "the luminaire lights no surface of the standard rooms (its flux is zero), so a UGR "
            "table does not apply to it");
      table.crosswise[r][s] = unifiedGlareRating(crosswise, background);
      table.endwise[r][s] = unifiedGlareRating(endwise, background);
    }
  }
  return table;
}

}  // namespace luxplan::photometry
