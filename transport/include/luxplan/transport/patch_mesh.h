// SPDX-License-Identifier: MIT
// The scene's surfaces cut into small triangles (patches), the elements of radiosity.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "luxplan/core/progress.h"
#include "luxplan/core/scene.h"

namespace luxplan::transport {

struct PatchMeshSettings {
  double targetEdgeLength = 0.3;  ///< CGAL isotropic remeshing target, m (> 0)
  double minPatchArea =
      0.005;  ///< regions smaller than this are no patches (PatchMesh::smallRegions), m²
  /// The room each face belongs to (facingRooms()), instead of Scene::faceRooms(); null: the
  /// scene's.
  const std::vector<std::int32_t>* faceRooms = nullptr;
};

/// A planar region: connected-or-not faces of one source element that share a plane and all
/// surface attributes. Every patch belongs to exactly one region.
struct PatchRegion {
  Vec3 normal = Vec3::UnitZ();  ///< unit normal, the side that receives light
  double offset = 0;            ///< plane: normal · x = offset, m
  std::uint32_t material = 0;   ///< index into Scene::materials()
  double reflectance = 0;       ///< ρ of the material
  SurfaceRole role = SurfaceRole::Other;
  std::int32_t room = -1;
  std::uint32_t element = 0;           ///< index into Scene::elements()
  std::vector<std::uint32_t> patches;  ///< indices of its patches
};

/// Triangular patches with their region. Patches of different regions do not share vertices.
struct PatchMesh {
  std::vector<Vec3> vertices;                           ///< m
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< patches, wound like the source faces
  std::vector<std::uint32_t> patchRegion;               ///< region of each patch
  std::vector<PatchRegion> regions;
  std::size_t keptRegions =
      0;  ///< detail regions (small or narrow): faces kept, bisected to the target
  /// Regions below the minimum patch area (a railing's facets, a handle) are not patches: they
  /// block light but reflect none. Their number and area, m².
  std::size_t smallRegions = 0;
  double smallArea = 0;
  /// Faces that coincide with a larger region's, facing the same way (two elements' surfaces in
  /// one place): the room sees one surface, so these are no patches. Their number and area, m².
  std::size_t coincidentFaces = 0;
  double coincidentArea = 0;
  std::size_t fallbackRegions = 0;  ///< regions CGAL could not mesh within budget: faces bisected
  /// In a scene with rooms, faces that face none (the outside of the building, faces inside
  /// walls or openings) are not patches: they block light (the ray caster has them) but take
  /// no part in interreflection. Their number and area, m².
  std::size_t outsideFaces = 0;
  double outsideArea = 0;

  std::size_t patchCount() const { return triangles.size(); }
  Vec3 centroid(std::size_t patch) const;
  double area(std::size_t patch) const;  ///< m²
  const Vec3& normal(std::size_t patch) const { return regions[patchRegion[patch]].normal; }
  double reflectance(std::size_t patch) const { return regions[patchRegion[patch]].reflectance; }
};

/// A planar region before remeshing: its attributes (patches empty) and its source faces.
struct SourceRegion {
  PatchRegion region;
  std::vector<std::uint32_t> faces;  ///< indices of the scene's triangles, ascending
};

/// Whether face `face` can be a patch: in a scene with rooms, only a face that faces one by
/// `faceRooms` (the room of each face, facingRooms().rooms or Scene::faceRooms(); see
/// PatchMesh::outsideFaces); in a scene without rooms, every face.
bool facesARoom(const Scene& scene, const std::vector<std::int32_t>& faceRooms, std::size_t face);

/// Groups the scene's non-degenerate faces that face a room (facesARoom()) by (element,
/// material, role, room, plane). Faces
/// share a plane when their unit normals differ by less than about 1e-4 rad and their offsets
/// by less than 1e-6 m × the scene's size (bounding-box diagonal, at least 1 m). The region
/// normal is the area-weighted mean face normal (unit); its offset is the normal · the
/// area-weighted centroid. Regions are ordered by their first face; buildPatchMesh() returns
/// its regions in this order.
/// `faceRooms`: the room of each face instead of Scene::faceRooms() (null: the scene's).
std::vector<SourceRegion> planarRegions(const Scene& scene,
                                        const std::vector<std::int32_t>* faceRooms = nullptr);

class RayCaster;

/// The rooms faces belong to for light transport, corrected by what their fronts see.
struct FacingRooms {
  std::vector<std::int32_t> rooms;  ///< per face
  std::size_t joined = 0;           ///< faces of no room that look into one
  double joinedArea = 0;            ///< m²
  std::size_t exterior = 0;         ///< faces of a room that see only the sky
  double exteriorArea = 0;          ///< m²
};

/// Scene::faceRooms(), with two corrections an importer that looks up a face's room at its
/// nudged centroid cannot make. A face of no room whose front looks into a room within 1 m
/// (a closed door's leaf set in its frame, the reveals of windows and doors, the sides of a
/// slab's opening) belongs to that room: it reflects light, which the patch mesh would
/// otherwise drop (FZK-Haus: the ground floor's rooms 1 to 3 % dark against a path tracer).
/// A face, not a floor, of a room whose front sees nothing in any of five directions (the
/// top of a pitched roof inside the prism of the attic under it) belongs to none. Rays from
/// the face's centroid along its normal and four directions tilted 50° from it; a room is
/// entered where a point along such a ray, before the ray's first hit, lies in a room's prism.
/// Parallel (TBB). Without rooms, the scene's own (all −1).
FacingRooms facingRooms(const Scene& scene, const RayCaster& caster);

/// Groups the scene's faces into planar regions (planarRegions()) and remeshes each with CGAL
/// isotropic remeshing on OpenMesh to about `targetEdgeLength`, with the region borders and sharp
/// edges kept (border edges split to at most 4/3 of the target first, then protected), and no
/// slivers: the isotropic mesh is seeded by a CGAL 2D Delaunay refinement of the region and kept
/// where no angle is below 20° and no edge above 1.4 × the target; elsewhere (features narrower
/// than the target) the Delaunay mesh is kept, which has angles of at least about 20.7° unless the
/// input has smaller ones, and is finer only where the region is narrow. Patches keep the winding
/// of the source faces (right-hand normal = region normal). Degenerate input faces are skipped.
/// Before CGAL sees a region it is cleaned in its plane: points within 0.1 mm merged, faces
/// thinner than that dropped, edges split at T-junctions, border points collinear with their
/// neighbours next to short edges dropped. Regions below `minPatchArea` keep their faces. A
/// region gets at most 8 (A / h² + P / h) + P / 1 cm + 16 patches (area A, border length P, target
/// h); one whose meshing fails (a CGAL exception, a non-finite point, crossing borders, border
/// angles below 0.5°) or exceeds that budget keeps its faces bisected to 4/3 h (counted in
/// fallbackRegions; unsplit where even that exceeds the budget). No patch vertex is non-finite.
/// Reports stage "patch mesh" once per region. Throws Cancelled; the target edge length must be
/// a positive finite length (checked: the CLI and the project reader bound it).
PatchMesh buildPatchMesh(const Scene& scene, const PatchMeshSettings& settings, Progress& progress);

}  // namespace luxplan::transport
