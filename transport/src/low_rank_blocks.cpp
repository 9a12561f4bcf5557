// SPDX-License-Identifier: MIT
// Storage of the low-rank importance blocks (see low_rank_blocks.h).
#include "luxplan/transport/low_rank_blocks.h"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include "luxplan/core/error.h"

namespace luxplan::transport {

LowRankBlocks LowRankBlocks::fromParts(std::vector<std::size_t> sampleStart,
                                       std::vector<std::size_t> nodeStart,
                                       std::vector<Block> blocks, std::vector<float> basis,
                                       std::vector<float> coefficients) {
  auto fail = [](const std::string& what) {
    throw Error("transport operator", "low-rank importance: " + what);
  };
  if (sampleStart.size() != nodeStart.size() || sampleStart.empty())
    fail("sample and node groups differ");
  for (std::size_t g = 0; g + 1 < sampleStart.size(); ++g)
    if (sampleStart[g + 1] < sampleStart[g] || nodeStart[g + 1] < nodeStart[g])
      fail("group starts decrease");
  const std::size_t groups = sampleStart.size() - 1;
  LowRankBlocks m;
  // The blocks of each pair of groups, by first row: they must cover the node group once.
  std::map<std::pair<std::uint32_t, std::uint32_t>,
           std::vector<std::pair<std::uint64_t, std::uint64_t>>>
      ranges;
  for (const Block& b : blocks) {
    if (b.sampleGroup >= groups || b.nodeGroup >= groups) fail("block outside the groups");
    ranges[{b.sampleGroup, b.nodeGroup}].emplace_back(b.rowBegin, b.rowCount);
  }
  for (auto& [pair, rows] : ranges) {
    std::sort(rows.begin(), rows.end());
    std::uint64_t next = nodeStart[pair.second];
    for (const auto& [begin, count] : rows) {
      if (begin != next || count == 0)
        fail("blocks do not cover the nodes of a pair of rooms once");
      next = begin + count;
    }
    if (next != nodeStart[pair.second + 1])
      fail("blocks do not cover the nodes of a pair of rooms once");
  }
  std::uint64_t basisSize = 0, coefficientSize = 0, rankSum = 0;
  for (Block& b : blocks) {
    const std::uint64_t nodes = b.rowCount;
    const std::uint64_t samples = sampleStart[b.sampleGroup + 1] - sampleStart[b.sampleGroup];
    // Each direction comes from one sample's residual: the rank is at most the block's size.
    if (b.rank > std::min(nodes, samples))
      fail("rank " + std::to_string(b.rank) + " above the block's size");
    b.basisOffset = basisSize;
    b.coefficientOffset = coefficientSize;
    b.rankOffset = rankSum;
    basisSize += nodes * b.rank;
    coefficientSize += samples * b.rank;
    rankSum += b.rank;
  }
  if (basis.size() != basisSize || coefficients.size() != coefficientSize)
    fail("stored values do not match the ranks");
  // Spans between all block boundaries, each with the blocks that cover it.
  for (const Block& b : blocks) {
    m.m_spanBegin.push_back(b.rowBegin);
    m.m_spanBegin.push_back(b.rowBegin + b.rowCount);
  }
  std::sort(m.m_spanBegin.begin(), m.m_spanBegin.end());
  m.m_spanBegin.erase(std::unique(m.m_spanBegin.begin(), m.m_spanBegin.end()), m.m_spanBegin.end());
  m.m_spanBlocks.resize(m.m_spanBegin.size());
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const Block& b = blocks[k];
    auto span = std::lower_bound(m.m_spanBegin.begin(), m.m_spanBegin.end(), b.rowBegin);
    for (; span != m.m_spanBegin.end() && *span < b.rowBegin + b.rowCount; ++span)
      m.m_spanBlocks[static_cast<std::size_t>(span - m.m_spanBegin.begin())].push_back(
          static_cast<std::uint32_t>(k));
  }
  m.m_sampleStart = std::move(sampleStart);
  m.m_nodeStart = std::move(nodeStart);
  m.m_blocks = std::move(blocks);
  m.m_basis = std::move(basis);
  m.m_coefficients = std::move(coefficients);
  m.m_totalRank = rankSum;
  return m;
}

const std::vector<std::uint32_t>& LowRankBlocks::blocksOfRow(std::size_t row) const {
  static const std::vector<std::uint32_t> kNone;
  auto span = std::upper_bound(m_spanBegin.begin(), m_spanBegin.end(), row);
  if (span == m_spanBegin.begin()) return kNone;
  return m_spanBlocks[static_cast<std::size_t>(span - m_spanBegin.begin()) - 1];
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
