// SPDX-License-Identifier: MIT
// Streaming construction of LowRankBlocks while the importance solves run (operator.cpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "luxplan/transport/low_rank_blocks.h"

namespace luxplan::transport {

/// Builds each block's basis one batch of samples at a time, by Gram–Schmidt with column
/// pivoting in the area-weighted inner product ⟨u, v⟩ = Σ_q u_q v_q / A_q over W-vectors (the
/// L² product of the adjoint radiosities W/A over the surfaces): a batch is projected on the
/// basis (twice, for orthogonality in float), then the sample whose residual is largest
/// relative to its norm on the block becomes a new direction while that ratio exceeds the
/// tolerance. Every sample keeps its coefficients from its own batch, so its error on the block
/// is at most tolerance × its norm there, whatever comes later. Thread-safe; the batches of a
/// block are applied in sample order whatever the order they arrive in, so the result does not
/// depend on the scheduling.
class LowRankBuilder {
 public:
  /// `pairs`: the blocks as (sample group, node group); `sqrtArea[row]`: √A (m) of the node at
  /// each row of W; `tolerance` > 0.
  LowRankBuilder(std::vector<std::size_t> sampleStart, std::vector<std::size_t> nodeStart,
                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs, std::vector<float> sqrtArea,
                 double tolerance);
  ~LowRankBuilder();

  /// Block index of (sample group, node group), or −1.
  std::int64_t blockOf(std::size_t sampleGroup, std::size_t nodeGroup) const {
    return m_blockOf[sampleGroup][nodeGroup];
  }
  /// W of the samples [first, first + values.cols()) on the nodes of block b:
  /// values(i, j) = W(row nodeStart[node group] + i, sample first + j).
  void add(std::size_t b, std::size_t first, Eigen::MatrixXf values);
  /// The blocks in the order of `pairs`; the builder is left empty.
  LowRankBlocks finish();

 private:
  struct State;
  void apply(State& state, std::size_t first, Eigen::MatrixXf& values) const;

  std::vector<std::size_t> m_sampleStart, m_nodeStart;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> m_pairs;
  std::vector<std::vector<std::int64_t>> m_blockOf;
  std::vector<float> m_sqrtArea;
  double m_tolerance;
  std::vector<std::unique_ptr<State>> m_states;
};

}  // namespace luxplan::transport
