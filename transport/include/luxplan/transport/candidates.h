// SPDX-License-Identifier: MIT
// Candidate luminaire positions for inverse design: a fine grid over the building, kept where a
// luminaire can hang (free interior space with a clearance from every surface), restricted by
// a mounting mode.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "luxplan/core/progress.h"
#include "luxplan/core/scene.h"
#include "luxplan/transport/ray_caster.h"

namespace luxplan::transport {

enum class MountMode : std::uint8_t {
  Free,     ///< anywhere in the room's free volume (3D grid, as Gkaravelis et al. 2015)
  Ceiling,  ///< one layer at `ceilingOffset` below each room's ceiling (the architectural default)
  Pendant,  ///< one layer at `pendantHeight` above each room's floor
};

struct CandidateSettings {
  MountMode mode = MountMode::Ceiling;
  int resolution = 64;  ///< cells along the longest side of the building's bounding box
  double spacing = 0;   ///< cell size in m; > 0 overrides `resolution`
  /// Largest cell from the resolution, m: 64 cells over a 100 m building would be 1.6 m, two to
  /// a small office; a ceiling grid's module is 0.6–0.75 m.
  double maxSpacing = 0.75;
  double clearance = 0.1;      ///< least distance from any surface, m
  double ceilingOffset = 0.1;  ///< Ceiling mode: distance below the ceiling, m
  double pendantHeight = 2.2;  ///< Pendant mode: height above the room's floor, m
  /// Per scene room, 0 where the room gets no candidates (a part of the building is designed);
  /// empty: every room gets them.
  std::vector<char> rooms;
};

/// Parses "free", "ceiling" or "pendant:<height in m>" into the mode fields of `settings`;
/// throws luxplan::Error naming `text` otherwise.
void parseMountMode(const std::string& text, CandidateSettings& settings);
std::string toString(const CandidateSettings& settings);  ///< "free", "ceiling", "pendant:2.2"

/// Candidate cells, sorted by room (rooms in scene order), then by z, y, x.
struct CandidateSet {
  std::vector<Vec3> positions;         ///< cell centres, m
  std::vector<std::int32_t> room;      ///< room of each candidate (index into Scene::rooms)
  std::vector<std::size_t> roomStart;  ///< candidates of room r are [roomStart[r], roomStart[r+1])
  double spacing = 0;                  ///< cell size used, m
  std::size_t cellsVisited = 0;        ///< grid cells examined
  std::size_t size() const { return positions.size(); }
};

/// Each room's candidates as a grid, for interpolating between them: the cell holding a
/// position and the candidates at its corners. The grid of a room has the set's spacing and
/// the room's first candidate as its origin (makeCandidates() puts every room on one grid);
/// a candidate more than 1e-6 of a cell off its room's grid (a hand-made set) is not on it.
class CandidateLattice {
 public:
  explicit CandidateLattice(const CandidateSet& candidates);

  struct Corner {
    std::size_t candidate;
    double weight;
  };
  /// The candidates of `room` at the corners of the cell that holds `position`, with their
  /// bilinear weights within a layer of candidates (trilinear between layers), corners of
  /// weight 0 left out: one corner at a candidate, two on an edge between two. False (and
  /// `corners` empty) when a corner of non-zero weight is not a candidate of the room's grid:
  /// the cell lies across a wall, furniture or the room's edge.
  bool corners(const Vec3& position, std::int32_t room, std::vector<Corner>& corners) const;

 private:
  using Cell = std::array<std::int64_t, 4>;  // room, z, y, x index
  double m_spacing = 0;
  std::vector<Vec3> m_origin;                         // per room: its first candidate
  std::vector<std::pair<Cell, std::size_t>> m_cells;  // sorted by cell
};

/// The grid has cubic cells of `spacing` (or longest bounding-box side / resolution) aligned with
/// the scene's bounding box; a cell centre is kept when it lies inside a room's footprint, between
/// that room's floor and ceiling, outside furniture, and no surface lies within `clearance` of it.
/// Ceiling and Pendant modes put one layer per room at the stated height instead of the grid's
/// z layers (x, y still on the grid). Throws luxplan::Error for a non-positive spacing or
/// resolution, or when more than 10 million cells would be examined; Cancelled.
///
/// Details: a surface at exactly `clearance` (to 1 µm) does not reject a cell, so the default
/// Ceiling layer (offset = clearance) is kept. A cell whose centre several rooms hold belongs to
/// the first in scene order. A room whose Ceiling or Pendant layer would come within `clearance`
/// of its own floor or ceiling gets no candidates; a ceiling offset or pendant height below
/// `clearance` (no room could have any) throws luxplan::Error, as does a non-positive clearance.
/// Cells examined: those over each room's footprint rectangle. Progress stages "candidate
/// cells" and "candidate furniture test".
CandidateSet makeCandidates(const Scene& scene, const RayCaster& caster,
                            const CandidateSettings& settings, Progress& progress);

}  // namespace luxplan::transport
