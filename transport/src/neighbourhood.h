// SPDX-License-Identifier: MIT
// Room neighbourhoods of a radiosity model and the multi-right-hand-side solve on one of them:
// the importance of a batch of samples is solved on the rooms it can reach, not on the whole
// building (docs/operator.md, "Room-local importance").
#pragma once

#include <Eigen/Core>
#include <climits>
#include <cstdint>
#include <span>
#include <vector>

#include "luxplan/core/progress.h"
#include "luxplan/transport/radiosity.h"

namespace luxplan::transport {

using FloatRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// What every neighbourhood of one model shares: the room group of each region (room + 1, 0
/// for regions of no room) and the regions of each group.
class NeighbourhoodIndex {
 public:
  NeighbourhoodIndex(const RadiosityModel& model, std::size_t groups);

  const RadiosityModel& model() const { return *m_model; }
  std::size_t groups() const { return m_regionsOf.size(); }
  std::size_t groupOfRegion(std::uint32_t region) const { return m_groupOfRegion[region]; }
  std::size_t groupOfNode(std::uint32_t node) const { return m_groupOfRegion[m_nodeRegion[node]]; }
  std::uint32_t regionOfNode(std::uint32_t node) const { return m_nodeRegion[node]; }
  /// Regions of a group that hold patches, ascending.
  const std::vector<std::uint32_t>& regionsOf(std::size_t group) const {
    return m_regionsOf[group];
  }

 private:
  const RadiosityModel* m_model;
  std::vector<std::uint32_t> m_nodeRegion;
  std::vector<std::size_t> m_groupOfRegion;
  std::vector<std::vector<std::uint32_t>> m_regionsOf;
};

/// The regions of a set of room groups, with their nodes numbered locally (region by region,
/// each region's nodes in the hierarchy's own pre-order). Links to nodes outside are cut:
/// what would cross them leaves the neighbourhood.
class Neighbourhood {
 public:
  /// `included[g]` says whether group g belongs to it.
  Neighbourhood(const NeighbourhoodIndex& index, std::vector<char> included);

  const std::vector<char>& included() const { return m_included; }
  std::size_t rooms() const;  ///< included groups that hold regions
  std::size_t size() const { return m_globalOf.size(); }
  const std::vector<std::uint32_t>& regions() const { return m_regions; }
  /// Local rows of region k of regions(): [regionBegin(k), regionBegin(k + 1)).
  std::size_t regionBegin(std::size_t k) const { return m_regionBegin[k]; }
  bool contains(std::uint32_t node) const {
    return m_offset[m_index->regionOfNode(node)] != kOutside;
  }
  /// Local row of a node it contains.
  std::size_t local(std::uint32_t node) const {
    return static_cast<std::size_t>(m_offset[m_index->regionOfNode(node)] +
                                    static_cast<std::int64_t>(node));
  }
  std::uint32_t global(std::size_t row) const { return m_globalOf[row]; }
  const NeighbourhoodIndex& index() const { return *m_index; }

 private:
  const NeighbourhoodIndex* m_index;
  std::vector<char> m_included;
  std::vector<std::uint32_t> m_regions;
  std::vector<std::size_t> m_regionBegin;
  static constexpr std::int64_t kOutside = INT64_MIN;
  std::vector<std::int64_t>
      m_offset;  // per region: local row − global node id, kOutside when outside
  std::vector<std::uint32_t> m_globalOf;
};

/// Storage for rows × m matrices that one thread's solves reuse, batch after batch. A
/// neighbourhood of half a storey is tens of MB a matrix: allocated afresh per batch, they came
/// from mmap, and faulting their pages in was a ninth of the 33-room building's operator time,
/// spent in the kernel.
class RowsBuffer {
 public:
  /// A rows × cols matrix of zeros over the buffer, valid until the next call.
  Eigen::Map<FloatRows> zero(Eigen::Index rows, Eigen::Index cols);
  /// The matrix of the last zero() call, as it now is.
  Eigen::Map<const FloatRows> matrix() const { return {m_data.data(), m_rows, m_cols}; }

 private:
  std::vector<float> m_data;
  Eigen::Index m_rows = 0, m_cols = 0;
};

/// The links of a neighbourhood between the nodes it holds, by local row (compressed rows):
/// what a sweep walks, without the region lookup and the test per link of the whole model's
/// adjacency.
struct LocalLinks {
  std::vector<std::uint32_t> start;                    ///< per local row, then the end
  std::vector<std::pair<std::uint32_t, float>> links;  ///< (local row, form factor)
  /// The links from a node inside to a node outside, (local row, index into the model's
  /// adjacency), by row: what measureLeaving() walks.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> outside;
  /// Builds them for `part`; kept as they are when they were built for the same rooms (a
  /// room's later batches mostly solve on the neighbourhood its first batch grew to).
  void build(const Neighbourhood& part);

 private:
  const NeighbourhoodIndex* m_builtIndex = nullptr;  // the index and Neighbourhood::included()
  std::vector<char> m_builtFor;                      // of the last build
};

/// The buffers of one thread's neighbourhood solves.
struct NeighbourhoodBuffers {
  RowsBuffer direct, radiosity, irradiance;
  LocalLinks links;
};

/// A solve's outcome on a neighbourhood.
struct NeighbourhoodSolve {
  int iterations = 0;
  double residual = 0;  ///< largest last relative change of a column's power
  bool converged = false;
};

/// Solves B = R (e + S K P B) on the neighbourhood for the m columns of `direct` (local rows ×
/// m; only the leaves' rows are read: their direct irradiance, lx) with the Gauss–Seidel sweeps
/// of solveRadiosity(), over-relaxed, in single precision, from the direct light alone; links
/// to nodes outside contribute nothing. `B` (local rows × m) receives the radiosity, lm/m².
/// Converged when every column's power changes by less than the model's tolerance.
/// `buffers.irradiance` holds one region's gathered irradiance at a time.
///
/// `options.tolerance` > 0 stops at that relative change instead of the model's;
/// `options.fromB` sweeps on from the radiosity `B` holds (a solve on the same neighbourhood
/// stopped earlier) instead of starting from the direct light.
struct SweepOptions {
  double tolerance = 0;
  bool fromB = false;
};
NeighbourhoodSolve solveOnNeighbourhood(const Neighbourhood& part,
                                        Eigen::Ref<const FloatRows> direct, Eigen::Ref<FloatRows> B,
                                        NeighbourhoodBuffers& buffers, Progress& progress,
                                        const SweepOptions& options = {});

/// What leaves a neighbourhood in one bounce from a solution B on it, in the measure of W = A B
/// (what the nodes outside would receive and reflect): over links (q inside, o outside),
/// A_q F_qo ρ_o |B_qj| for column j.
struct Leaving {
  std::vector<double> leaving,
      inside;  ///< per column: all that leaves; Σ A |B| over the leaves inside
  /// Per column and watched group g (`watched`, see measureLeaving()), the largest of
  /// (what leaves from g's nodes) / max(g's own Σ A |B|, kLeavingFloor × the column's inside).
  double mostWatchedShare = 0;
  /// Per outside group: the sum over columns and watched groups of its part of those shares.
  std::vector<double> byGroup;
  /// Largest share leaving / (inside + leaving) of a column.
  double mostShare() const;
};
/// Below this share of a column's importance, a watched group's own importance is counted as
/// this share (what leaves a group the samples barely see matters as little as the group).
inline constexpr double kLeavingFloor = 1e-3;
/// `watched[g]`: the groups whose leaks count in mostWatchedShare and byGroup (those whose
/// importance is stored: an error there is an error of the operator).
/// `links` are the neighbourhood's (LocalLinks::build(part)).
Leaving measureLeaving(const Neighbourhood& part, const LocalLinks& links,
                       Eigen::Ref<const FloatRows> B, const std::vector<char>& watched);

}  // namespace luxplan::transport
