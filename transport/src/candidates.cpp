// SPDX-License-Identifier: MIT
#include "luxplan/transport/candidates.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
#include <system_error>

#include "luxplan/core/error.h"
#include "luxplan/transport/solids.h"

namespace luxplan::transport {
namespace {

constexpr const char* kContext = "candidate cells";
constexpr const char* kAcceptedForms = "free, ceiling or pendant:<height in m>";
constexpr double kMaxCells = 1e7;
// A surface at exactly the clearance does not reject a cell: the ceiling lies there in Ceiling
// mode with the default offset (= clearance). The tolerance absorbs the rounding of heights
// such as 11.3 − 0.1 m and is far below any clearance that matters for a luminaire.
constexpr double kLengthTolerance = 1e-6;

// Shortest text that reads back as the same double ("2.2", not "2.200000").
std::string formatNumber(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// A whole number of cells as digits ("31200000"); a spacing near 0 makes the count infinite.
std::string formatCount(double count) {
  if (!std::isfinite(count)) return "too many";
  char buffer[32];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, count, std::chars_format::fixed, 0);
  return std::string(buffer, result.ptr);
}

// Indices i of the grid cells along one axis whose centres origin + (i + ½) h lie in [lo, hi],
// limited to the grid's n cells. Doubles, so that an absurd spacing cannot overflow before the
// cell count has been checked.
struct AxisRange {
  double first = 0;
  double end = 0;  // one past the last
  double count() const { return std::max(0.0, end - first); }
};

AxisRange centresIn(double lo, double hi, double origin, double h, double n) {
  return {std::max(0.0, std::ceil((lo - origin) / h - 0.5)),
          std::min(n, std::floor((hi - origin) / h - 0.5) + 1)};
}

// A room as the cell test sees it: footprint, its bounding rectangle for a quick reject, and
// the open interval between floor and ceiling.
struct RoomVolume {
  const Polygon2* footprint;
  Eigen::AlignedBox2d rectangle;
  double floor;
  double ceiling;

  bool holds(const Vec3& p) const {
    const Vec2 xy = p.head<2>();
    return p.z() > floor && p.z() < ceiling && rectangle.contains(xy) && contains(*footprint, xy);
  }
};

// The grid cells examined for one room, numbered z-major, then y, then x, so that the kept ones
// come out in the order CandidateSet promises.
struct RoomBlock {
  std::array<AxisRange, 3> axes{};  // grid indices along x, y, z (z: one layer in Ceiling, Pendant)
  std::optional<double> layerZ;     // Ceiling and Pendant modes: the layer's height, m
  std::size_t firstCell = 0;        // number of the block's first cell among all examined cells

  double cellCount() const { return axes[0].count() * axes[1].count() * axes[2].count(); }

  // Centre of the block's cell `local` on the grid of cells `h` m from `origin`.
  Vec3 centre(std::size_t local, const Vec3& origin, double h) const {
    const auto nx = static_cast<std::size_t>(axes[0].count()),
               ny = static_cast<std::size_t>(axes[1].count());
    const double i = axes[0].first + static_cast<double>(local % nx);
    const double j = axes[1].first + static_cast<double>(local / nx % ny);
    const double k = axes[2].first + static_cast<double>(local / (nx * ny));
    return {origin.x() + (i + 0.5) * h, origin.y() + (j + 0.5) * h,
            layerZ ? *layerZ : origin.z() + (k + 0.5) * h};
  }
};

// Height of the room's single layer in Ceiling and Pendant modes; nullopt in Free mode and when
// the layer would not keep the clearance from the room's floor or ceiling (then the room gets
// no candidates).
std::optional<double> layerHeight(const Room& room, const CandidateSettings& s) {
  double z = 0;
  switch (s.mode) {
    case MountMode::Free:
      return std::nullopt;
    case MountMode::Ceiling:
      z = room.floorZ + room.height - s.ceilingOffset;
      break;
    case MountMode::Pendant:
      z = room.floorZ + s.pendantHeight;
      break;
  }
  const bool clear = z - room.floorZ >= s.clearance - kLengthTolerance &&
                     room.floorZ + room.height - z >= s.clearance - kLengthTolerance;
  return clear ? std::optional<double>(z) : std::nullopt;
}

void validate(const CandidateSettings& s) {
  if (!std::isfinite(s.spacing) || s.spacing < 0)
    throw Error(kContext, "spacing " + formatNumber(s.spacing) +
                              " m is not a positive length (0 takes it from the resolution)");
  if (s.spacing == 0 && s.resolution <= 0)
    throw Error(kContext, "resolution " + std::to_string(s.resolution) +
                              " is not a positive number of cells");
  if (!std::isfinite(s.clearance) || s.clearance <= 0)
    throw Error(kContext, "clearance " + formatNumber(s.clearance) + " m is not a positive length");
  // An offset or height below the clearance leaves every candidate too close to the ceiling or
  // the floor: say so instead of returning nothing.
  if (s.mode == MountMode::Ceiling &&
      !(std::isfinite(s.ceilingOffset) && s.ceilingOffset >= s.clearance - kLengthTolerance))
    throw Error(kContext, "ceiling offset " + formatNumber(s.ceilingOffset) +
                              " m is less than the clearance " + formatNumber(s.clearance) + " m");
  if (s.mode == MountMode::Pendant &&
      !(std::isfinite(s.pendantHeight) && s.pendantHeight >= s.clearance - kLengthTolerance))
    throw Error(kContext, "pendant height " + formatNumber(s.pendantHeight) +
                              " m is less than the clearance " + formatNumber(s.clearance) + " m");
}

}  // namespace

void parseMountMode(const std::string& text, CandidateSettings& settings) {
  if (text == "free") {
    settings.mode = MountMode::Free;
    return;
  }
  if (text == "ceiling") {
    settings.mode = MountMode::Ceiling;
    return;
  }
  constexpr std::string_view kPendant = "pendant:";
  if (text.starts_with(kPendant)) {
    const char* first = text.data() + kPendant.size();
    const char* last = text.data() + text.size();
    double height = 0;
    const auto [end, error] = std::from_chars(first, last, height);
    if (error == std::errc() && end == last && first != last && std::isfinite(height) &&
        height > 0) {
      settings.mode = MountMode::Pendant;
      settings.pendantHeight = height;
      return;
    }
    throw Error("mount mode", "\"" + text +
                                  "\": the pendant height must be a positive length in m; use " +
                                  kAcceptedForms);
  }
  throw Error("mount mode", "\"" + text + "\" is not a mount mode; use " + kAcceptedForms);
}

std::string toString(const CandidateSettings& settings) {
  switch (settings.mode) {
    case MountMode::Free:
      return "free";
    case MountMode::Ceiling:
      return "ceiling";
    case MountMode::Pendant:
      return "pendant:" + formatNumber(settings.pendantHeight);
  }
  return {};
}

CandidateSet makeCandidates(const Scene& scene, const RayCaster& caster,
                            const CandidateSettings& settings, Progress& progress) {
  validate(settings);
  progress.check();
  CandidateSet set;
  set.roomStart.assign(scene.rooms.size() + 1, 0);
  const Eigen::AlignedBox3d bounds = scene.bounds();
  if (bounds.isEmpty()) return set;  // no geometry, no grid
  const Vec3 origin = bounds.min();
  const double h = settings.spacing > 0 ? settings.spacing
                                        : std::min(bounds.sizes().maxCoeff() / settings.resolution,
                                                   settings.maxSpacing > 0
                                                       ? settings.maxSpacing
                                                       : std::numeric_limits<double>::infinity());
  set.spacing = h;
  // Cells per axis; the tolerance stops extent / (extent / resolution) rounding up to one more.
  const Vec3 gridCells = (bounds.sizes() / h).array().unaryExpr([](double n) {
    return std::max(1.0, std::ceil(n - 1e-9));
  });

  // Each room examines the cells over its footprint's bounding rectangle, between its floor and
  // ceiling or in its one layer.
  std::vector<RoomVolume> volumes;
  std::vector<RoomBlock> blocks;
  double cellCount = 0;  // in double until it is known to be within the limit
  for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
    const Room& room = scene.rooms[r];
    const bool excluded = r < settings.rooms.size() && !settings.rooms[r];
    Eigen::AlignedBox2d rectangle;
    for (const Vec2& v : room.footprint) rectangle.extend(v);
    volumes.push_back({&room.footprint, rectangle, room.floorZ, room.floorZ + room.height});
    RoomBlock block;
    block.layerZ = layerHeight(room, settings);
    const bool skipped = excluded || (settings.mode != MountMode::Free && !block.layerZ);
    if (!rectangle.isEmpty() && !skipped) {
      block.axes[0] =
          centresIn(rectangle.min().x(), rectangle.max().x(), origin.x(), h, gridCells.x());
      block.axes[1] =
          centresIn(rectangle.min().y(), rectangle.max().y(), origin.y(), h, gridCells.y());
      block.axes[2] = block.layerZ ? AxisRange{0, 1}
                                   : centresIn(room.floorZ, room.floorZ + room.height, origin.z(),
                                               h, gridCells.z());
    }
    cellCount += block.cellCount();
    blocks.push_back(block);
  }
  if (!(cellCount <= kMaxCells)) {
    throw Error(kContext,
                "spacing " + formatNumber(h) + " m would examine " + formatCount(cellCount) +
                    " cells, more than the limit of 10 million; choose a coarser spacing or a "
                    "lower resolution");
  }
  std::size_t totalCells = 0;
  for (RoomBlock& block : blocks) {
    block.firstCell = totalCells;
    totalCells += static_cast<std::size_t>(block.cellCount());
  }
  set.cellsVisited = totalCells;

  // The room (= block) of a cell, and the cell's centre.
  auto roomOfCell = [&](std::size_t cell) {
    const auto after =
        std::upper_bound(blocks.begin(), blocks.end(), cell,
                         [](std::size_t c, const RoomBlock& b) { return c < b.firstCell; });
    return static_cast<std::size_t>(after - blocks.begin()) - 1;
  };
  auto centreOf = [&](std::size_t room, std::size_t cell) {
    return blocks[room].centre(cell - blocks[room].firstCell, origin, h);
  };

  // A cell is its room's when that room is the first (scene order) to hold its centre, so that
  // overlapping rooms never share a candidate.
  const double queryRadius = std::max(0.0, settings.clearance - kLengthTolerance);
  std::vector<std::uint8_t> clearOfSurfaces(totalCells, 0);
  // Ceiling mode: each cell's height under the ceiling found above it (sloped roofs, lowered
  // ceilings), which a room's prism does not know.
  std::vector<double> cellZ(settings.mode == MountMode::Ceiling ? totalCells : 0, 0.0);
  const Vec3 up(0, 0, 1);
  // The first surface straight up, when it faces down towards the point (a ceiling, a roof, a
  // table's underside): nullopt above the roof (nothing) or inside a solid (its back).
  auto ceilingAbove = [&](const Vec3& p) -> std::optional<double> {
    const auto hit = caster.firstHit(p, up);
    if (!hit || scene.faceNormal(hit->triangle).dot(up) >= 0) return std::nullopt;
    return p.z() + hit->distance;
  };
  // The ceiling over a cell: straight up from its work plane, through furniture (shelves,
  // wall cabinets), the first other surface, when it faces down. A sloped roof, a lowered
  // ceiling or a lining under the roof is lower than the room's prism says. nullopt where that
  // surface faces up (the ray started inside a solid) or there is none.
  // Returns its height and the vertical drop that keeps `offset` from it along its normal.
  auto ceilingOver = [&](const Vec3& from,
                         double offset) -> std::optional<std::pair<double, double>> {
    Vec3 q = from;
    for (int pass = 0; pass < 8; ++pass) {
      const auto hit = caster.firstHit(q, up);
      if (!hit) return std::nullopt;
      q.z() += hit->distance;
      if (scene.faceRoles()[hit->triangle] == SurfaceRole::Furniture) {
        q.z() += 1e-4;
        continue;
      }
      const double facing = -scene.faceNormal(hit->triangle).dot(up);
      if (facing <= 0) return std::nullopt;
      return std::pair{q.z(), offset / std::max(facing, 0.2)};
    }
    return std::nullopt;
  };
  std::atomic<std::size_t> done{0};
  progress.report(kContext, 0);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, totalCells, 1024),
      [&](const tbb::blocked_range<std::size_t>& range) {
        progress.check();
        for (std::size_t c = range.begin(); c != range.end(); ++c) {
          const std::size_t room = roomOfCell(c);
          Vec3 p = centreOf(room, c);
          if (!volumes[room].holds(p)) continue;
          const auto earlier = volumes.begin() + static_cast<std::ptrdiff_t>(room);
          if (std::any_of(volumes.begin(), earlier,
                          [&](const RoomVolume& v) { return v.holds(p); }))
            continue;
          if (settings.mode == MountMode::Ceiling) {
            const RoomVolume& v = volumes[room];
            const Vec3 from(p.x(), p.y(), v.floor + std::min(0.8, 0.5 * (v.ceiling - v.floor)));
            const auto ceiling = ceilingOver(from, settings.ceilingOffset);
            // Under the room's own ceiling (within the ray's single precision) or above it: the
            // exact layer; under a lower or sloped one, the offset from it along its normal.
            // (10 µm more, so the ray's single precision does not bring it within the clearance.)
            if (ceiling && ceiling->first < v.ceiling - 1e-4)
              p.z() = ceiling->first - ceiling->second - 1e-5;
            if (p.z() - v.floor < settings.clearance - kLengthTolerance || !ceilingAbove(p))
              continue;
            cellZ[c] = p.z();
          } else if (!ceilingAbove(p)) {
            continue;  // above the roof or in it: not in the room
          }
          clearOfSurfaces[c] = caster.surfaceWithin(p, queryRadius) ? 0 : 1;
        }
        const std::size_t finished = done += range.size();
        progress.report(kContext, static_cast<double>(finished) / static_cast<double>(totalCells));
      });
  progress.check();

  // Closed furniture has no surface near the middle of a large cupboard: test what is left,
  // in one batch.
  std::vector<Vec3> positions;
  std::vector<std::int32_t> rooms;
  for (std::size_t c = 0; c < totalCells; ++c)
    if (clearOfSurfaces[c]) {
      const std::size_t room = roomOfCell(c);
      positions.push_back(centreOf(room, c));
      if (!cellZ.empty()) positions.back().z() = cellZ[c];
      rooms.push_back(static_cast<std::int32_t>(room));
    }
  progress.report("candidate furniture test", 0);
  const std::vector<std::uint8_t> inside = insideFurniture(scene, caster, positions);
  progress.check();
  for (std::size_t n = 0; n < positions.size(); ++n)
    if (!inside[n]) {
      set.positions.push_back(positions[n]);
      set.room.push_back(rooms[n]);
      ++set.roomStart[static_cast<std::size_t>(rooms[n]) + 1];
    }
  for (std::size_t r = 0; r < scene.rooms.size(); ++r) set.roomStart[r + 1] += set.roomStart[r];
  progress.report("candidate furniture test", 1);
  return set;
}

CandidateLattice::CandidateLattice(const CandidateSet& candidates) : m_spacing(candidates.spacing) {
  if (!(m_spacing > 0)) return;
  for (std::size_t r = 0; r + 1 < candidates.roomStart.size(); ++r) {
    if (candidates.roomStart[r] == candidates.roomStart[r + 1]) {
      m_origin.emplace_back(0, 0, 0);
      continue;
    }
    const Vec3 origin = candidates.positions[candidates.roomStart[r]];
    m_origin.push_back(origin);
    for (std::size_t c = candidates.roomStart[r]; c < candidates.roomStart[r + 1]; ++c) {
      const Vec3 steps = (candidates.positions[c] - origin) / m_spacing;
      const Vec3 rounded(std::round(steps.x()), std::round(steps.y()), std::round(steps.z()));
      if ((steps - rounded).cwiseAbs().maxCoeff() > 1e-6) continue;  // off the grid
      m_cells.push_back(
          {Cell{static_cast<std::int64_t>(r), static_cast<std::int64_t>(rounded.z()),
                static_cast<std::int64_t>(rounded.y()), static_cast<std::int64_t>(rounded.x())},
           c});
    }
  }
  std::sort(m_cells.begin(), m_cells.end());
}

bool CandidateLattice::corners(const Vec3& position, std::int32_t room,
                               std::vector<Corner>& corners) const {
  corners.clear();
  if (room < 0 || static_cast<std::size_t>(room) >= m_origin.size()) return false;
  const Vec3 steps = (position - m_origin[static_cast<std::size_t>(room)]) / m_spacing;
  // Per axis: the lower index and the weight of the upper one; at (within 1e-9 of a cell) a
  // grid plane, that plane alone.
  std::array<std::int64_t, 3> low{};
  std::array<double, 3> upper{};
  for (int a = 0; a < 3; ++a) {
    const double v = steps[a];
    if (!std::isfinite(v) || std::abs(v) > 1e9) return false;
    double floor = std::floor(v), t = v - floor;
    if (t > 1 - 1e-9) {
      floor += 1;
      t = 0;
    } else if (t < 1e-9) {
      t = 0;
    }
    low[static_cast<std::size_t>(a)] = static_cast<std::int64_t>(floor);
    upper[static_cast<std::size_t>(a)] = t;
  }
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1;
    std::array<std::int64_t, 3> index = low;
    for (std::size_t a = 0; a < 3; ++a) {
      const bool up = (corner >> a) & 1;
      weight *= up ? upper[a] : 1 - upper[a];
      if (up) ++index[a];
    }
    if (weight == 0) continue;
    const Cell cell{room, index[2], index[1], index[0]};
    const auto it =
        std::lower_bound(m_cells.begin(), m_cells.end(), cell,
                         [](const auto& entry, const Cell& c) { return entry.first < c; });
    if (it == m_cells.end() || it->first != cell) {
      corners.clear();
      return false;
    }
    corners.push_back({it->second, weight});
  }
  return true;
}

}  // namespace luxplan::transport
