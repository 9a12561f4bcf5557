// SPDX-License-Identifier: MIT
// The transport operator T = D + Wᵀ L of inverse design (see operator.h).
#include "luxplan/transport/operator.h"

#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <tuple>

#include "low_rank_builder.h"
#include "luxplan/core/error.h"
#include "luxplan/core/memory.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/transport/direct_light.h"
#include "luxplan/transport/operator_file.h"
#include "neighbourhood.h"
#include "node_form_factor.h"

namespace luxplan::transport {
namespace {

using Clock = std::chrono::steady_clock;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Group of a room index: room + 1, 0 for none.
std::size_t groupOf(std::int32_t room) { return room < 0 ? 0 : static_cast<std::size_t>(room) + 1; }

// Start offsets of groups over items sorted by group; throws when they are not sorted.
std::vector<std::size_t> groupStarts(const std::vector<std::size_t>& groups, std::size_t groupCount,
                                     const char* what) {
  std::vector<std::size_t> start(groupCount + 1, 0);
  for (std::size_t k = 0; k < groups.size(); ++k) {
    if (k > 0 && groups[k] < groups[k - 1])
      throw Error("transport operator", std::string(what) + " are not sorted by room");
    ++start[groups[k] + 1];
  }
  for (std::size_t g = 0; g < groupCount; ++g) start[g + 1] += start[g];
  return start;
}

// Which room groups exchange light: group 0 (no room) with all, rooms as the radiosity model says.
std::vector<std::vector<char>> interactingGroups(const RadiosityModel& model, std::size_t groups) {
  std::vector<std::vector<char>> interact(groups, std::vector<char>(groups, 0));
  for (std::size_t a = 0; a < groups; ++a)
    for (std::size_t b = 0; b < groups; ++b)
      interact[a][b] = a == 0 || b == 0 ||
                       model.roomsMayInteract(static_cast<std::int32_t>(a) - 1,
                                              static_cast<std::int32_t>(b) - 1);
  return interact;
}

// Rows of one low-rank block: the nodes of a room are split in halves along the longest extent
// of their centroids until at most this many remain, so that a block's basis spans one part of
// the room (the importance that parts far from a sample receive is smooth there, of low rank).
constexpr std::size_t kClusterNodes = 2048;
// A room with more samples keeps its own importance in low-rank blocks too (a corridor: samples
// far along it see a part of it smoothly); in smaller rooms every sample sees every part, and
// their block stays dense.
constexpr std::size_t kDenseRoomSamples = 128;
// Rounds of growth of a batch's neighbourhood before what still leaves it is accepted (and
// reported in the stats).
constexpr int kNeighbourhoodRounds = 8;
// A neighbourhood that leaves too much grows by every room outside receiving at least this
// share of what the most-receiving one receives. Each growth re-solves the batch from the
// start, so growing by few rooms at a time cost more than it saved: at a quarter, 25-room
// building, 97 batches took 5 rounds, 93 s of solves, and every batch needed a second round.
// At 1e-3 the importance took 31.5 s against 65.2 s (the whole storey at once: 45.7 s), the
// office floor's 25.3 s against 44.1 s, with the same bound met (bench/locality_bench).
constexpr double kGrowShare = 1e-3;
// The relative change of power at which a batch's first sweeps stop to test whether its
// neighbourhood must grow (the sweeps go on to the model's tolerance if it need not).
constexpr double kGrowthTolerance = 3e-3;

// Splits `nodes` (reordering them) into clusters; appends their sizes.
void clusterNodes(const Hierarchy& h, std::span<std::uint32_t> nodes,
                  std::vector<std::size_t>& sizes) {
  if (nodes.size() <= kClusterNodes) {
    if (!nodes.empty()) sizes.push_back(nodes.size());
    return;
  }
  Eigen::AlignedBox3d box;
  for (std::uint32_t q : nodes) box.extend(h.node(q).centroid);
  Eigen::Index axis = 0;
  box.sizes().maxCoeff(&axis);
  std::stable_sort(nodes.begin(), nodes.end(), [&](std::uint32_t a, std::uint32_t b) {
    return h.node(a).centroid[axis] < h.node(b).centroid[axis];
  });
  const std::size_t half = nodes.size() / 2;
  clusterNodes(h, nodes.first(half), sizes);
  clusterNodes(h, nodes.subspan(half), sizes);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// BlockMatrix

BlockMatrix::BlockMatrix(std::vector<std::size_t> rowStart, std::vector<std::size_t> colStart,
                         const std::vector<std::vector<char>>& stored)
    : m_rowStart(std::move(rowStart)), m_colStart(std::move(colStart)) {
  LUXPLAN_CHECK(m_rowStart.size() == m_colStart.size() && !m_rowStart.empty());
  const std::size_t g = groups();
  m_blockOf.assign(g, std::vector<std::int64_t>(g, -1));
  std::uint64_t offset = 0;
  for (std::uint32_t gc = 0; gc < g; ++gc)
    for (std::uint32_t gr = 0; gr < g; ++gr) {
      if (!stored[gr][gc]) continue;
      const std::size_t r = m_rowStart[gr + 1] - m_rowStart[gr],
                        c = m_colStart[gc + 1] - m_colStart[gc];
      if (r == 0 || c == 0) continue;
      m_blockOf[gr][gc] = static_cast<std::int64_t>(m_blocks.size());
      m_blocks.push_back({gr, gc, offset});
      offset += r * c;
    }
  m_data.assign(offset, 0.0f);
}

BlockMatrix BlockMatrix::fromParts(std::vector<std::size_t> rowStart,
                                   std::vector<std::size_t> colStart, std::vector<Block> blocks,
                                   std::vector<float> data) {
  if (rowStart.size() != colStart.size() || rowStart.empty())
    throw Error("transport operator", "block matrix: row and column groups differ");
  const std::size_t g = rowStart.size() - 1;
  std::vector<std::vector<char>> stored(g, std::vector<char>(g, 0));
  for (const Block& b : blocks) {
    if (b.rowGroup >= g || b.colGroup >= g)
      throw Error("transport operator", "block matrix: block outside the groups");
    stored[b.rowGroup][b.colGroup] = 1;
  }
  BlockMatrix m(std::move(rowStart), std::move(colStart), stored);
  if (m.m_blocks.size() != blocks.size() || m.m_data.size() != data.size())
    throw Error("transport operator", "block matrix: stored blocks do not match their sizes");
  for (std::size_t k = 0; k < blocks.size(); ++k)
    if (m.m_blocks[k].rowGroup != blocks[k].rowGroup ||
        m.m_blocks[k].colGroup != blocks[k].colGroup || m.m_blocks[k].offset != blocks[k].offset)
      throw Error("transport operator", "block matrix: block table out of order");
  m.m_data = std::move(data);
  return m;
}

std::size_t BlockMatrix::rowGroupOf(std::size_t row) const {
  return static_cast<std::size_t>(std::upper_bound(m_rowStart.begin(), m_rowStart.end(), row) -
                                  m_rowStart.begin()) -
         1;
}

std::size_t BlockMatrix::colGroupOf(std::size_t col) const {
  return static_cast<std::size_t>(std::upper_bound(m_colStart.begin(), m_colStart.end(), col) -
                                  m_colStart.begin()) -
         1;
}

float* BlockMatrix::block(std::size_t rowGroup, std::size_t colGroup) {
  const std::int64_t b = m_blockOf[rowGroup][colGroup];
  return b < 0 ? nullptr : m_data.data() + m_blocks[static_cast<std::size_t>(b)].offset;
}

Eigen::VectorXd BlockMatrix::denseColumn(std::size_t col) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rows()));
  forEachSegment(col, [&](std::size_t first, const float* values, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) v[static_cast<Eigen::Index>(first + k)] = values[k];
  });
  return v;
}

Eigen::VectorXd BlockMatrix::multiply(const Eigen::VectorXd& x) const {
  LUXPLAN_CHECK(static_cast<std::size_t>(x.size()) == cols());
  Eigen::VectorXd y = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rows()));
  for (const Block& b : m_blocks) {
    const std::size_t r0 = m_rowStart[b.rowGroup], rows = m_rowStart[b.rowGroup + 1] - r0;
    const std::size_t c0 = m_colStart[b.colGroup], cols = m_colStart[b.colGroup + 1] - c0;
    const Eigen::Map<const Eigen::MatrixXf> block(
        m_data.data() + b.offset, static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    y.segment(static_cast<Eigen::Index>(r0), static_cast<Eigen::Index>(rows)) +=
        (block *
         x.segment(static_cast<Eigen::Index>(c0), static_cast<Eigen::Index>(cols)).cast<float>())
            .cast<double>();
  }
  return y;
}

Eigen::MatrixXd BlockMatrix::dense() const {
  Eigen::MatrixXd m =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows()), static_cast<Eigen::Index>(cols()));
  for (std::size_t c = 0; c < cols(); ++c) m.col(static_cast<Eigen::Index>(c)) = denseColumn(c);
  return m;
}

// ---------------------------------------------------------------------------------------------
// TransportOperator

Luminaire CandidateLuminaire::at(const Vec3& position) const {
  Luminaire l;
  l.id = "candidate";
  l.position = position;
  l.aim = aim;
  l.spinDeg = spinDeg;
  l.photometry = photometry;
  l.photometrySource = source;
  return l;
}

std::size_t TransportOperator::nodeGroup(std::uint32_t node) const {
  const Hierarchy& h = m_model->hierarchy();
  return groupOf(h.mesh().regions[h.node(node).region].room);
}

TransportOperator::TransportOperator(const RadiosityModel& model, std::vector<GatherPoint> samples,
                                     CandidateSet candidates, CandidateLuminaire luminaire,
                                     const OperatorSettings& settings, Progress& progress)
    : m_model(&model),
      m_samples(std::move(samples)),
      m_candidates(std::move(candidates)),
      m_luminaire(std::move(luminaire)),
      m_settings(settings) {
  const auto start = Clock::now();
  LUXPLAN_CHECK(m_luminaire.photometry != nullptr);
  buildImportance(progress);

  // T, candidate by candidate: the direct light with one ray per (candidate, sample) pair of
  // the stored blocks, the indirect light from its light-to-node links and W.
  const std::size_t groups = m_interact.size();
  std::vector<std::size_t> sampleGroups, candidateGroups;
  for (const GatherPoint& s : m_samples) sampleGroups.push_back(groupOf(s.room));
  for (std::int32_t r : m_candidates.room) candidateGroups.push_back(groupOf(r));
  m_T =
      BlockMatrix(m_WT.rowStart(), groupStarts(candidateGroups, groups, "candidates"), m_interact);

  struct Work {
    std::uint64_t directRays = 0, lightRays = 0, links = 0;
    double directSeconds = 0, lightSeconds = 0, productSeconds = 0;
    std::vector<std::pair<std::uint32_t, double>> lightLinks;
    Eigen::VectorXd column;
  };
  tbb::combinable<Work> work;
  std::atomic<std::size_t> done{0};
  const std::size_t n = m_candidates.size();
  // The nodes' sample points for the light links, once for all candidates (stratified anew per
  // visit, they were a ninth of the apartment's free-mount operator). Held while T is built.
  const Hierarchy& h = model.hierarchy();
  const auto perNode = static_cast<std::size_t>(std::max(1, m_settings.nodePoints));
  std::vector<Vec3> nodePoints(h.nodes().size() * perNode);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, h.nodes().size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<Vec3> points;
                      for (std::size_t q = range.begin(); q != range.end(); ++q) {
                        h.samplePoints(q, static_cast<int>(perNode), points);
                        std::copy(points.begin(), points.end(),
                                  nodePoints.begin() + static_cast<std::ptrdiff_t>(q * perNode));
                      }
                    });
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 8), [&](const tbb::blocked_range<std::size_t>& range) {
        progress.check();
        Work& w = work.local();
        if (w.column.size() == 0)
          w.column = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m_samples.size()));
        for (std::size_t c = range.begin(); c != range.end(); ++c) {
          const Luminaire lum = m_luminaire.at(m_candidates.positions[c]);
          auto t0 = Clock::now();
          w.lightLinks.clear();
          lightLinks(lum, m_candidates.room[c], w.lightLinks, w.lightRays, nodePoints);
          w.links += w.lightLinks.size();
          auto t1 = Clock::now();
          w.lightSeconds += std::chrono::duration<double>(t1 - t0).count();
          w.column.setZero();
          addIndirect(w.lightLinks, w.column);
          auto t2 = Clock::now();
          w.productSeconds += std::chrono::duration<double>(t2 - t1).count();
          m_T.forEachSegment(c, [&](std::size_t first, float* values, std::size_t count) {
            for (std::size_t k = 0; k < count; ++k) {
              const GatherPoint& s = m_samples[first + k];
              // The same function a forward analysis calls, so D matches it to the last bit.
              ++w.directRays;
              values[k] = static_cast<float>(
                  directIlluminance(lum, SamplePoint{s.position, s.normal}, model.caster()) +
                  w.column[static_cast<Eigen::Index>(first + k)]);
            }
          });
          w.directSeconds += secondsSince(t2);
        }
        const std::size_t finished = done += range.size();
        progress.report("transport operator", static_cast<double>(finished) /
                                                  static_cast<double>(std::max<std::size_t>(1, n)));
      });
  progress.check();
  double directSeconds = 0, lightSeconds = 0, productSeconds = 0;
  int workers = 0;
  work.combine_each([&](const Work& w) {
    m_stats.directRays +=
        w.directRays;  // an upper bound: pairs behind or outside the beam cast none
    m_stats.lightLinkRays += w.lightRays;
    m_stats.lightLinks += w.links;
    directSeconds += w.directSeconds;
    lightSeconds += w.lightSeconds;
    productSeconds += w.productSeconds;
    ++workers;
  });
  // Thread seconds shared out as wall time over the workers.
  const double share = 1.0 / std::max(1, workers);
  m_stats.directSeconds = directSeconds * share;
  m_stats.lightLinkSeconds = lightSeconds * share;
  m_stats.productSeconds = productSeconds * share;
  fillStats();
  indexCandidates();
  // What the importance's batches and the low-rank builder freed, handed back: the 99-room
  // building's operator was resident at 2.0 GB in some runs and 3.1 GB in others (1.3 GB free
  // in the allocator either way), which the design's search then started from.
  releaseFreedMemory();
  m_stats.totalSeconds = secondsSince(start);
}

void TransportOperator::fillStats() {
  m_stats.samples = m_samples.size();
  m_stats.candidates = m_candidates.size();
  m_stats.nodes = m_model->hierarchy().nodes().size();
  m_stats.storedEntries = m_T.storedEntries();
  m_stats.denseImportanceEntries = m_WT.storedEntries();
  m_stats.importanceEntries = m_WT.storedEntries() + m_WL.storedEntries();
  m_stats.lowRankBlocks = m_WL.blocks().size();
  m_stats.lowRankTotal = m_WL.totalRank();
  m_stats.lowRankMost = m_WL.maxRank();
  m_stats.lowRankFullEntries = 0;
  for (const LowRankBlocks::Block& b : m_WL.blocks())
    m_stats.lowRankFullEntries +=
        (m_WL.sampleStart()[b.sampleGroup + 1] - m_WL.sampleStart()[b.sampleGroup]) * b.rowCount;
  m_stats.importanceTolerance = m_settings.importanceTolerance;
  m_stats.memoryBytes = (m_T.storedEntries() + m_stats.importanceEntries) * sizeof(float);
}

void TransportOperator::buildImportance(Progress& progress) {
  const RadiosityModel& model = *m_model;
  const Hierarchy& h = model.hierarchy();
  const std::size_t rooms = h.mesh().regions.empty() ? 0 : [&] {
    std::int32_t most = -1;
    for (const PatchRegion& r : h.mesh().regions) most = std::max(most, r.room);
    for (const GatherPoint& s : m_samples) most = std::max(most, s.room);
    for (std::int32_t r : m_candidates.room) most = std::max(most, r);
    return static_cast<std::size_t>(most + 1);
  }();
  const std::size_t groups = rooms + 1;
  m_interact = interactingGroups(model, groups);

  // Nodes ordered by group: the columns of Wᵀ.
  const std::size_t nodes = h.nodes().size();
  std::vector<std::size_t> nodeGroups(nodes);
  m_nodeOrder.resize(nodes);
  for (std::uint32_t q = 0; q < nodes; ++q) m_nodeOrder[q] = q;
  std::stable_sort(m_nodeOrder.begin(), m_nodeOrder.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return nodeGroup(a) < nodeGroup(b); });
  const bool lowRank = m_settings.importanceTolerance > 0;
  // Within each group, nodes in clusters for the low-rank blocks: [begin, count) of rows.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> clusters(groups);
  for (std::size_t k = 0; k < nodes && lowRank;) {
    std::size_t end = k;
    while (end < nodes && nodeGroup(m_nodeOrder[end]) == nodeGroup(m_nodeOrder[k])) ++end;
    std::vector<std::size_t> sizes;
    clusterNodes(h, std::span(m_nodeOrder).subspan(k, end - k), sizes);
    for (std::size_t size : sizes) {
      clusters[nodeGroup(m_nodeOrder[k])].emplace_back(k, size);
      k += size;
    }
  }
  m_nodeRow.assign(nodes, 0);
  for (std::uint32_t k = 0; k < nodes; ++k) {
    m_nodeRow[m_nodeOrder[k]] = k;
    nodeGroups[k] = nodeGroup(m_nodeOrder[k]);
  }
  std::vector<std::size_t> sampleGroups;
  for (const GatherPoint& s : m_samples) sampleGroups.push_back(groupOf(s.room));
  // Low rank unless the tolerance is 0: the blocks between two rooms, and those within a room
  // of many samples, one per cluster of nodes; the others dense.
  std::vector<std::size_t> sampleStart = groupStarts(sampleGroups, groups, "samples");
  std::vector<std::size_t> nodeStart = groupStarts(nodeGroups, groups, "nodes");
  std::vector<std::vector<char>> dense = m_interact;
  std::vector<LowRankBlocks::Block> lowRankBlocks;
  for (std::uint32_t gs = 0; gs < groups; ++gs)
    for (std::uint32_t gq = 0; gq < groups; ++gq) {
      const std::size_t samples = sampleStart[gs + 1] - sampleStart[gs];
      if (!lowRank || !m_interact[gs][gq] ||
          (gs == gq && (samples <= kDenseRoomSamples || clusters[gq].size() < 2)))
        continue;
      dense[gs][gq] = 0;
      if (samples == 0) continue;
      for (const auto& [begin, count] : clusters[gq]) {
        LowRankBlocks::Block b;
        b.sampleGroup = gs;
        b.nodeGroup = gq;
        b.rowBegin = begin;
        b.rowCount = count;
        lowRankBlocks.push_back(b);
      }
    }
  std::vector<float> sqrtArea(nodes);
  for (std::uint32_t k = 0; k < nodes; ++k)
    sqrtArea[k] = static_cast<float>(std::sqrt(h.node(m_nodeOrder[k]).area));
  LowRankBuilder lowRankBuilder(sampleStart, nodeStart, std::move(lowRankBlocks),
                                std::move(sqrtArea),
                                lowRank ? m_settings.importanceTolerance : 1.0);
  m_WT = BlockMatrix(std::move(sampleStart), std::move(nodeStart), dense);

  // The gather of every sample as weights over nodes (light-independent).
  auto t0 = Clock::now();
  const GatherWeights g = gatherWeights(model, m_samples, progress, &m_stats.gatherRays);
  m_stats.gatherSeconds = secondsSince(t0);
  t0 = Clock::now();

  // Batches of samples of one group; each is one multi-right-hand-side solve whose "direct
  // light" on patch l is Σ over the sample's gather nodes q containing l of g_q / A_q.
  std::vector<std::pair<std::size_t, std::size_t>> batches;
  const std::size_t batch = static_cast<std::size_t>(std::max(1, m_settings.batchSamples));
  for (std::size_t grp = 0; grp < groups; ++grp)
    for (std::size_t s = m_WT.rowStart()[grp]; s < m_WT.rowStart()[grp + 1]; s += batch)
      batches.emplace_back(s, std::min(s + batch, m_WT.rowStart()[grp + 1]));
  // Each batch's importance is solved on its room's neighbourhood (neighbourhood.h): the rooms
  // whose nodes it is stored on, grown by the rooms that receive most of what leaves them, until
  // what leaves each stored room is at most the bound of that room's own importance (outside it
  // is absorbed). A bound of 0 solves on the whole model.
  const NeighbourhoodIndex neighbourhoods(model, groups);
  const double bound = m_settings.neighbourhoodBound;
  tbb::combinable<double> dropped([] { return 0.0; }), total([] { return 0.0; }),
      leavingSum([] { return 0.0; });
  tbb::combinable<double> mostLeaving([] { return 0.0; }), mostWatched([] { return 0.0; });
  tbb::combinable<std::size_t> partRooms([] { return std::size_t{0}; }),
      mostRooms([] { return std::size_t{0}; });
  std::atomic<int> mostIterations{0};
  std::atomic<std::size_t> batchesDone{0};
  // The neighbourhood each group's first batch grew to: its other batches start from it (a
  // room's samples leak through the same doors, and the first round on the stored rooms alone
  // was a third of the sweeps of a building whose every batch grew once).
  std::vector<std::vector<char>> grownFor(groups);
  auto solveBatch = [&](std::size_t b, NeighbourhoodBuffers& buffers) {
    progress.check();
    const auto [first, last] = batches[b];
    const auto m = static_cast<Eigen::Index>(last - first);
    const std::size_t sampleGroup = m_WT.rowGroupOf(first);
    const bool firstOfGroup = first == m_WT.rowStart()[sampleGroup];
    std::vector<char> included(groups, 1);
    if (bound > 0 && sampleGroup != 0)
      included = firstOfGroup ? m_interact[sampleGroup] : grownFor[sampleGroup];
    auto part = std::make_unique<Neighbourhood>(neighbourhoods, included);
    int iterations = 0;
    Leaving leaving;
    for (int round = 0;; ++round) {
      // The sample's gather weights over node area, pushed down to the leaves, as the "direct
      // light" of the adjoint (the samples gather only from nodes of interacting rooms, all in
      // the neighbourhood).
      const auto rows = static_cast<Eigen::Index>(part->size());
      Eigen::Map<FloatRows> direct = buffers.direct.zero(rows, m);
      for (std::size_t s = first; s < last; ++s)
        for (std::size_t k = g.start[s]; k < g.start[s + 1]; ++k) {
          LUXPLAN_CHECK(part->contains(g.node[k]));
          direct(static_cast<Eigen::Index>(part->local(g.node[k])),
                 static_cast<Eigen::Index>(s - first)) +=
              static_cast<float>(g.weight[k] / h.node(g.node[k]).area);
        }
      for (std::size_t row = 0; row < part->size(); ++row) {
        const std::int32_t parent = h.node(part->global(row)).parent;
        if (parent >= 0)
          direct.row(static_cast<Eigen::Index>(row)) += direct.row(
              static_cast<Eigen::Index>(part->local(static_cast<std::uint32_t>(parent))));
      }
      Eigen::Map<FloatRows> radiosity = buffers.radiosity.zero(rows, m);
      // First to a loose tolerance: enough to see whether the neighbourhood must grow (most
      // first batches of a room do, and the sweeps to full tolerance on the rooms they then
      // leave behind were lost). If it need not, the sweeps go on to the model's tolerance and
      // the test is made again on the converged importance, so a neighbourhood stops growing
      // only on that test, as before.
      const bool loose = bound > 0 && round < kNeighbourhoodRounds;
      SweepOptions sweep;
      if (loose) sweep.tolerance = kGrowthTolerance;
      NeighbourhoodSolve solution =
          solveOnNeighbourhood(*part, direct, radiosity, buffers, progress, sweep);
      iterations += solution.iterations;
      leaving = measureLeaving(*part, buffers.links, radiosity, m_interact[sampleGroup]);
      // To the model's tolerance, from the loose solution: before it is kept.
      bool converged = !loose;
      auto converge = [&] {
        if (converged) return;
        converged = true;
        solution = solveOnNeighbourhood(*part, direct, radiosity, buffers, progress,
                                        SweepOptions{0, true});
        iterations += solution.iterations;
        leaving = measureLeaving(*part, buffers.links, radiosity, m_interact[sampleGroup]);
      };
      if (leaving.mostWatchedShare <= bound) converge();
      if (bound <= 0 || leaving.mostWatchedShare <= bound || round >= kNeighbourhoodRounds) break;
      // Grow by the rooms outside that receive the most from the stored rooms: every one that
      // receives at least kGrowShare of what the first receives.
      std::size_t top = groups;
      for (std::size_t grp = 0; grp < groups; ++grp)
        if (!included[grp] && leaving.byGroup[grp] > 0 &&
            (top == groups || leaving.byGroup[grp] > leaving.byGroup[top]))
          top = grp;
      if (top == groups) {
        converge();
        break;
      }
      for (std::size_t grp = 0; grp < groups; ++grp)
        if (!included[grp] && leaving.byGroup[grp] >= kGrowShare * leaving.byGroup[top])
          included[grp] = 1;
      // The grown neighbourhood is solved from the start: started from this solution, the
      // sweeps stopped while the added rooms were still filling (their power is a small part of
      // the whole), and entries of the apartment's operator were 2 % off with every room added.
      part = std::make_unique<Neighbourhood>(neighbourhoods, included);
    }
    if (firstOfGroup) grownFor[sampleGroup] = included;
    // The radiosity of the last round's solve, on the final neighbourhood.
    const Eigen::Map<const FloatRows> B = buffers.radiosity.matrix();
    int seen = mostIterations.load();
    while (iterations > seen && !mostIterations.compare_exchange_weak(seen, iterations)) {
    }
    partRooms.local() += part->rooms();
    mostRooms.local() = std::max(mostRooms.local(), part->rooms());
    // The value of node q for column j: W(q, s) = A_q B'_q(s), zero outside the neighbourhood.
    auto radiosity = [&](std::uint32_t q, Eigen::Index j) {
      return part->contains(q)
                 ? static_cast<double>(B(static_cast<Eigen::Index>(part->local(q)), j))
                 : 0.0;
    };
    // The share of W outside the stored blocks, measured over the leaves (each patch counted
    // once), with what left the neighbourhood.
    double& localDropped = dropped.local();
    double& localTotal = total.local();
    for (std::size_t row = 0; row < part->size(); ++row) {
      const std::uint32_t q = part->global(row);
      if (!h.node(q).isLeaf()) continue;
      const double w = h.node(q).area * B.row(static_cast<Eigen::Index>(row)).cwiseAbs().sum();
      localTotal += w;
      if (!m_interact[sampleGroup][nodeGroup(q)]) localDropped += w;
    }
    double left = 0;
    for (double v : leaving.leaving) left += v;
    localTotal += left;
    localDropped += left;
    leavingSum.local() += left;
    mostLeaving.local() = std::max(mostLeaving.local(), leaving.mostShare());
    mostWatched.local() = std::max(mostWatched.local(), leaving.mostWatchedShare);
    // Rows [first, last) of Wᵀ, one stored block (sample group, node group) at a time.
    for (std::size_t nodeGroup = 0; nodeGroup < groups; ++nodeGroup) {
      if (lowRank && !lowRankBuilder.blocksOf(sampleGroup, nodeGroup).empty()) {
        for (std::uint32_t low : lowRankBuilder.blocksOf(sampleGroup, nodeGroup)) {
          const LowRankBlocks::Block& spec = lowRankBuilder.block(low);
          Eigen::MatrixXf values(static_cast<Eigen::Index>(spec.rowCount), m);
          for (Eigen::Index i = 0; i < values.rows(); ++i) {
            const std::uint32_t q = m_nodeOrder[spec.rowBegin + static_cast<std::size_t>(i)];
            for (Eigen::Index j = 0; j < m; ++j)
              values(i, j) = static_cast<float>(h.node(q).area * radiosity(q, j));
          }
          lowRankBuilder.add(low, first, std::move(values));
        }
        continue;
      }
      float* block = m_WT.block(sampleGroup, nodeGroup);
      if (!block) continue;
      const std::size_t rows = m_WT.rowStart()[sampleGroup + 1] - m_WT.rowStart()[sampleGroup];
      for (std::size_t col = m_WT.colStart()[nodeGroup]; col < m_WT.colStart()[nodeGroup + 1];
           ++col) {
        const std::uint32_t q = m_nodeOrder[col];
        float* values = block + (col - m_WT.colStart()[nodeGroup]) * rows +
                        (first - m_WT.rowStart()[sampleGroup]);
        for (std::size_t s = first; s < last; ++s)
          values[s - first] = static_cast<float>(
              h.node(q).area * radiosity(q, static_cast<Eigen::Index>(s - first)));
      }
    }
    progress.report("importance",
                    static_cast<double>(++batchesDone) / static_cast<double>(batches.size()));
  };
  // The groups' first batches, then the others (which need their group's grown neighbourhood),
  // each phase taken in order, so that the low-rank blocks, which apply a room's batches in
  // sample order, seldom hold one back.
  std::vector<std::size_t> firsts, others;
  for (std::size_t b = 0; b < batches.size(); ++b)
    (batches[b].first == m_WT.rowStart()[m_WT.rowGroupOf(batches[b].first)] ? firsts : others)
        .push_back(b);
  const int workers = std::max(1, tbb::this_task_arena::max_concurrency());
  for (const std::vector<std::size_t>* phase : {&firsts, &others}) {
    std::atomic<std::size_t> next{0};
    tbb::parallel_for(0, workers, [&](int) {
      NeighbourhoodBuffers buffers;
      for (std::size_t k = next++; k < phase->size(); k = next++) solveBatch((*phase)[k], buffers);
    });
  }
  progress.check();
  if (lowRank) m_WL = lowRankBuilder.finish();
  const double all = total.combine(std::plus<>());
  m_stats.droppedImportance = all > 0 ? dropped.combine(std::plus<>()) / all : 0.0;
  m_stats.leavingImportance = all > 0 ? leavingSum.combine(std::plus<>()) / all : 0.0;
  m_stats.leavingImportanceMost =
      mostLeaving.combine([](double a, double c) { return std::max(a, c); });
  m_stats.neighbourhoodBound = bound;
  m_stats.leavingStoredMost =
      mostWatched.combine([](double a, double c) { return std::max(a, c); });
  m_stats.neighbourhoodRoomsMean = batches.empty()
                                       ? 0.0
                                       : static_cast<double>(partRooms.combine(std::plus<>())) /
                                             static_cast<double>(batches.size());
  m_stats.neighbourhoodRoomsMost =
      mostRooms.combine([](std::size_t a, std::size_t c) { return std::max(a, c); });
  m_stats.importanceIterations = mostIterations.load();
  m_stats.importanceSeconds = secondsSince(t0);
}

void TransportOperator::lightLinks(const Luminaire& luminaire, std::int32_t room,
                                   std::vector<std::pair<std::uint32_t, double>>& links,
                                   std::uint64_t& rays, std::span<const Vec3> nodePoints) const {
  const RadiosityModel& model = *m_model;
  const Hierarchy& h = model.hierarchy();
  const auto& regions = h.mesh().regions;
  const Vec3& p = luminaire.position;
  // The beam: directions within `cutoff` of the aim (slightly generous, as directIlluminance).
  const double cutoff = std::min(
      std::numbers::pi, luminaire.photometry->cutoffGamma() * std::numbers::pi / 180 + 1e-6);
  const double cosCutoff = std::cos(cutoff) - 1e-12, sinCutoff = std::sin(cutoff);
  const Vec3 aim = luminaire.aim.normalized();
  const Mat3 worldToLocal = luminaire.localToWorld().transpose();
  const double omegaMax = m_settings.solidAngle;
  thread_local std::vector<Vec3> points;
  thread_local std::vector<std::uint32_t> stack;
  thread_local std::vector<Segment> segments;
  thread_local std::vector<std::uint8_t> blocked;
  // Per segment: the unit direction from the luminaire, cos θ and r² at its point.
  struct Falloff {
    Vec3 omega;
    double cosine, r2;
  };
  thread_local std::vector<Falloff> falloff;
  const auto directSamples = std::max(1, model.settings().directSamples);
  const auto perNode = static_cast<std::size_t>(std::max(1, m_settings.nodePoints));
  LUXPLAN_CHECK(nodePoints.empty() || nodePoints.size() == h.nodes().size() * perNode);

  // Direct irradiance at the points (normal n) lifted off their surface, with visibility: the
  // sum over them, and how many are lit. Their rays leave the luminaire together (one packet:
  // they share the traversal).
  auto irradianceAt = [&](std::span<const Vec3> at, const Vec3& n, int& litCount) {
    segments.clear();
    falloff.clear();
    for (const Vec3& point : at) {
      const Vec3 y = point + detail::kSurfaceLift * n;
      const Vec3 d = y - p;
      const double r2 = d.squaredNorm();
      if (r2 <= 0) continue;
      const Vec3 omega = d / std::sqrt(r2);
      const double cosine = -n.dot(omega);
      if (cosine <= 0 || aim.dot(omega) < cosCutoff) continue;
      segments.push_back({p, y});
      falloff.push_back({omega, cosine, r2});
    }
    rays += segments.size();
    blocked.resize(segments.size());
    model.caster().occludedBatch(segments, blocked);
    double sum = 0;
    litCount = 0;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      if (blocked[k]) continue;
      ++litCount;
      // I cos θ / r², in the order directIlluminance() takes it (a leaf's link is the patch's
      // direct light of a forward analysis).
      const Falloff& f = falloff[k];
      sum += luminaire.photometry->intensity(worldToLocal * f.omega) * f.cosine / f.r2;
    }
    return sum;
  };

  for (std::uint32_t r : model.regionsSeenFrom(room)) {
    const PatchRegion& region = regions[r];
    if (region.normal.dot(p) - region.offset <= 1e-9) continue;  // behind the region's plane
    stack.assign(1, h.roots()[r]);
    while (!stack.empty()) {
      const std::uint32_t q = stack.back();
      stack.pop_back();
      const HierarchyNode& node = h.node(q);
      const Vec3 d = node.centroid - p;
      const double dist = d.norm();
      const double radius = 0.5 * node.bounds.diagonal().norm();
      // Outside the beam altogether: the whole bounding sphere, seen under the half-angle α,
      // lies beyond the cut-off cone: angle(aim, d) > cutoff + α, compared by cosines.
      if (dist > radius) {
        const double sinAlpha = radius / dist, cosAlpha = std::sqrt(1 - sinAlpha * sinAlpha);
        // cutoff + α ≥ π, with α = asin(sinAlpha) ≤ π/2: only a cut-off past π/2 can, where it
        // is sin α ≥ sin(π − cutoff).
        const bool coneCoversAll = cutoff >= std::numbers::pi / 2 && sinAlpha >= sinCutoff;
        if (!coneCoversAll && aim.dot(d) / dist < cosCutoff * cosAlpha - sinCutoff * sinAlpha)
          continue;
      }
      const bool splittable = !node.isLeaf();
      const double cosQ = std::max(0.0, -region.normal.dot(d) / dist);
      const double solidAngle = node.area * cosQ / (dist * dist);
      const bool near = radius > 0.5 * dist;
      if (splittable && (near || solidAngle > omegaMax)) {
        stack.push_back(static_cast<std::uint32_t>(node.children[0]));
        stack.push_back(static_cast<std::uint32_t>(node.children[1]));
        continue;
      }
      std::span<const Vec3> at;
      if (node.isLeaf()) {
        // The points patchDirectIrradiance() uses, so that a column at solid angle 0 is a
        // forward solve.
        const std::uint32_t patch = h.patchOrder()[node.firstPatch];
        const Vec3& a = h.mesh().vertices[h.mesh().triangles[patch][0]];
        const Vec3& b = h.mesh().vertices[h.mesh().triangles[patch][1]];
        const Vec3& c = h.mesh().vertices[h.mesh().triangles[patch][2]];
        points.clear();
        if (directSamples < 4) {
          points.push_back((a + b + c) / 3);
        } else {
          const Vec3 ab = (a + b) / 2, bc = (b + c) / 2, ca = (c + a) / 2;
          points.insert(points.end(), {(a + ab + ca) / 3, (ab + b + bc) / 3, (ca + bc + c) / 3,
                                       (ab + bc + ca) / 3});
        }
        at = points;
      } else if (!nodePoints.empty()) {
        at = nodePoints.subspan(q * perNode, perNode);
      } else {
        h.samplePoints(q, m_settings.nodePoints, points);
        at = points;
      }
      const auto count = static_cast<int>(at.size());
      int litCount = 0;
      const double sum = irradianceAt(at, region.normal, litCount);
      // A shadow or beam edge across the node: refine while it subtends more than a quarter of
      // the accepted solid angle (an eighth or a sixteenth changed no column by more than
      // 0.01 % on average in the two-room test, at 13 % more rays).
      if (splittable && litCount > 0 && litCount < count && solidAngle > omegaMax / 4) {
        stack.push_back(static_cast<std::uint32_t>(node.children[0]));
        stack.push_back(static_cast<std::uint32_t>(node.children[1]));
        continue;
      }
      if (sum > 0) links.emplace_back(q, sum / count);
    }
  }
}

namespace {

// The part of the stored segment [begin, begin + count) of a column within the rows [first,
// last): add(offset in the segment, offset in the rows, length), when not empty.
template <class Add>
void clipToRows(std::size_t begin, std::size_t count, std::size_t first, std::size_t last,
                Add&& add) {
  const std::size_t from = std::max(begin, first), to = std::min(begin + count, last);
  if (from < to) add(from - begin, from - first, to - from);
}

}  // namespace

void TransportOperator::addIndirect(const std::vector<std::pair<std::uint32_t, double>>& links,
                                    Eigen::Ref<Eigen::VectorXd> column, std::size_t first) const {
  LUXPLAN_CHECK(!importanceAside());
  // Rows [first, last) of the samples; a stored segment is clipped to them.
  const std::size_t last = first + static_cast<std::size_t>(column.size());
  auto clip = [&](std::size_t begin, std::size_t count, auto&& add) {
    clipToRows(begin, count, first, last, add);
  };
  // Low-rank blocks: Σ_q W(q, s) L(q) = coefficients(s) · Σ_q basis(q) L(q), the sum over the
  // links first (z, per block), then one short dot product per sample.
  thread_local std::vector<double> z;
  thread_local std::vector<char> touched;
  if (!m_WL.empty()) {
    z.assign(m_WL.totalRank(), 0.0);
    touched.assign(m_WL.blocks().size(), 0);
  }
  for (const auto& [q, e] : links) {
    const std::size_t row = m_nodeRow[q];
    m_WT.forEachSegment(row, [&, e = e](std::size_t begin, const float* values, std::size_t count) {
      clip(begin, count, [&](std::size_t in, std::size_t out, std::size_t n) {
        column.segment(static_cast<Eigen::Index>(out), static_cast<Eigen::Index>(n)) +=
            e * Eigen::Map<const Eigen::VectorXf>(values + in, static_cast<Eigen::Index>(n))
                    .cast<double>();
      });
    });
    if (m_WL.empty()) continue;
    for (std::uint32_t b : m_WL.blocksOfRow(row)) {
      const LowRankBlocks::Block& block = m_WL.blocks()[b];
      if (m_WL.sampleStart()[block.sampleGroup + 1] <= first ||
          m_WL.sampleStart()[block.sampleGroup] >= last)
        continue;
      const float* u = m_WL.basisRow(b, row);
      double* zb = z.data() + block.rankOffset;
      for (std::size_t k = 0; k < block.rank; ++k) zb[k] += e * u[k];
      touched[b] = 1;
    }
  }
  for (std::size_t b = 0; b < touched.size() && !m_WL.empty(); ++b) {
    if (!touched[b]) continue;
    const LowRankBlocks::Block& block = m_WL.blocks()[b];
    const auto r = static_cast<Eigen::Index>(block.rank);
    const std::size_t s0 = m_WL.sampleStart()[block.sampleGroup],
                      s1 = m_WL.sampleStart()[block.sampleGroup + 1];
    const Eigen::VectorXf zb =
        Eigen::Map<const Eigen::VectorXd>(z.data() + block.rankOffset, r).cast<float>();
    clip(s0, s1 - s0, [&](std::size_t in, std::size_t out, std::size_t n) {
      const Eigen::Map<const Eigen::MatrixXf> c(m_WL.coefficients(b, s0 + in), r,
                                                static_cast<Eigen::Index>(n));
      column.segment(static_cast<Eigen::Index>(out), static_cast<Eigen::Index>(n)) +=
          (c.transpose() * zb).cast<double>();
    });
  }
}

std::int32_t TransportOperator::roomOf(const Vec3& position) const {
  // Outward from the position's x through the candidates sorted by x, until the distance in x
  // alone is more than the nearest's (a refinement asks this of every light at every step).
  std::size_t nearest = m_candidates.size();
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](std::uint32_t c) {
    const double d = (m_candidates.positions[c] - position).squaredNorm();
    if (d < best || (d == best && c < nearest)) {
      best = d;
      nearest = c;
    }
  };
  const auto at = std::lower_bound(
      m_candidateOrder.begin(), m_candidateOrder.end(), position.x(),
      [&](std::uint32_t c, double x) { return m_candidates.positions[c].x() < x; });
  for (auto it = at; it != m_candidateOrder.end(); ++it) {
    const double dx = m_candidates.positions[*it].x() - position.x();
    if (dx * dx > best) break;
    consider(*it);
  }
  for (auto it = at; it != m_candidateOrder.begin();) {
    --it;
    const double dx = position.x() - m_candidates.positions[*it].x();
    if (dx * dx > best) break;
    consider(*it);
  }
  return nearest < m_candidates.size() ? m_candidates.room[nearest] : -1;
}

Eigen::MatrixXd TransportOperator::evaluateDirect(std::span<const Vec3> positions,
                                                  std::size_t first, std::size_t last) const {
  LUXPLAN_CHECK(first <= last && last <= m_samples.size());
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(last - first),
                                                 static_cast<Eigen::Index>(positions.size()));
  for (std::size_t j = 0; j < positions.size(); ++j) {
    const Luminaire lum = m_luminaire.at(positions[j]);
    const std::size_t group = groupOf(roomOf(positions[j]));
    for (std::size_t s = first; s < last; ++s) {
      if (!m_interact[groupOf(m_samples[s].room)][group]) continue;
      result(static_cast<Eigen::Index>(s - first), static_cast<Eigen::Index>(j)) =
          directIlluminance(lum, SamplePoint{m_samples[s].position, m_samples[s].normal},
                            m_model->caster());
    }
  }
  return result;
}

namespace {

bool before(const Vec3& a, const Vec3& b) {
  return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
}

}  // namespace

void TransportOperator::indexCandidates() {
  m_candidateOrder.resize(m_candidates.size());
  std::iota(m_candidateOrder.begin(), m_candidateOrder.end(), 0u);
  std::stable_sort(m_candidateOrder.begin(), m_candidateOrder.end(),
                   [&](std::uint32_t a, std::uint32_t b) {
                     return before(m_candidates.positions[a], m_candidates.positions[b]);
                   });
}

std::optional<std::size_t> TransportOperator::candidateAt(const Vec3& position) const {
  const auto it = std::lower_bound(
      m_candidateOrder.begin(), m_candidateOrder.end(), position,
      [&](std::uint32_t c, const Vec3& p) { return before(m_candidates.positions[c], p); });
  if (it == m_candidateOrder.end() || m_candidates.positions[*it] != position) return std::nullopt;
  return *it;
}

Eigen::MatrixXd TransportOperator::evaluate(std::span<const Vec3> positions, std::size_t first,
                                            std::size_t last) const {
  LUXPLAN_CHECK(first <= last && last <= m_samples.size());
  // Positions at candidates (a design before its refinement is all of them) take their columns
  // of T; the others are computed, direct first.
  std::vector<Vec3> computed;
  std::vector<Eigen::Index> computedColumn;
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(last - first),
                                                 static_cast<Eigen::Index>(positions.size()));
  for (std::size_t j = 0; j < positions.size(); ++j) {
    const std::optional<std::size_t> c = candidateAt(positions[j]);
    if (!c) {
      computed.push_back(positions[j]);
      computedColumn.push_back(static_cast<Eigen::Index>(j));
      continue;
    }
    m_T.forEachSegment(*c, [&](std::size_t begin, const float* values, std::size_t count) {
      clipToRows(begin, count, first, last, [&](std::size_t in, std::size_t out, std::size_t n) {
        result.col(static_cast<Eigen::Index>(j))
            .segment(static_cast<Eigen::Index>(out), static_cast<Eigen::Index>(n)) =
            Eigen::Map<const Eigen::VectorXf>(values + in, static_cast<Eigen::Index>(n))
                .cast<double>();
      });
    });
  }
  if (computed.empty()) return result;
  const Eigen::MatrixXd direct = evaluateDirect(computed, first, last);
  for (std::size_t k = 0; k < computed.size(); ++k)
    result.col(computedColumn[k]) = direct.col(static_cast<Eigen::Index>(k));
  std::vector<std::pair<std::uint32_t, double>> links;
  Eigen::VectorXd column(static_cast<Eigen::Index>(last - first));
  for (std::size_t k = 0; k < computed.size(); ++k) {
    const Vec3& position = computed[k];
    const Eigen::Index j = computedColumn[k];
    const std::int32_t room = roomOf(position);
    std::uint64_t rays = 0;
    links.clear();
    lightLinks(m_luminaire.at(position), room, links, rays);
    column.setZero();
    addIndirect(links, column, first);
    const std::size_t group = groupOf(room);
    for (std::size_t s = first; s < last; ++s)
      if (m_interact[groupOf(m_samples[s].room)][group])
        result(static_cast<Eigen::Index>(s - first), j) +=
            column[static_cast<Eigen::Index>(s - first)];
  }
  return result;
}

Eigen::VectorXd TransportOperator::importance(std::size_t s) const {
  LUXPLAN_CHECK(!importanceAside());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m_nodeOrder.size()));
  for (std::uint32_t q = 0; q < m_nodeOrder.size(); ++q)
    m_WT.forEachSegment(m_nodeRow[q],
                        [&](std::size_t first, const float* values, std::size_t count) {
                          if (s >= first && s < first + count) w[q] = values[s - first];
                        });
  for (std::size_t b = 0; b < m_WL.blocks().size(); ++b) {
    const LowRankBlocks::Block& block = m_WL.blocks()[b];
    if (s < m_WL.sampleStart()[block.sampleGroup] || s >= m_WL.sampleStart()[block.sampleGroup + 1])
      continue;
    for (std::size_t row = block.rowBegin; row < block.rowBegin + block.rowCount; ++row)
      w[m_nodeOrder[row]] = m_WL.value(b, row, s);
  }
  return w;
}

// ---------------------------------------------------------------------------------------------
// Cache

namespace {

// Bump when the operator's computation changes, so old caches are recomputed.
constexpr std::uint64_t kOperatorAlgorithm = 3;  // 3: room-local importance

void hashVec(KeyHasher& k, const Vec3& v) { k.value(v.x()).value(v.y()).value(v.z()); }

// The parts of a BlockMatrix as arrays named prefix + "...".
struct BlockParts {
  std::vector<std::uint64_t> rowStart, colStart, offsets;
  std::vector<std::uint32_t> groups;  // (row group, col group) pairs
};

BlockParts partsOf(const BlockMatrix& m) {
  BlockParts p;
  p.rowStart.assign(m.rowStart().begin(), m.rowStart().end());
  p.colStart.assign(m.colStart().begin(), m.colStart().end());
  for (const BlockMatrix::Block& b : m.blocks()) {
    p.groups.push_back(b.rowGroup);
    p.groups.push_back(b.colGroup);
    p.offsets.push_back(b.offset);
  }
  return p;
}

void addParts(std::vector<ArrayView>& arrays, const std::string& prefix, const BlockParts& p,
              const BlockMatrix& m) {
  arrays.push_back({prefix + "row_start", ArrayType::UInt64, p.rowStart.data(), p.rowStart.size()});
  arrays.push_back({prefix + "col_start", ArrayType::UInt64, p.colStart.data(), p.colStart.size()});
  arrays.push_back({prefix + "block_groups", ArrayType::UInt32, p.groups.data(), p.groups.size()});
  arrays.push_back(
      {prefix + "block_offsets", ArrayType::UInt64, p.offsets.data(), p.offsets.size()});
  arrays.push_back({prefix + "data", ArrayType::Float32, m.data().data(), m.data().size()});
}

BlockMatrix readParts(const OperatorFile& file, const std::string& prefix) {
  auto sizes = [&](const std::string& name) {
    const auto a = file.array<std::uint64_t>(prefix + name);
    return std::vector<std::size_t>(a.begin(), a.end());
  };
  const auto groups = file.array<std::uint32_t>(prefix + "block_groups");
  const auto offsets = file.array<std::uint64_t>(prefix + "block_offsets");
  if (groups.size() != 2 * offsets.size())
    throw Error(file.path().string(), prefix + "block table sizes differ");
  std::vector<BlockMatrix::Block> blocks;
  for (std::size_t k = 0; k < offsets.size(); ++k)
    blocks.push_back({groups[2 * k], groups[2 * k + 1], offsets[k]});
  const auto data = file.array<float>(prefix + "data");
  return BlockMatrix::fromParts(sizes("row_start"), sizes("col_start"), std::move(blocks),
                                std::vector<float>(data.begin(), data.end()));
}

}  // namespace

std::uint64_t TransportOperator::key(const RadiosityModel& model,
                                     std::span<const GatherPoint> samples,
                                     const CandidateSet& candidates,
                                     const CandidateLuminaire& luminaire,
                                     const OperatorSettings& settings) {
  KeyHasher k;
  k.value(kOperatorAlgorithm);
  // Geometry, materials and rooms, as the patch mesh carries them.
  const PatchMesh& mesh = model.mesh();
  k.value(mesh.vertices.size()).value(mesh.triangles.size()).value(mesh.regions.size());
  k.bytes(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
  k.bytes(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
  k.bytes(mesh.patchRegion.data(), mesh.patchRegion.size() * sizeof(std::uint32_t));
  for (const PatchRegion& r : mesh.regions) {
    hashVec(k, r.normal);
    k.value(r.offset).value(r.reflectance).value(r.room).value(static_cast<int>(r.role));
  }
  const RadiositySettings& rs = model.settings();
  k.value(rs.patchSize)
      .value(rs.epsilon)
      .value(rs.minArea)
      .value(rs.visibilityRays)
      .value(rs.tolerance);
  k.value(rs.maxIterations).value(rs.gaussSeidel).value(rs.directSamples);
  k.value(settings.solidAngle).value(settings.nodePoints);
  // The low-rank bases depend on the tolerance and on how the samples are batched.
  k.value(settings.importanceTolerance);
  if (settings.importanceTolerance > 0) k.value(settings.batchSamples);
  k.value(settings.neighbourhoodBound);
  k.value(samples.size());
  for (const GatherPoint& s : samples) {
    hashVec(k, s.position);
    hashVec(k, s.normal);
    k.value(s.oracleArea).value(s.room);
  }
  k.value(candidates.size());
  k.bytes(candidates.positions.data(), candidates.positions.size() * sizeof(Vec3));
  k.bytes(candidates.room.data(), candidates.room.size() * sizeof(std::int32_t));
  // The photometry by its intensity on a fixed net of directions (and its flux), the aim, the spin.
  const photometry::Photometry& p = *luminaire.photometry;
  k.value(p.flux());
  for (int c = 0; c < 360; c += 5)
    for (int g = 0; g <= 180; g += 1)
      k.value(p.intensity(static_cast<double>(c), static_cast<double>(g)));
  hashVec(k, luminaire.aim);
  k.value(luminaire.spinDeg);
  return k.digest();
}

void TransportOperator::save(const std::filesystem::path& path) const {
  LUXPLAN_CHECK(!importanceAside());
  const std::uint64_t k = key(*m_model, m_samples, m_candidates, m_luminaire, m_settings);
  const BlockParts t = partsOf(m_T), w = partsOf(m_WT);
  const std::vector<double> stats{static_cast<double>(m_stats.lightLinks),
                                  m_stats.droppedImportance,
                                  static_cast<double>(m_stats.importanceIterations),
                                  m_stats.totalSeconds,
                                  m_stats.leavingImportance,
                                  m_stats.leavingImportanceMost,
                                  m_stats.neighbourhoodRoomsMean,
                                  static_cast<double>(m_stats.neighbourhoodRoomsMost),
                                  m_stats.leavingStoredMost};
  std::vector<ArrayView> arrays;
  addParts(arrays, "T.", t, m_T);
  addParts(arrays, "WT.", w, m_WT);
  std::vector<std::uint32_t> lowGroups;
  std::vector<std::uint64_t> lowRows, lowRanks;
  for (const LowRankBlocks::Block& b : m_WL.blocks()) {
    lowGroups.push_back(b.sampleGroup);
    lowGroups.push_back(b.nodeGroup);
    lowRows.push_back(b.rowBegin);
    lowRows.push_back(b.rowCount);
    lowRanks.push_back(b.rank);
  }
  arrays.push_back({"WL.block_groups", ArrayType::UInt32, lowGroups.data(), lowGroups.size()});
  arrays.push_back({"WL.block_rows", ArrayType::UInt64, lowRows.data(), lowRows.size()});
  arrays.push_back({"WL.ranks", ArrayType::UInt64, lowRanks.data(), lowRanks.size()});
  arrays.push_back({"WL.basis", ArrayType::Float32, m_WL.basis().data(), m_WL.basis().size()});
  arrays.push_back({"WL.coefficients", ArrayType::Float32, m_WL.coefficients().data(),
                    m_WL.coefficients().size()});
  arrays.push_back({"node_order", ArrayType::UInt32, m_nodeOrder.data(), m_nodeOrder.size()});
  arrays.push_back({"stats", ArrayType::Float64, stats.data(), stats.size()});
  writeOperatorFile(path, k, arrays);
}

std::optional<TransportOperator> TransportOperator::load(
    const std::filesystem::path& path, const RadiosityModel& model,
    std::vector<GatherPoint> samples, CandidateSet candidates, CandidateLuminaire luminaire,
    const OperatorSettings& settings, std::string& reason) {
  const std::uint64_t k = key(model, samples, candidates, luminaire, settings);
  const std::optional<OperatorFile> file = OperatorFile::open(path, k, reason);
  if (!file) return std::nullopt;
  TransportOperator op;
  op.m_model = &model;
  op.m_samples = std::move(samples);
  op.m_candidates = std::move(candidates);
  op.m_luminaire = std::move(luminaire);
  op.m_settings = settings;
  try {
    op.m_T = readParts(*file, "T.");
    op.m_WT = readParts(*file, "WT.");
    const auto order = file->array<std::uint32_t>("node_order");
    const auto stats = file->array<double>("stats");
    const std::size_t nodes = model.hierarchy().nodes().size();
    if (order.size() != nodes || stats.size() != 9 || op.m_T.rows() != op.m_samples.size() ||
        op.m_T.cols() != op.m_candidates.size() || op.m_WT.cols() != nodes ||
        op.m_WT.rows() != op.m_samples.size()) {
      reason = "sizes do not match the model";
      return std::nullopt;
    }
    {
      const auto lowGroups = file->array<std::uint32_t>("WL.block_groups");
      const auto lowRows = file->array<std::uint64_t>("WL.block_rows");
      const auto lowRanks = file->array<std::uint64_t>("WL.ranks");
      if (lowGroups.size() != 2 * lowRanks.size() || lowRows.size() != 2 * lowRanks.size())
        throw Error(path.string(), "low-rank block table sizes differ");
      std::vector<LowRankBlocks::Block> blocks;
      for (std::size_t i = 0; i < lowRanks.size(); ++i) {
        LowRankBlocks::Block b;
        b.sampleGroup = lowGroups[2 * i];
        b.nodeGroup = lowGroups[2 * i + 1];
        b.rowBegin = lowRows[2 * i];
        b.rowCount = lowRows[2 * i + 1];
        b.rank = lowRanks[i];
        blocks.push_back(b);
      }
      const auto basis = file->array<float>("WL.basis");
      const auto coefficients = file->array<float>("WL.coefficients");
      op.m_WL =
          LowRankBlocks::fromParts(op.m_WT.rowStart(), op.m_WT.colStart(), std::move(blocks),
                                   std::vector<float>(basis.begin(), basis.end()),
                                   std::vector<float>(coefficients.begin(), coefficients.end()));
    }
    op.m_nodeOrder.assign(order.begin(), order.end());
    op.m_nodeRow.assign(nodes, 0);
    for (std::uint32_t r = 0; r < nodes; ++r) {
      if (op.m_nodeOrder[r] >= nodes) {
        reason = "node order out of range";
        return std::nullopt;
      }
      op.m_nodeRow[op.m_nodeOrder[r]] = r;
    }
    const std::size_t groups = op.m_T.groups();
    op.m_interact = interactingGroups(model, groups);
    // Every pair of interacting, non-empty groups is in exactly one of W's two stores.
    if (op.m_WT.groups() != groups) {
      reason = "importance groups do not match the model";
      return std::nullopt;
    }
    std::vector<std::vector<char>> low(groups, std::vector<char>(groups, 0));
    for (const LowRankBlocks::Block& b : op.m_WL.blocks()) low[b.sampleGroup][b.nodeGroup] = 1;
    for (std::size_t gs = 0; gs < groups; ++gs)
      for (std::size_t gq = 0; gq < groups; ++gq) {
        const bool empty = op.m_WT.rowStart()[gs + 1] == op.m_WT.rowStart()[gs] ||
                           op.m_WT.colStart()[gq + 1] == op.m_WT.colStart()[gq];
        const int held = (op.m_WT.stores(gs, gq) ? 1 : 0) + low[gs][gq];
        if (held != (op.m_interact[gs][gq] && !empty ? 1 : 0) ||
            (low[gs][gq] && settings.importanceTolerance <= 0)) {
          reason = "importance blocks do not match the rooms";
          return std::nullopt;
        }
      }
    op.m_stats.lightLinks = static_cast<std::uint64_t>(stats[0]);
    op.m_stats.droppedImportance = stats[1];
    op.m_stats.importanceIterations = static_cast<int>(stats[2]);
    op.m_stats.leavingImportance = stats[4];
    op.m_stats.leavingImportanceMost = stats[5];
    op.m_stats.neighbourhoodRoomsMean = stats[6];
    op.m_stats.neighbourhoodRoomsMost = static_cast<std::size_t>(stats[7]);
    op.m_stats.neighbourhoodBound = settings.neighbourhoodBound;
    op.m_stats.leavingStoredMost = stats[8];
  } catch (const Error& e) {
    reason = e.what();
    return std::nullopt;
  }
  op.fillStats();
  op.indexCandidates();
  return op;
}

}  // namespace luxplan::transport
