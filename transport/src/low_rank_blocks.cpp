// SPDX-License-Identifier: MIT
// Storage of the low-rank importance blocks (see low_rank_blocks.h).
#include "luxplan/transport/low_rank_blocks.h"

#include <algorithm>
#include <string>

#include "luxplan/core/error.h"

namespace luxplan::transport {

LowRankBlocks LowRankBlocks::fromParts(std::vector<std::size_t> sampleStart, std::vector<std::size_t> nodeStart,
                                       std::vector<Block> blocks, std::vector<float> basis,
                                       std::vector<float> coefficients) {
  auto fail = [](const std::string& what) { throw Error("transport operator", "low-rank importance: " + what); };
  if (sampleStart.size() != nodeStart.size() || sampleStart.empty()) fail("sample and node groups differ");
  for (std::size_t g = 0; g + 1 < sampleStart.size(); ++g)
    if (sampleStart[g + 1] < sampleStart[g] || nodeStart[g + 1] < nodeStart[g]) fail("group starts decrease");
  const std::size_t groups = sampleStart.size() - 1;
  LowRankBlocks m;
  m.m_ofNodeGroup.resize(groups);
  std::vector<std::vector<char>> seen(groups, std::vector<char>(groups, 0));
  std::uint64_t basisSize = 0, coefficientSize = 0, rankSum = 0;
  for (Block& b : blocks) {
    if (b.sampleGroup >= groups || b.nodeGroup >= groups) fail("block outside the groups");
    if (b.sampleGroup == b.nodeGroup) fail("a block within one room");
    if (seen[b.sampleGroup][b.nodeGroup]) fail("a block given twice");
    seen[b.sampleGroup][b.nodeGroup] = 1;
    const std::uint64_t nodes = nodeStart[b.nodeGroup + 1] - nodeStart[b.nodeGroup];
    const std::uint64_t samples = sampleStart[b.sampleGroup + 1] - sampleStart[b.sampleGroup];
    // Each direction comes from one sample's residual: the rank is at most the block's size.
    if (b.rank > std::min(nodes, samples)) fail("rank " + std::to_string(b.rank) + " above the block's size");
    b.basisOffset = basisSize;
    b.coefficientOffset = coefficientSize;
    b.rankOffset = rankSum;
    basisSize += nodes * b.rank;
    coefficientSize += samples * b.rank;
    rankSum += b.rank;
    m.m_ofNodeGroup[b.nodeGroup].push_back(static_cast<std::uint32_t>(&b - blocks.data()));
  }
  if (basis.size() != basisSize || coefficients.size() != coefficientSize)
    fail("stored values do not match the ranks");
  m.m_sampleStart = std::move(sampleStart);
  m.m_nodeStart = std::move(nodeStart);
  m.m_blocks = std::move(blocks);
  m.m_basis = std::move(basis);
  m.m_coefficients = std::move(coefficients);
  m.m_totalRank = rankSum;
  return m;
}

std::size_t LowRankBlocks::maxRank() const {
  std::size_t most = 0;
  for (const Block& b : m_blocks) most = std::max<std::size_t>(most, b.rank);
  return most;
}

double LowRankBlocks::value(std::size_t b, std::size_t nodeRow, std::size_t s) const {
  const float* u = basisRow(b, nodeRow);
  const float* c = coefficients(b, s);
  double sum = 0;
  for (std::size_t k = 0; k < m_blocks[b].rank; ++k) sum += static_cast<double>(u[k]) * c[k];
  return sum;
}

}  // namespace luxplan::transport
