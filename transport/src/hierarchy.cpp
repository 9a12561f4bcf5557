// SPDX-License-Identifier: MIT
#include "luxplan/transport/hierarchy.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "luxplan/core/error.h"

namespace luxplan::transport {

Hierarchy::Hierarchy(const PatchMesh& mesh) : m_mesh(&mesh) {
  const std::size_t patches = mesh.patchCount();
  m_patchArea.resize(patches);
  m_patchCentroid.resize(patches);
  for (std::size_t p = 0; p < patches; ++p) {
    m_patchArea[p] = mesh.area(p);
    m_patchCentroid[p] = mesh.centroid(p);
  }
  m_leafOfPatch.assign(patches, 0);
  m_nodes.reserve(2 * patches);
  for (std::uint32_t r = 0; r < mesh.regions.size(); ++r) {
    const auto& regionPatches = mesh.regions[r].patches;
    const auto first = static_cast<std::uint32_t>(m_order.size());
    m_order.insert(m_order.end(), regionPatches.begin(), regionPatches.end());
    m_roots.push_back(regionPatches.empty()
                          ? 0
                          : build(r, first, static_cast<std::uint32_t>(regionPatches.size()), -1));
  }
  // Prefix sums of patch area in tree order, for stratified sampling.
  m_cumulativeArea.assign(m_order.size() + 1, 0.0);
  for (std::size_t k = 0; k < m_order.size(); ++k)
    m_cumulativeArea[k + 1] = m_cumulativeArea[k] + m_patchArea[m_order[k]];
  // Sample points at the cached counts: link building asks for them a few million times (the
  // apartment: 15 % of its time went to the search and the triangle lookups). Only for nodes
  // of several patches: a leaf's points are three vertices and the pattern, as cheap to make as
  // to copy, and leaves are half the nodes (the 99-room building's cache 358 → 179 MB).
  m_cacheSlot.assign(m_nodes.size(), kNoSlot);
  std::uint32_t slots = 0;
  for (std::size_t n = 0; n < m_nodes.size(); ++n)
    if (!m_nodes[n].isLeaf()) m_cacheSlot[n] = slots++;
  m_cachedOffsets.reserve(std::size_t{slots} * kCachedPerNode);
  std::vector<Vec3> points;
  for (std::size_t n = 0; n < m_nodes.size(); ++n) {
    if (m_cacheSlot[n] == kNoSlot) continue;
    for (int count : kCachedCounts) {
      stratifiedPoints(n, count, points);
      for (const Vec3& p : points)
        m_cachedOffsets.push_back((p - m_nodes[n].centroid).cast<float>());
    }
  }
}

std::size_t Hierarchy::memoryBytes() const {
  return m_nodes.size() * sizeof(HierarchyNode) +
         (m_order.size() + m_leafOfPatch.size() + m_roots.size()) * 4 +
         (m_patchArea.size() + m_cumulativeArea.size()) * sizeof(double) +
         m_patchCentroid.size() * sizeof(Vec3) + m_cachedOffsets.size() * sizeof(Eigen::Vector3f) +
         m_cacheSlot.size() * sizeof(std::uint32_t);
}

std::uint32_t Hierarchy::build(std::uint32_t region, std::uint32_t first, std::uint32_t count,
                               std::int32_t parent) {
  const auto index = static_cast<std::uint32_t>(m_nodes.size());
  m_nodes.emplace_back();
  {
    HierarchyNode& n = m_nodes.back();
    n.region = region;
    n.parent = parent;
    n.firstPatch = first;
    n.patchCount = count;
    double rho = 0;
    Eigen::AlignedBox3d centroids;
    for (std::uint32_t k = first; k < first + count; ++k) {
      const std::uint32_t p = m_order[k];
      n.area += m_patchArea[p];
      n.centroid += m_patchArea[p] * m_patchCentroid[p];
      rho += m_patchArea[p] * m_mesh->reflectance(p);
      for (auto v : m_mesh->triangles[p]) n.bounds.extend(m_mesh->vertices[v]);
    }
    LUXPLAN_CHECK(n.area > 0);
    n.centroid /= n.area;
    n.reflectance = rho / n.area;
  }
  if (count == 1) {
    m_leafOfPatch[m_order[first]] = index;
    return index;
  }
  // Median split along the longest extent of the patch centroids.
  Eigen::AlignedBox3d centroids;
  for (std::uint32_t k = first; k < first + count; ++k)
    centroids.extend(m_patchCentroid[m_order[k]]);
  Eigen::Index axis = 0;
  centroids.sizes().maxCoeff(&axis);
  const std::uint32_t half = count / 2;
  std::nth_element(m_order.begin() + first, m_order.begin() + first + half,
                   m_order.begin() + first + count, [&](std::uint32_t a, std::uint32_t b) {
                     return m_patchCentroid[a][axis] < m_patchCentroid[b][axis];
                   });
  const std::uint32_t left = build(region, first, half, static_cast<std::int32_t>(index));
  const std::uint32_t right =
      build(region, first + half, count - half, static_cast<std::int32_t>(index));
  m_nodes[index].children[0] = static_cast<std::int32_t>(left);
  m_nodes[index].children[1] = static_cast<std::int32_t>(right);
  return index;
}

void Hierarchy::samplePoints(std::size_t node, int count, std::vector<Vec3>& points) const {
  const bool cachedCount =
      std::find(kCachedCounts.begin(), kCachedCounts.end(), count) != kCachedCounts.end();
  const Vec3& centroid = m_nodes[node].centroid;
  if (cachedCount && m_cacheSlot[node] == kNoSlot) {
    // A leaf: its points made afresh, rounded as the cache rounds them (the same points, to
    // the bit, as when leaves were cached).
    stratifiedPoints(node, count, points);
    for (Vec3& p : points) p = centroid + (p - centroid).cast<float>().cast<double>();
    return;
  }
  std::size_t offset = std::size_t{m_cacheSlot[node]} * kCachedPerNode;
  for (int cached : kCachedCounts) {
    if (count == cached) {
      points.resize(static_cast<std::size_t>(cached));
      for (std::size_t k = 0; k < points.size(); ++k)
        points[k] = centroid + m_cachedOffsets[offset + k].cast<double>();
      return;
    }
    offset += static_cast<std::size_t>(cached);
  }
  stratifiedPoints(node, count, points);
}

void Hierarchy::stratifiedPoints(std::size_t node, int count, std::vector<Vec3>& points) const {
  points.clear();
  const HierarchyNode& n = m_nodes[node];
  // Stratify the node's area: sample s takes the patch covering cumulative area (s + 0.5)/count
  // (binary search in the prefix sums) and a point inside it from the R2 low-discrepancy
  // sequence, folded into the triangle.
  static const auto kPattern = [] {
    constexpr double kPlastic = 1.32471795724474602596;
    std::array<std::array<double, 2>, 256> pattern{};
    for (std::size_t s = 0; s < pattern.size(); ++s) {
      double u = std::fmod(0.5 + (s + 1) / kPlastic, 1.0),
             v = std::fmod(0.5 + (s + 1) / (kPlastic * kPlastic), 1.0);
      if (u + v > 1) {
        u = 1 - u;
        v = 1 - v;
      }
      pattern[s] = {u, v};
    }
    return pattern;
  }();
  auto uvOf = [&](int s) -> std::array<double, 2> {
    if (count <= 1) return {1.0 / 3.0, 1.0 / 3.0};
    return kPattern[static_cast<std::size_t>(s) % kPattern.size()];
  };
  points.reserve(static_cast<std::size_t>(count));
  if (n.patchCount == 1) {  // a leaf: every sample on its one triangle
    const auto& tri = m_mesh->triangles[m_order[n.firstPatch]];
    const Vec3& p0 = m_mesh->vertices[tri[0]];
    const Vec3 e1 = m_mesh->vertices[tri[1]] - p0, e2 = m_mesh->vertices[tri[2]] - p0;
    for (int s = 0; s < count; ++s) {
      const auto [u, v] = uvOf(s);
      points.push_back(p0 + u * e1 + v * e2);
    }
    return;
  }
  const double base = m_cumulativeArea[n.firstPatch];
  auto first = m_cumulativeArea.begin() + n.firstPatch + 1;
  const auto last = m_cumulativeArea.begin() + n.firstPatch + n.patchCount + 1;
  const double step = n.area / count;
  for (int s = 0; s < count; ++s) {
    const double target = base + (s + 0.5) * step;
    // Targets increase, so each search starts where the last one ended.
    first = std::upper_bound(first, last, target);
    const auto k = static_cast<std::size_t>(std::min<std::ptrdiff_t>(
        first - m_cumulativeArea.begin() - 1, n.firstPatch + n.patchCount - 1));
    const auto& tri = m_mesh->triangles[m_order[k]];
    const auto [u, v] = uvOf(s);
    const Vec3& p0 = m_mesh->vertices[tri[0]];
    points.push_back(p0 + u * (m_mesh->vertices[tri[1]] - p0) +
                     v * (m_mesh->vertices[tri[2]] - p0));
  }
}

}  // namespace luxplan::transport
