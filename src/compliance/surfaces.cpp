// SPDX-License-Identifier: MIT
#include "luxplan/compliance/surfaces.h"

#include <algorithm>
#include <cmath>

#include "luxplan/core/error.h"

namespace luxplan::compliance {

std::vector<SurfaceSample> surfaceSamples(const Scene& scene, int room, SurfaceRole role,
                                          double spacing, double lift) {
  LUXPLAN_CHECK(spacing > 0);
  std::vector<SurfaceSample> samples;
  for (std::size_t t = 0; t < scene.triangleCount(); ++t) {
    if (scene.faceRooms()[t] != room || scene.faceRoles()[t] != role) continue;
    const double area = scene.faceArea(t);
    if (!(area > 0)) continue;
    const auto& tri = scene.triangles()[t];
    const Vec3& a = scene.vertices()[tri[0]];
    const Vec3& b = scene.vertices()[tri[1]];
    const Vec3& c = scene.vertices()[tri[2]];
    const Vec3 n = scene.faceNormal(t);
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int cuts = std::max(1, static_cast<int>(std::ceil(longest / spacing - 1e-9)));
    const double piece = area / (static_cast<double>(cuts) * cuts);
    const Vec3 u = (b - a) / cuts, v = (c - a) / cuts;
    // The n² sub-triangles of the regular subdivision: n(n+1)/2 upright ones with their centroid at
    // (i + 1/3, j + 1/3), n(n-1)/2 inverted ones at (i + 2/3, j + 2/3), all of equal area, so
    // their centroids are the midpoint rule of the face's mean.
    for (int i = 0; i < cuts; ++i)
      for (int j = 0; i + j < cuts; ++j) {
        samples.push_back({a + (i + 1.0 / 3) * u + (j + 1.0 / 3) * v + lift * n, n, piece});
        if (i + j + 1 < cuts)
          samples.push_back({a + (i + 2.0 / 3) * u + (j + 2.0 / 3) * v + lift * n, n, piece});
      }
  }
  return samples;
}

SurfaceResult surfaceStatistics(std::span<const SurfaceSample> samples,
                                std::span<const double> illuminance, double maintenanceFactor) {
  LUXPLAN_CHECK(samples.size() == illuminance.size());
  SurfaceResult result;
  if (samples.empty()) return result;
  result.computed = true;
  result.pointCount = samples.size();
  double weighted = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    result.areaM2 += samples[k].area;
    weighted += samples[k].area * illuminance[k];
  }
  const auto [lo, hi] = std::minmax_element(illuminance.begin(), illuminance.end());
  result.average = result.areaM2 > 0 ? maintenanceFactor * weighted / result.areaM2 : 0;
  result.minimum = maintenanceFactor * *lo;
  result.maximum = maintenanceFactor * *hi;
  result.uniformity = result.average > 0 ? result.minimum / result.average : 0;
  return result;
}

}  // namespace luxplan::compliance
