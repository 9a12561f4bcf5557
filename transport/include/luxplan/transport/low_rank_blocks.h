// SPDX-License-Identifier: MIT
// Low-rank blocks of the importance W (docs/operator.md, "Storage"): importance that crosses
// from one room into another passes through the openings between them, and importance between
// far-apart parts of one long room is smooth, so a block W(a cluster of nodes of room B, samples
// of room A) is numerically of low rank and is kept as V C: a node basis V (cluster × rank) and
// every sample's coefficients (rank per sample).
#pragma once

#include <cstdint>
#include <vector>

namespace luxplan::transport {

/// Blocks of W (dimensionless: E_indirect(s) = Σ_q W(q, s) L(q), L in lx), each
/// W(q, s) ≈ Σ_k basis(q, k) coefficient(s, k) over a range of node rows (a cluster of nodes
/// of its node group) and the samples s of its sample group. Groups as in BlockMatrix
/// (room + 1, 0 for none); the blocks of a pair of groups cover the node group's rows once.
class LowRankBlocks {
 public:
  struct Block {
    std::uint32_t sampleGroup = 0, nodeGroup = 0;
    std::uint64_t rowBegin = 0, rowCount = 0;  ///< node rows [rowBegin, rowBegin + rowCount)
    std::uint64_t rank = 0;
    std::uint64_t basisOffset = 0;        ///< into basis(): node-major, `rank` floats per node
    std::uint64_t coefficientOffset = 0;  ///< into coefficients(): `rank` floats per sample
    std::uint64_t rankOffset = 0;         ///< Σ of the ranks of the blocks before it
  };

  LowRankBlocks() = default;
  /// `sampleStart`/`nodeStart`: group g owns samples [sampleStart[g], sampleStart[g+1]) and
  /// rows of nodes [nodeStart[g], nodeStart[g+1]). `blocks` needs only groups, rows and ranks
  /// (the offsets are computed, in the order given); `basis` and `coefficients` must match their
  /// sizes. Throws luxplan::Error when the parts do not fit together (a corrupt cache).
  static LowRankBlocks fromParts(std::vector<std::size_t> sampleStart,
                                 std::vector<std::size_t> nodeStart, std::vector<Block> blocks,
                                 std::vector<float> basis, std::vector<float> coefficients);

  const std::vector<Block>& blocks() const { return m_blocks; }
  /// Indices of the blocks that hold node row `row` (one per sample group at most).
  const std::vector<std::uint32_t>& blocksOfRow(std::size_t row) const;
  bool empty() const { return m_blocks.empty(); }
  std::size_t groups() const { return m_sampleStart.empty() ? 0 : m_sampleStart.size() - 1; }
  const std::vector<std::size_t>& sampleStart() const { return m_sampleStart; }
  const std::vector<std::size_t>& nodeStart() const { return m_nodeStart; }
  /// Σ of all ranks (the length of the per-block scratch of a product).
  std::size_t totalRank() const { return m_totalRank; }
  std::size_t maxRank() const;
  /// Stored floats: bases and coefficients.
  std::size_t storedEntries() const { return m_basis.size() + m_coefficients.size(); }
  /// The `rank` basis values of node row `nodeRow` (in the block's rows) of block b.
  const float* basisRow(std::size_t b, std::size_t nodeRow) const {
    const Block& k = m_blocks[b];
    return m_basis.data() + k.basisOffset + (nodeRow - k.rowBegin) * k.rank;
  }
  /// The `rank` coefficients of sample s (in its group) in block b.
  const float* coefficients(std::size_t b, std::size_t s) const {
    const Block& k = m_blocks[b];
    return m_coefficients.data() + k.coefficientOffset +
           (s - m_sampleStart[k.sampleGroup]) * k.rank;
  }
  /// W(node row, s) of block b.
  double value(std::size_t b, std::size_t nodeRow, std::size_t s) const;

  /// Raw storage for the cache file.
  const std::vector<float>& basis() const { return m_basis; }
  const std::vector<float>& coefficients() const { return m_coefficients; }
  /// The same, writable: for setting them aside (TransportOperator::setImportanceAside).
  std::vector<float>& basisStorage() { return m_basis; }
  std::vector<float>& coefficientStorage() { return m_coefficients; }

 private:
  std::vector<std::size_t> m_sampleStart, m_nodeStart;
  std::vector<Block> m_blocks;
  // Row ranges on which the same blocks hold: [m_spanBegin[i], m_spanBegin[i + 1]).
  std::vector<std::size_t> m_spanBegin;
  std::vector<std::vector<std::uint32_t>> m_spanBlocks;
  std::vector<float> m_basis, m_coefficients;
  std::size_t m_totalRank = 0;
};

}  // namespace luxplan::transport
