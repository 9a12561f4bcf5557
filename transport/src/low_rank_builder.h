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
  /// `blocks`: sample group, node group and node rows of each block (ranks and offsets are
  /// found); `sqrtArea[row]`: √A (m) of the node at each row of W; `tolerance` > 0.
  LowRankBuilder(std::vector<std::size_t> sampleStart, std::vector<std::size_t> nodeStart,
                 std::vector<LowRankBlocks::Block> blocks, std::vector<float> sqrtArea,
                 double tolerance);
  ~LowRankBuilder();

  /// Indices of the blocks of (sample group, node group), none when it is not kept at low rank.
  const std::vector<std::uint32_t>& blocksOf(std::size_t sampleGroup, std::size_t nodeGroup) const {
    return m_blocksOf[sampleGroup][nodeGroup];
  }
  const LowRankBlocks::Block& block(std::size_t b) const { return m_blocks[b]; }
  /// W of the samples [first, first + values.cols()) on the nodes of block b:
  /// values(i, j) = W(row rowBegin + i, sample first + j).
  void add(std::size_t b, std::size_t first, Eigen::MatrixXf values);
  /// The blocks in the order given; the builder is left empty.
  LowRankBlocks finish();

 private:
  struct State;
  void apply(State& state, std::size_t first, Eigen::MatrixXf& values) const;

  std::vector<std::size_t> m_sampleStart, m_nodeStart;
  std::vector<LowRankBlocks::Block> m_blocks;
  std::vector<std::vector<std::vector<std::uint32_t>>> m_blocksOf;
  std::vector<float> m_sqrtArea;
  double m_tolerance;
  std::vector<std::unique_ptr<State>> m_states;
};

}  // namespace luxplan::transport
