// SPDX-License-Identifier: MIT
#include "contours.h"

#include <cmath>
#include <limits>

namespace luxplan::report::detail {

std::vector<ContourSegment> isoline(const Grid& grid, double level) {
  std::vector<ContourSegment> segments;
  if (grid.countU < 2 || grid.countV < 2) return segments;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto nu = static_cast<std::size_t>(grid.countU), nv = static_cast<std::size_t>(grid.countV);
  std::vector<double> value(nu * nv, nan);
  std::vector<Vec2> where(nu * nv, Vec2::Zero());
  for (const GridPoint& p : grid.points) {
    if (p.iu < 0 || p.iv < 0 || p.iu >= grid.countU || p.iv >= grid.countV) continue;
    const std::size_t k = static_cast<std::size_t>(p.iv) * nu + static_cast<std::size_t>(p.iu);
    value[k] = p.illuminance;
    where[k] = p.position.head<2>();
  }
  // Corners counter-clockwise: (u, v), (u+1, v), (u+1, v+1), (u, v+1).
  for (std::size_t v = 0; v + 1 < nv; ++v)
    for (std::size_t u = 0; u + 1 < nu; ++u) {
      const std::size_t k[4] = {v * nu + u, v * nu + u + 1, (v + 1) * nu + u + 1, (v + 1) * nu + u};
      double e[4];
      bool complete = true;
      for (int c = 0; c < 4; ++c) {
        e[c] = value[k[c]];
        complete = complete && !std::isnan(e[c]);
      }
      if (!complete) continue;
      int mask = 0;
      for (int c = 0; c < 4; ++c) mask |= (e[c] >= level ? 1 : 0) << c;
      if (mask == 0 || mask == 15) continue;
      // Crossing on edge c (corner c to corner c+1).
      auto cross = [&](int c) -> Vec2 {
        const int d = (c + 1) % 4;
        const double t = (level - e[c]) / (e[d] - e[c]);
        return where[k[c]] + t * (where[k[d]] - where[k[c]]);
      };
      std::vector<int> edges;
      for (int c = 0; c < 4; ++c) {
        const bool inC = (mask >> c) & 1, inD = (mask >> ((c + 1) % 4)) & 1;
        if (inC != inD) edges.push_back(c);
      }
      if (edges.size() == 2) {
        segments.push_back({cross(edges[0]), cross(edges[1])});
      } else if (edges.size() == 4) {
        // Saddle: corners 0 and 2 on one side, 1 and 3 on the other. If the centre is on the
        // side of corner 0, corners 0 and 2 connect through the middle and the lines cut off
        // corners 1 and 3; otherwise they cut off corners 0 and 2.
        const double centre = (e[0] + e[1] + e[2] + e[3]) / 4;
        const bool centreIn = centre >= level;
        const bool corner0In = mask & 1;
        if (centreIn == corner0In) {
          segments.push_back({cross(0), cross(1)});  // around corner 1
          segments.push_back({cross(2), cross(3)});  // around corner 3
        } else {
          segments.push_back({cross(3), cross(0)});  // around corner 0
          segments.push_back({cross(1), cross(2)});  // around corner 2
        }
      }
    }
  return segments;
}

std::vector<double> contourLevels(double lo, double hi, int maxLevels) {
  std::vector<double> levels;
  if (!(hi > lo) || maxLevels < 1) return levels;
  const double rough = (hi - lo) / (maxLevels + 1);
  const double decade = std::pow(10.0, std::floor(std::log10(rough)));
  double step = decade;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * decade;
    if ((hi - lo) / step <= maxLevels + 1) break;
  }
  for (double x = std::floor(lo / step + 1) * step; x < hi - 1e-9 * step; x += step)
    if (x > lo) levels.push_back(x);
  while (static_cast<int>(levels.size()) > maxLevels) levels.pop_back();
  return levels;
}

double roundUp(double value) {
  if (!(value > 0)) return 1;
  const double decade = std::pow(10.0, std::floor(std::log10(value)));
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (f * decade >= value * (1 - 1e-12)) return f * decade;
  return 10 * decade;
}

}  // namespace luxplan::report::detail
