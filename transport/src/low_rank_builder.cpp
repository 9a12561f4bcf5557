// SPDX-License-Identifier: MIT
// Streaming Gram–Schmidt of the importance blocks (see low_rank_builder.h).
#include "low_rank_builder.h"

#include <algorithm>
#include <cmath>

#include "luxplan/core/error.h"
#include "luxplan/core/memory.h"

namespace luxplan::transport {

struct LowRankBuilder::State {
  std::mutex mutex;
  bool busy = false;
  std::size_t next = 0;                            // first sample of the batch to apply next
  std::map<std::size_t, Eigen::MatrixXf> pending;  // batches that came early, by first sample
  std::uint32_t sampleGroup = 0, nodeGroup = 0;
  std::size_t rowBegin = 0, nodes = 0, rank = 0;
  std::vector<float> basis;  // orthonormal columns of W/√A, column-major
  std::vector<std::vector<float>>
      coefficients;  // per sample of the group, as many as the rank after its batch
};

LowRankBuilder::LowRankBuilder(std::vector<std::size_t> sampleStart,
                               std::vector<std::size_t> nodeStart,
                               std::vector<LowRankBlocks::Block> blocks,
                               std::vector<float> sqrtArea, double tolerance)
    : m_sampleStart(std::move(sampleStart)),
      m_nodeStart(std::move(nodeStart)),
      m_blocks(std::move(blocks)),
      m_sqrtArea(std::move(sqrtArea)),
      m_tolerance(tolerance) {
  LUXPLAN_CHECK(tolerance > 0 && m_sampleStart.size() == m_nodeStart.size() &&
                !m_sampleStart.empty());
  const std::size_t groups = m_sampleStart.size() - 1;
  m_blocksOf.assign(groups, std::vector<std::vector<std::uint32_t>>(groups));
  for (const LowRankBlocks::Block& b : m_blocks) {
    const std::uint32_t gs = b.sampleGroup, gq = b.nodeGroup;
    LUXPLAN_CHECK(gs < groups && gq < groups && b.rowBegin >= m_nodeStart[gq] &&
                  b.rowBegin + b.rowCount <= m_nodeStart[gq + 1]);
    m_blocksOf[gs][gq].push_back(static_cast<std::uint32_t>(m_states.size()));
    auto state = std::make_unique<State>();
    state->sampleGroup = gs;
    state->nodeGroup = gq;
    state->rowBegin = b.rowBegin;
    state->next = m_sampleStart[gs];
    state->nodes = b.rowCount;
    state->coefficients.resize(m_sampleStart[gs + 1] - m_sampleStart[gs]);
    m_states.push_back(std::move(state));
  }
}

LowRankBuilder::~LowRankBuilder() = default;

void LowRankBuilder::add(std::size_t b, std::size_t first, Eigen::MatrixXf values) {
  State& state = *m_states[b];
  std::unique_lock lock(state.mutex);
  state.pending.emplace(first, std::move(values));
  if (state.busy) return;  // the thread applying this block's batches takes it in turn
  state.busy = true;
  for (auto it = state.pending.find(state.next); it != state.pending.end();
       it = state.pending.find(state.next)) {
    Eigen::MatrixXf batch = std::move(it->second);
    state.pending.erase(it);
    lock.unlock();
    apply(state, state.next, batch);
    lock.lock();
    state.next += static_cast<std::size_t>(batch.cols());
  }
  state.busy = false;
}

void LowRankBuilder::apply(State& state, std::size_t first, Eigen::MatrixXf& y) const {
  const auto n = static_cast<Eigen::Index>(state.nodes);
  const Eigen::Index m = y.cols();
  LUXPLAN_CHECK(y.rows() == n);
  // Into the orthonormal frame of the area-weighted product: y = W / √A.
  const float* sqrtArea = m_sqrtArea.data() + state.rowBegin;
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < n; ++i) y(i, j) /= sqrtArea[i];
  std::vector<double> norm(static_cast<std::size_t>(m));
  for (Eigen::Index j = 0; j < m; ++j)
    norm[static_cast<std::size_t>(j)] = y.col(j).cast<double>().norm();

  // Projection on the basis so far. A sample whose residual is then still above the tolerance
  // is projected a second time, since classical Gram–Schmidt loses orthogonality in float
  // once ("twice is enough"); the others are represented already and keep their coefficients.
  Eigen::MatrixXf c = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(state.rank), m);
  if (state.rank > 0) {
    const Eigen::Map<const Eigen::MatrixXf> u(state.basis.data(), n,
                                              static_cast<Eigen::Index>(state.rank));
    c = u.transpose() * y;
    y.noalias() -= u * c;
    std::vector<Eigen::Index> again;
    for (Eigen::Index j = 0; j < m; ++j)
      if (y.col(j).cast<double>().norm() > m_tolerance * norm[static_cast<std::size_t>(j)])
        again.push_back(j);
    if (!again.empty()) {
      Eigen::MatrixXf z(n, static_cast<Eigen::Index>(again.size()));
      for (std::size_t k = 0; k < again.size(); ++k)
        z.col(static_cast<Eigen::Index>(k)) = y.col(again[k]);
      const Eigen::MatrixXf d = u.transpose() * z;
      z.noalias() -= u * d;
      for (std::size_t k = 0; k < again.size(); ++k) {
        y.col(again[k]) = z.col(static_cast<Eigen::Index>(k));
        c.col(again[k]) += d.col(static_cast<Eigen::Index>(k));
      }
    }
  }
  std::vector<std::vector<float>> added(static_cast<std::size_t>(m));
  // Squared residual norms, downdated as directions are taken out (as in LAPACK's pivoted QR)
  // and recomputed once they have fallen by 4, or before the batch is declared done.
  std::vector<double> residual2(static_cast<std::size_t>(m)), exact2(static_cast<std::size_t>(m));
  auto recompute = [&](Eigen::Index j) {
    residual2[static_cast<std::size_t>(j)] = exact2[static_cast<std::size_t>(j)] =
        y.col(j).cast<double>().squaredNorm();
  };
  for (Eigen::Index j = 0; j < m; ++j) recompute(j);
  bool fresh = true;  // residual2 exact for every column
  for (;;) {
    // The sample worst represented, relative to its own norm on the block.
    Eigen::Index worst = -1;
    double worstRatio = m_tolerance;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double nj = norm[static_cast<std::size_t>(j)];
      const double r = std::sqrt(std::max(0.0, residual2[static_cast<std::size_t>(j)]));
      if (nj > 0 && r > worstRatio * nj) {
        worstRatio = r / nj;
        worst = j;
      }
    }
    if (worst < 0) {
      if (fresh) break;
      for (Eigen::Index j = 0; j < m; ++j) recompute(j);
      fresh = true;
      continue;
    }
    // Normalised in double: a sample's importance on a far block can be 1e-23 per node, whose
    // squares underflow float (the duplex's norm came out 0, and its direction NaN).
    auto normalised = [](const Eigen::VectorXf& v) {
      const Eigen::VectorXd d = v.cast<double>();
      return Eigen::VectorXf((d / d.norm()).cast<float>());
    };
    Eigen::VectorXf unit = normalised(y.col(worst));
    if (state.rank > 0) {
      const Eigen::Map<const Eigen::MatrixXf> u(state.basis.data(), n,
                                                static_cast<Eigen::Index>(state.rank));
      unit = normalised(unit - u * (u.transpose() * unit));
    }
    LUXPLAN_CHECK(unit.allFinite());
    state.basis.insert(state.basis.end(), unit.data(), unit.data() + n);
    ++state.rank;
    const Eigen::RowVectorXf d = unit.transpose() * y;
    y.noalias() -= unit * d;
    fresh = false;
    for (Eigen::Index j = 0; j < m; ++j) {
      added[static_cast<std::size_t>(j)].push_back(d[j]);
      double& r2 = residual2[static_cast<std::size_t>(j)];
      r2 -= static_cast<double>(d[j]) * d[j];
      if (r2 < 0.25 * exact2[static_cast<std::size_t>(j)] || j == worst) recompute(j);
    }
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    std::vector<float>& k =
        state.coefficients[first - m_sampleStart[state.sampleGroup] + static_cast<std::size_t>(j)];
    k.assign(c.col(j).data(), c.col(j).data() + c.rows());
    k.insert(k.end(), added[static_cast<std::size_t>(j)].begin(),
             added[static_cast<std::size_t>(j)].end());
  }
}

LowRankBlocks LowRankBuilder::finish() {
  std::vector<LowRankBlocks::Block> blocks;
  std::vector<float> basis, coefficients;
  // Reserved at their final sizes: grown by doubling, the copies held parts of W twice (the
  // 99-room operator's peak 3.77 GB before, 3.68 GB after). Untouched reserved pages cost no
  // memory, and each block's own arrays are freed once copied.
  std::size_t basisSize = 0, coefficientSize = 0;
  for (const auto& state : m_states) {
    basisSize += state->nodes * state->rank;
    coefficientSize += state->coefficients.size() * state->rank;
  }
  constexpr std::size_t kTrimBytes = std::size_t{64} << 20;
  std::size_t freed = 0;
  basis.reserve(basisSize);
  coefficients.reserve(coefficientSize);
  blocks.reserve(m_states.size());
  for (std::size_t b = 0; b < m_states.size(); ++b) {
    State& state = *m_states[b];
    LUXPLAN_CHECK(state.pending.empty() && !state.busy);
    LowRankBlocks::Block block = m_blocks[b];
    block.rank = state.rank;
    blocks.push_back(block);
    // Node-major, with √A folded back in: a product reads one node's row.
    const std::size_t r = state.rank, n = state.nodes;
    const float* sqrtArea = m_sqrtArea.data() + state.rowBegin;
    const std::size_t base = basis.size();
    basis.resize(base + n * r);
    for (std::size_t k = 0; k < r; ++k)
      for (std::size_t i = 0; i < n; ++i)
        basis[base + i * r + k] = state.basis[k * n + i] * sqrtArea[i];
    freed += state.basis.capacity() * sizeof(float);
    state.basis = {};
    for (std::vector<float>& c : state.coefficients) {
      LUXPLAN_CHECK(c.size() <= r);
      c.resize(r, 0.0f);  // directions added after its batch
      coefficients.insert(coefficients.end(), c.begin(), c.end());
      freed += c.capacity() * sizeof(float);
      c = {};
    }
    m_states[b].reset();
    // What is freed goes back to the system as the copy grows, not at the end: the allocator
    // keeps freed blocks of this size for reuse, and the state and its copy each held ~0.6 GB
    // at the 99-room building's peak.
    if (freed > kTrimBytes) {
      releaseFreedMemory();
      freed = 0;
    }
  }
  m_states.clear();
  releaseFreedMemory();
  return LowRankBlocks::fromParts(m_sampleStart, m_nodeStart, std::move(blocks), std::move(basis),
                                  std::move(coefficients));
}

}  // namespace luxplan::transport
