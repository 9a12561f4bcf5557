// SPDX-License-Identifier: MIT
// Element hierarchy of hierarchical radiosity: binary trees over the patches of each planar
// region, so every node has one plane, an area, a reflectance and a centroid.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "luxplan/transport/patch_mesh.h"

namespace luxplan::transport {

/// A node: a set of patches of one region (a leaf holds exactly one patch).
struct HierarchyNode {
  Vec3 centroid = Vec3::Zero();  ///< area-weighted, m
  double area = 0;               ///< m²
  double reflectance = 0;        ///< area-weighted ρ of its patches
  std::uint32_t region = 0;
  std::int32_t children[2] = {-1, -1};
  std::int32_t parent = -1;
  std::uint32_t firstPatch = 0;  ///< range in Hierarchy::patchOrder()
  std::uint32_t patchCount = 0;
  Eigen::AlignedBox3d bounds;  ///< of its patches' vertices, m

  bool isLeaf() const { return children[0] < 0; }
};

/// Trees over the patches of every region of a patch mesh.
class Hierarchy {
 public:
  /// Builds one tree per region by recursive median splits along the longest axis of the
  /// patch centroids.
  explicit Hierarchy(const PatchMesh& mesh);

  const PatchMesh& mesh() const { return *m_mesh; }
  const std::vector<HierarchyNode>& nodes() const { return m_nodes; }
  const HierarchyNode& node(std::size_t i) const { return m_nodes[i]; }
  /// Root node of each region, indexed by region.
  const std::vector<std::uint32_t>& roots() const { return m_roots; }
  /// Leaf node of each patch, indexed by patch.
  const std::vector<std::uint32_t>& leafOfPatch() const { return m_leafOfPatch; }
  /// Patches ordered so that every node's patches are contiguous.
  const std::vector<std::uint32_t>& patchOrder() const { return m_order; }
  const Vec3& normal(std::size_t node) const {
    return m_mesh->regions[m_nodes[node].region].normal;
  }

  /// `count` points spread over the node's patches in proportion to area (stratified, fixed
  /// pattern, so results are reproducible), m. The counts links and gathers ask for most
  /// (kCachedCounts) are computed once per node of several patches and copied.
  void samplePoints(std::size_t node, int count, std::vector<Vec3>& points) const;
  static constexpr std::array<int, 2> kCachedCounts{8, 16};

  /// Bytes held: nodes, patch order and area sums, cached sample points.
  std::size_t memoryBytes() const;

 private:
  std::uint32_t build(std::uint32_t region, std::uint32_t first, std::uint32_t count,
                      std::int32_t parent);

  const PatchMesh* m_mesh;
  std::vector<HierarchyNode> m_nodes;
  std::vector<std::uint32_t> m_roots;
  std::vector<std::uint32_t> m_leafOfPatch;
  std::vector<std::uint32_t> m_order;
  std::vector<double> m_patchArea;
  std::vector<Vec3> m_patchCentroid;
  std::vector<double> m_cumulativeArea;  // over m_order, one longer
  // Per node of several patches, the points of samplePoints for each of kCachedCounts, one
  // after the other, as single-precision offsets from the node's centroid (exact to 1e-7 of
  // the node's size); m_cacheSlot[node] is the node's place among them, kNoSlot for a leaf.
  std::vector<Eigen::Vector3f> m_cachedOffsets;
  std::vector<std::uint32_t> m_cacheSlot;
  static constexpr std::uint32_t kNoSlot = ~std::uint32_t{0};
  static constexpr int kCachedPerNode = [] {
    int n = 0;
    for (int count : kCachedCounts) n += count;
    return n;
  }();

  void stratifiedPoints(std::size_t node, int count, std::vector<Vec3>& points) const;
};

}  // namespace luxplan::transport
