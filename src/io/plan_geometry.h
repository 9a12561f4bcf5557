// SPDX-License-Identifier: MIT
// Private to the plan reader: the parsed, validated floor plan of one storey and the generation
// of its 3D interior surfaces. Lengths in m, z up.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "luxplan/core/diagnostics.h"
#include "luxplan/core/geometry.h"
#include "luxplan/core/scene.h"

namespace luxplan::io::plan {

/// Tolerance in m for snapping an opening to the floor or the ceiling and for comparing lengths.
constexpr double kLengthEpsilon = 1e-6;
/// How far in m a door's or window's "at" may be off the wall, and how far the gap between two
/// walls may differ from the stated wall thickness.
constexpr double kSnapTolerance = 0.02;
/// Solid wall in m that must remain between an opening and a wall end or another opening.
constexpr double kMinimumPier = 0.01;
/// Largest angle between two walls that still count as parallel, radians (0.5°).
constexpr double kParallelTolerance = 0.0087;

/// Material indices (into Scene::materials) of one room's surfaces.
struct RoomMaterials {
  std::uint32_t floor = 0;
  std::uint32_t walls = 0;
  std::uint32_t ceiling = 0;
};

/// A room as the geometry needs it.
struct PlanRoom {
  std::string name;
  std::string pointer;  ///< JSON pointer of the room object, for messages
  Polygon2 polygon;     ///< clear outline, counter-clockwise, m
  /// File numbering of each counter-clockwise edge (edge k runs from polygon[k] to polygon[k+1];
  /// it is edge inputEdge[k] of the polygon as written, which may have been clockwise).
  std::vector<std::size_t> inputEdge;
  double floorZ = 0;  ///< m
  double height = 0;  ///< clear height, m
  RoomMaterials materials;
  std::int32_t sceneRoom = -1;  ///< index in Scene::rooms
};

enum class OpeningKind { Door, Doorway, Window };

/// A door, doorway or window as written in the plan, units already converted to m.
struct PlanOpening {
  OpeningKind kind = OpeningKind::Door;
  std::string pointer;    ///< JSON pointer of the opening object
  std::size_t index = 0;  ///< position in the storey's "openings" array
  /// One room (window, door to the outside) or two (door or doorway between rooms); indices into
  /// PlanStorey::rooms. Reveals belong to the first.
  std::vector<std::size_t> rooms;
  Vec2 at = Vec2::Zero();          ///< a point on or in the wall, m
  double width = 0;                ///< clear width, m
  double height = 0;               ///< clear height of the opening, m
  double sill = 0;                 ///< bottom of the opening above the floor, m (0 for doors)
  bool closedLeaf = false;         ///< doors only: a leaf closes the opening
  std::uint32_t leafMaterial = 0;  ///< doors: the leaf; windows: the glazing
  /// Doors between rooms: the wall thickness to expect (unset: any gap up to the thickest wall).
  /// Windows and doors to the outside: depth of the reveal.
  std::optional<double> thickness;
};

/// One storey, ready for geometry.
struct PlanStorey {
  std::string name;
  double elevation = 0;  ///< m
  std::vector<PlanRoom> rooms;
  std::vector<PlanOpening> openings;
};

/// Plan-wide settings the geometry needs.
struct GeometrySettings {
  std::string file;                     ///< for messages
  double wallThickness = 0.12;          ///< interior walls, m
  double exteriorWallThickness = 0.30;  ///< exterior walls, m (default reveal depth)
};

/// Generates floors, ceilings and walls of every room of the storey, with the openings cut out,
/// their reveals, door leaves and glazing. Faces go to `scene`; rooms must already be in
/// scene.rooms (PlanRoom::sceneRoom). Throws luxplan::Error at the opening's pointer when an
/// opening does not find or fit its wall or overlaps another.
void buildStorey(const PlanStorey& storey, const GeometrySettings& settings, Scene& scene);

/// A furniture box standing on `baseZ` (m): centre and size in m, rotation about z in degrees
/// (counter-clockwise). Generates the top and four sides (no bottom), normals outward.
void addBox(Scene& scene, const Vec2& center, const Vec3& size, double rotationDeg, double baseZ,
            std::uint32_t material, std::int32_t room, std::uint32_t element);

/// The footprint corners of such a box, counter-clockwise, m.
Polygon2 boxFootprint(const Vec2& center, const Vec3& size, double rotationDeg);

/// Interiors of two simple polygons overlap (touching along edges or at points does not count).
bool interiorsOverlap(const Polygon2& a, const Polygon2& b);

}  // namespace luxplan::io::plan
