// SPDX-License-Identifier: MIT
// Grouping of scene faces into planar regions, and patch geometry. No CGAL here, so this file
// compiles in seconds; the remeshing lives in patch_mesh.cpp.
#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "luxplan/transport/patch_mesh.h"

namespace luxplan::transport {

namespace {

// Normals closer than this (chord of the unit sphere ≈ angle in rad) share a plane.
constexpr double kNormalTolerance = 1e-4;
// Offsets closer than this × the scene size share a plane.
constexpr double kOffsetTolerance = 1e-6;
// Normals are hashed on a grid coarser than the tolerance; a match is searched in the 27
// neighbouring cells, so no two faces within tolerance are missed at a cell boundary.
constexpr double kNormalCell = 1e-3;

struct AttributeKey {
  std::uint32_t element, material;
  SurfaceRole role;
  std::int32_t room;
  auto operator<=>(const AttributeKey&) const = default;
};

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    return std::hash<std::int64_t>()(k.x * 73856093 ^ k.y * 19349663 ^ k.z * 83492791);
  }
};

// Faces of one attribute group being clustered by plane.
struct PlaneCluster {
  Vec3 referenceNormal;  // of the first face: clusters do not drift as faces join
  double referenceOffset;
  std::size_t region;  // index into the output
};

struct AttributeGroup {
  std::vector<PlaneCluster> clusters;
  std::unordered_map<CellKey, std::vector<std::size_t>, CellHash> cells;
};

CellKey cellOf(const Vec3& n) {
  return {static_cast<std::int64_t>(std::floor(n.x() / kNormalCell)),
          static_cast<std::int64_t>(std::floor(n.y() / kNormalCell)),
          static_cast<std::int64_t>(std::floor(n.z() / kNormalCell))};
}

}  // namespace

bool facesARoom(const Scene& scene, const std::vector<std::int32_t>& faceRooms, std::size_t face) {
  return scene.rooms.empty() || faceRooms[face] >= 0;
}

std::vector<SourceRegion> planarRegions(const Scene& scene,
                                        const std::vector<std::int32_t>* faceRooms) {
  const std::vector<std::int32_t>& roomOf = faceRooms ? *faceRooms : scene.faceRooms();
  std::vector<SourceRegion> regions;
  if (scene.triangleCount() == 0) return regions;
  const double size = std::max(1.0, scene.bounds().diagonal().norm());
  const double offsetTolerance = kOffsetTolerance * size;

  std::map<AttributeKey, AttributeGroup> groups;
  std::vector<Vec3> weightedNormal, weightedCentroid;
  std::vector<double> regionArea;
  const auto& tris = scene.triangles();
  const auto& verts = scene.vertices();
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const double area = scene.faceArea(t);
    const Vec3 n = scene.faceNormal(t);
    if (!(area > 0) || n.isZero()) continue;
    if (!facesARoom(scene, roomOf, t)) continue;
    const Vec3 c = (verts[tris[t][0]] + verts[tris[t][1]] + verts[tris[t][2]]) / 3.0;
    const double offset = n.dot(c);
    AttributeGroup& group = groups[{scene.faceElements()[t], scene.faceMaterials()[t],
                                    scene.faceRoles()[t], roomOf[t]}];
    const CellKey cell = cellOf(n);
    std::size_t found = regions.size();
    for (std::int64_t dx = -1; dx <= 1 && found == regions.size(); ++dx)
      for (std::int64_t dy = -1; dy <= 1 && found == regions.size(); ++dy)
        for (std::int64_t dz = -1; dz <= 1 && found == regions.size(); ++dz) {
          const auto it = group.cells.find({cell.x + dx, cell.y + dy, cell.z + dz});
          if (it == group.cells.end()) continue;
          for (const std::size_t k : it->second) {
            const PlaneCluster& cluster = group.clusters[k];
            if ((cluster.referenceNormal - n).norm() < kNormalTolerance &&
                std::abs(cluster.referenceOffset - offset) < offsetTolerance) {
              found = cluster.region;
              break;
            }
          }
        }
    if (found == regions.size()) {
      group.cells[cell].push_back(group.clusters.size());
      group.clusters.push_back({n, offset, regions.size()});
      SourceRegion region;
      region.region.material = scene.faceMaterials()[t];
      region.region.reflectance = scene.faceReflectance(t);
      region.region.role = scene.faceRoles()[t];
      region.region.room = roomOf[t];
      region.region.element = scene.faceElements()[t];
      regions.push_back(std::move(region));
      weightedNormal.push_back(Vec3::Zero());
      weightedCentroid.push_back(Vec3::Zero());
      regionArea.push_back(0);
    }
    regions[found].faces.push_back(static_cast<std::uint32_t>(t));
    weightedNormal[found] += area * n;
    weightedCentroid[found] += area * c;
    regionArea[found] += area;
  }

  for (std::size_t r = 0; r < regions.size(); ++r) {
    PatchRegion& region = regions[r].region;
    // Faces of one cluster are within 1e-4 rad of each other, so the sum never cancels.
    region.normal = weightedNormal[r].normalized();
    region.offset = region.normal.dot(weightedCentroid[r] / regionArea[r]);
  }
  return regions;
}

Vec3 PatchMesh::centroid(std::size_t patch) const {
  const auto& tri = triangles[patch];
  return (vertices[tri[0]] + vertices[tri[1]] + vertices[tri[2]]) / 3.0;
}

double PatchMesh::area(std::size_t patch) const {
  const auto& tri = triangles[patch];
  return 0.5 *
         (vertices[tri[1]] - vertices[tri[0]]).cross(vertices[tri[2]] - vertices[tri[0]]).norm();
}

}  // namespace luxplan::transport
