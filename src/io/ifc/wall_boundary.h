// SPDX-License-Identifier: MIT
// Private to the IFC reader: where the walls around a room's footprint lie, and the footprint
// grown edge by edge to a line inside them (the room area rules of authoring tools: a room
// measured to the wall centre lines instead of the wall finish).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "ifc_mesh.h"

namespace luxplan::io::ifc {

/// A horizontal section of a closed solid: the segments where its faces cross the plane, in m.
struct WallSection {
  std::vector<std::array<Vec2, 2>> segments;
  Eigen::AlignedBox2d bounds;
  /// The centre line of the wall as modelled (its layer set's middle), a point and a unit
  /// direction, m; unset when the file does not say. A wall trimmed where another overlaps it
  /// is thinner there than its layers, and its centre line stays where the layers put it.
  std::optional<std::array<Vec2, 2>> centreLine;
};

/// The section of `mesh` (file units; `scale` m per unit) by the plane at height `z` (m).
WallSection horizontalSection(const Mesh& mesh, double z, double scale);

/// The wall an edge of a footprint borders, as distances along the edge's outward normal (m):
/// the wall's near face and its far face, medians over points spread along the edge.
struct EdgeWall {
  bool walled = false;  ///< most of the edge's points have a wall right outside them
  double nearFace = 0;  ///< from the edge to the wall's face on the room's side, m (about 0)
  double farFace = 0;   ///< from the edge to the wall's other face, m
  /// From the edge to the wall's centre line, m: its stated centre line where it has one
  /// parallel to the edge, else midway between its faces.
  double centre = 0;
  bool exterior = false;  ///< beyond the wall most points are in no room (`inRoom` false)
};

/// For each edge i (from footprint[i] to footprint[i + 1]) of a counter-clockwise footprint, the
/// wall right outside it: of the sections in `walls`, the one whose material along the edge's
/// normal starts nearest the edge (within 3 cm), at most 1 m thick (a lining is a wall of its
/// own, not part of the wall behind it). `inRoom(p)` tells whether a point (m) beyond the wall
/// and whatever touches it lies in a room, which makes the wall an interior one.
std::vector<EdgeWall> edgeWalls(const Polygon2& footprint,
                                const std::vector<const WallSection*>& walls,
                                const std::function<bool(const Vec2&)>& inRoom);

/// The polygon whose edge i lies on edge i of `polygon` (counter-clockwise) moved out by
/// `offsets[i]` m along its outward normal; consecutive moved edges meet where their lines
/// cross, and parallel ones are joined by a connecting edge. nullopt when the result is not a
/// simple counter-clockwise polygon (an offset larger than the edges it passes).
std::optional<Polygon2> offsetEdges(const Polygon2& polygon, const std::vector<double>& offsets);

}  // namespace luxplan::io::ifc
