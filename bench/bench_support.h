// SPDX-License-Identifier: MIT
// Helpers shared by the benchmark programs.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "luxplan/compliance/grid.h"
#include "luxplan/core/scene.h"
#include "luxplan/io/project.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/transport/radiosity.h"
#include "luxplan/transport/solids.h"

namespace luxplan::bench {

// Places a regular array of downlights (one per ~4 m²) under each room's ceiling when the model
// has no luminaires, so the benchmark runs on any model.
inline void ensureLuminaires(Scene& scene) {
  if (!scene.luminaires.empty()) return;
  auto photometry =
      std::make_shared<const photometry::Photometry>(photometry::Photometry::lambertian(2000));
  int id = 0;
  for (const Room& room : scene.rooms) {
    Eigen::AlignedBox2d box;
    for (const Vec2& p : room.footprint) box.extend(p);
    const int nx = std::max(1, static_cast<int>(std::round(box.sizes().x() / 2)));
    const int ny = std::max(1, static_cast<int>(std::round(box.sizes().y() / 2)));
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const Vec2 p =
            box.min() + Vec2((i + 0.5) / nx * box.sizes().x(), (j + 0.5) / ny * box.sizes().y());
        if (!contains(room.footprint, p)) continue;
        Luminaire l;
        l.id = "B" + std::to_string(++id);
        l.position = Vec3(p.x(), p.y(), room.floorZ + room.height - 0.05);
        l.photometry = photometry;
        l.photometrySource = "lambertian";
        scene.luminaires.push_back(l);
      }
  }
}

// The work-plane grid points of every room (points inside furniture left out) as gather points,
// sorted by room, as the transport operator takes them.
inline std::vector<transport::GatherPoint> gridSamples(const io::Project& project,
                                                       const transport::RayCaster& caster,
                                                       Diagnostics& diagnostics) {
  std::vector<transport::GatherPoint> samples;
  for (std::size_t r = 0; r < project.scene.rooms.size(); ++r) {
    compliance::CalcGrid grid =
        compliance::makeGrid(project.scene, static_cast<int>(r), project.settings, diagnostics);
    grid.excludeInsideFurniture(transport::insideFurniture(project.scene, caster, grid.points));
    for (const Vec3& p : grid.points) samples.push_back({p, Vec3(0, 0, 1), 1.0, grid.room});
  }
  return samples;
}

}  // namespace luxplan::bench
