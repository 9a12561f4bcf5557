// SPDX-License-Identifier: MIT
// Room neighbourhoods and the batched Gauss–Seidel solve on one of them (neighbourhood.h).
#include "neighbourhood.h"

#include <algorithm>
#include <cmath>

#include "luxplan/core/error.h"

namespace luxplan::transport {

NeighbourhoodIndex::NeighbourhoodIndex(const RadiosityModel& model, std::size_t groups)
    : m_model(&model), m_regionsOf(groups) {
  const Hierarchy& h = model.hierarchy();
  const auto& regions = h.mesh().regions;
  m_nodeRegion.resize(h.nodes().size());
  for (std::size_t n = 0; n < m_nodeRegion.size(); ++n) m_nodeRegion[n] = h.node(n).region;
  m_groupOfRegion.resize(regions.size());
  for (std::uint32_t r = 0; r < regions.size(); ++r) {
    const std::size_t g = regions[r].room < 0 ? 0 : static_cast<std::size_t>(regions[r].room) + 1;
    LUXPLAN_CHECK(g < groups);
    m_groupOfRegion[r] = g;
    if (!regions[r].patches.empty()) m_regionsOf[g].push_back(r);
  }
}

Neighbourhood::Neighbourhood(const NeighbourhoodIndex& index, std::vector<char> included)
    : m_index(&index), m_included(std::move(included)) {
  LUXPLAN_CHECK(m_included.size() == index.groups());
  const Hierarchy& h = index.model().hierarchy();
  const auto& regions = h.mesh().regions;
  for (std::size_t g = 0; g < m_included.size(); ++g)
    if (m_included[g])
      m_regions.insert(m_regions.end(), index.regionsOf(g).begin(), index.regionsOf(g).end());
  // Ascending, as the whole-model sweep visits them: a neighbourhood of every room solves
  // exactly as the whole model does.
  std::sort(m_regions.begin(), m_regions.end());
  m_offset.assign(regions.size(), kOutside);
  m_regionBegin.reserve(m_regions.size() + 1);
  std::size_t rows = 0;
  for (std::uint32_t r : m_regions) {
    m_regionBegin.push_back(rows);
    const std::uint32_t root = h.roots()[r];
    // A region's tree over P patches has 2P − 1 nodes, numbered from its root in pre-order.
    const std::size_t count = 2 * regions[r].patches.size() - 1;
    m_offset[r] = static_cast<std::int64_t>(rows) - static_cast<std::int64_t>(root);
    for (std::size_t k = 0; k < count; ++k)
      m_globalOf.push_back(root + static_cast<std::uint32_t>(k));
    rows += count;
  }
  m_regionBegin.push_back(rows);
}

std::size_t Neighbourhood::rooms() const {
  std::size_t n = 0;
  for (std::size_t g = 0; g < m_included.size(); ++g)
    if (m_included[g] && !m_index->regionsOf(g).empty()) ++n;
  return n;
}

Eigen::Map<FloatRows> RowsBuffer::zero(Eigen::Index rows, Eigen::Index cols) {
  const auto n = static_cast<std::size_t>(rows * cols);
  if (m_data.size() < n) m_data.resize(n);
  std::fill_n(m_data.data(), n, 0.0f);
  m_rows = rows;
  m_cols = cols;
  return {m_data.data(), rows, cols};
}

void LocalLinks::build(const Neighbourhood& part) {
  // The same rooms of the same model number their nodes the same.
  if (&part.index() == m_builtIndex && part.included() == m_builtFor) return;
  m_builtIndex = &part.index();
  m_builtFor = part.included();
  const RadiosityModel& model = part.index().model();
  const auto& adjacencyStart = model.adjacencyStart();
  const auto& adjacency = model.adjacency();
  start.resize(part.size() + 1);
  links.clear();
  outside.clear();
  for (std::size_t row = 0; row < part.size(); ++row) {
    start[row] = static_cast<std::uint32_t>(links.size());
    const std::uint32_t n = part.global(row);
    for (std::uint32_t a = adjacencyStart[n]; a < adjacencyStart[n + 1]; ++a)
      if (part.contains(adjacency[a].first))
        links.emplace_back(static_cast<std::uint32_t>(part.local(adjacency[a].first)),
                           adjacency[a].second);
      else
        outside.emplace_back(static_cast<std::uint32_t>(row), a);
  }
  start[part.size()] = static_cast<std::uint32_t>(links.size());
}

NeighbourhoodSolve solveOnNeighbourhood(const Neighbourhood& part,
                                        Eigen::Ref<const FloatRows> direct, Eigen::Ref<FloatRows> B,
                                        NeighbourhoodBuffers& buffers, Progress& progress,
                                        const SweepOptions& options) {
  const RadiosityModel& model = part.index().model();
  const Hierarchy& h = model.hierarchy();
  LUXPLAN_CHECK(model.hasLinks());
  LUXPLAN_CHECK(static_cast<std::size_t>(direct.rows()) == part.size());
  const Eigen::Index m = direct.cols();
  const auto rows = static_cast<Eigen::Index>(part.size());
  buffers.links.build(part);
  const auto& start = buffers.links.start;
  const auto& adj = buffers.links.links;
  const std::size_t regions = part.regions().size();
  LUXPLAN_CHECK(B.rows() == rows && B.cols() == m);  // every row is written before it is read
  // The gathered irradiance of one region at a time (a region's tree is its own rows): a
  // region's worth of rows, not the neighbourhood's.
  std::size_t largestRegion = 0;
  for (std::size_t k = 0; k < regions; ++k)
    largestRegion = std::max(largestRegion, part.regionBegin(k + 1) - part.regionBegin(k));
  Eigen::Map<FloatRows> irradiance =
      buffers.irradiance.zero(static_cast<Eigen::Index>(largestRegion), m);

  // Push region k's gathered irradiance (its rows of `irradiance`, from row 0) down its tree
  // (pre-order forward), set the leaves' radiosity, pull area averages up (pre-order backward).
  auto pushPullRegion = [&](std::size_t k) {
    const std::size_t begin = part.regionBegin(k), end = part.regionBegin(k + 1);
    const auto at = [&](std::size_t row) {
      return irradiance.row(static_cast<Eigen::Index>(row - begin));
    };
    for (std::size_t row = begin; row < end; ++row) {
      const HierarchyNode& node = h.node(part.global(row));
      if (node.parent >= 0) at(row) += at(part.local(static_cast<std::uint32_t>(node.parent)));
    }
    for (std::size_t row = end; row-- > begin;) {
      const HierarchyNode& node = h.node(part.global(row));
      const auto r = static_cast<Eigen::Index>(row);
      if (node.isLeaf()) {
        B.row(r) = static_cast<float>(node.reflectance) * (direct.row(r) + at(row));
      } else {
        const auto c0 = static_cast<std::uint32_t>(node.children[0]),
                   c1 = static_cast<std::uint32_t>(node.children[1]);
        B.row(r) = static_cast<float>(h.node(c0).area / node.area) *
                       B.row(static_cast<Eigen::Index>(part.local(c0))) +
                   static_cast<float>(h.node(c1).area / node.area) *
                       B.row(static_cast<Eigen::Index>(part.local(c1)));
      }
    }
  };
  auto power = [&]() {
    Eigen::VectorXd p = Eigen::VectorXd::Zero(m);
    for (std::size_t k = 0; k < regions; ++k) {
      const auto root = static_cast<Eigen::Index>(part.regionBegin(k));
      p += h.node(part.global(part.regionBegin(k))).area * B.row(root).transpose().cast<double>();
    }
    return p;
  };
  // The irradiance still zero: B from the direct light, unless the sweeps go on from B.
  if (!options.fromB)
    for (std::size_t k = 0; k < regions; ++k) pushPullRegion(k);
  Eigen::VectorXd previous = power();
  const RadiositySettings& s = model.settings();
  const double tolerance = options.tolerance > 0 ? options.tolerance : s.tolerance;
  NeighbourhoodSolve solution;
  FloatRows previousRows;
  constexpr auto kOmega = static_cast<float>(kOverRelaxation);
  for (int it = 1; it <= s.maxIterations; ++it) {
    progress.check();
    // Gauss–Seidel over regions, as solveRadiosity(): gather, push-pull, over-relax.
    for (std::size_t k = 0; k < regions; ++k) {
      const std::size_t begin = part.regionBegin(k), end = part.regionBegin(k + 1);
      const auto count = static_cast<Eigen::Index>(end - begin);
      previousRows = B.middleRows(static_cast<Eigen::Index>(begin), count);
      for (std::size_t row = begin; row < end; ++row) {
        // Plain loops over the m columns: the compiler vectorises them, Eigen's dynamic-size
        // row expressions cost more than the arithmetic here.
        float* out = irradiance.row(static_cast<Eigen::Index>(row - begin)).data();
        std::fill(out, out + m, 0.0f);
        for (std::uint32_t a = start[row]; a < start[row + 1]; ++a) {
          const float w = adj[a].second;
          const float* in = B.row(static_cast<Eigen::Index>(adj[a].first)).data();
          for (Eigen::Index c = 0; c < m; ++c) out[c] += w * in[c];
        }
      }
      pushPullRegion(k);
      auto block = B.middleRows(static_cast<Eigen::Index>(begin), count);
      block = previousRows + kOmega * (block - previousRows);
    }
    const Eigen::VectorXd next = power();
    solution.residual = 0;
    for (Eigen::Index j = 0; j < m; ++j)
      if (next[j] > 0)
        solution.residual = std::max(solution.residual, std::abs(next[j] - previous[j]) / next[j]);
    solution.iterations = it;
    previous = next;
    if (solution.residual < tolerance) {
      solution.converged = true;
      break;
    }
  }
  return solution;
}

double Leaving::mostShare() const {
  double most = 0;
  for (std::size_t j = 0; j < leaving.size(); ++j) {
    const double all = inside[j] + leaving[j];
    if (all > 0) most = std::max(most, leaving[j] / all);
  }
  return most;
}

Leaving measureLeaving(const Neighbourhood& part, const LocalLinks& links,
                       Eigen::Ref<const FloatRows> B, const std::vector<char>& watched) {
  const NeighbourhoodIndex& index = part.index();
  const Hierarchy& h = index.model().hierarchy();
  const auto& adj = index.model().adjacency();
  const auto m = static_cast<std::size_t>(B.cols());
  const std::size_t groups = index.groups();
  Leaving out;
  out.leaving.assign(m, 0.0);
  out.inside.assign(m, 0.0);
  out.byGroup.assign(groups, 0.0);
  // Σ A |B| per group and column over the leaves (each patch once).
  std::vector<double> own(groups * m, 0.0), leaked(groups * m, 0.0);
  for (std::size_t row = 0; row < part.size(); ++row) {
    const std::uint32_t n = part.global(row);
    const HierarchyNode& node = h.node(n);
    if (!node.isLeaf()) continue;
    const std::size_t g = index.groupOfNode(n);
    for (std::size_t j = 0; j < m; ++j) {
      const double w =
          node.area * std::abs(B(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(j)));
      out.inside[j] += w;
      own[g * m + j] += w;
    }
  }
  auto denominator = [&](std::size_t g, std::size_t j) {
    return std::max(own[g * m + j], kLeavingFloor * out.inside[j]);
  };
  // Only the links that leave, in the order of rows and adjacency as the model holds them.
  LUXPLAN_CHECK(links.start.size() == part.size() + 1);
  for (const auto& [row, a] : links.outside) {
    const std::uint32_t n = part.global(row);
    const std::size_t g = index.groupOfNode(n);
    const double area = h.node(n).area;
    const std::uint32_t other = adj[a].first;
    const double weight = area * adj[a].second * h.node(other).reflectance;
    double share = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const double w =
          weight * std::abs(B(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(j)));
      out.leaving[j] += w;
      leaked[g * m + j] += w;
      if (watched[g] && denominator(g, j) > 0) share += w / denominator(g, j);
    }
    out.byGroup[index.groupOfNode(other)] += share;
  }
  for (std::size_t g = 0; g < groups; ++g)
    if (watched[g])
      for (std::size_t j = 0; j < m; ++j)
        if (denominator(g, j) > 0)
          out.mostWatchedShare =
              std::max(out.mostWatchedShare, leaked[g * m + j] / denominator(g, j));
  return out;
}

}  // namespace luxplan::transport
