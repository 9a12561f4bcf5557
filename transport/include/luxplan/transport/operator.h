// SPDX-License-Identifier: MIT
// The transport operator of inverse design: for every candidate luminaire position its
// illuminance at every goal sample, T = D + Wᵀ L (Gkaravelis et al. 2015's light-transport
// vectors, here by hierarchical radiosity and visibility rays):
//   D  (samples × candidates) the direct light, one visibility ray per pair, exactly as
//      directIlluminance() computes it for a luminaire at the candidate;
//   L  (nodes × candidates) each candidate's direct irradiance on hierarchy nodes, from
//      light-to-node links refined by solid angle, with visibility;
//   W  (nodes × samples) each sample's importance: E_indirect(s) = Σ_q W(q, s) L(q), solved
//      for all samples by the adjoint of the radiosity solve over the same links. By
//      reciprocity (A_p F_pq = A_q F_qp) the adjoint is the forward solve itself with the
//      sample's gather weights, divided by node area and pushed to the patches, as its direct
//      light: W(q, s) = A_q B'_q(s) (docs/radiosity.md derives it).
// Light stays within a room and its neighbours (RadiosityModel::roomsMayInteract), so T and W
// are stored in blocks for the pairs of rooms that interact: memory follows the rooms, not
// samples × candidates. T is dense in its blocks, and so is W within a room of few samples; W's
// blocks between two rooms (importance that crossed an opening) and within a room of many
// samples (a corridor) are of low rank, kept per cluster of nodes as a basis and per-sample
// coefficients to an explicit relative tolerance (OperatorSettings::importanceTolerance).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "luxplan/core/aside_file.h"
#include "luxplan/core/progress.h"
#include "luxplan/core/scene.h"
#include "luxplan/transport/candidates.h"
#include "luxplan/transport/low_rank_blocks.h"
#include "luxplan/transport/radiosity.h"

namespace luxplan::transport {

/// A matrix whose rows and columns are grouped (by room, group 0 holding what has no room) and
/// of which only the blocks of interacting groups are stored, each dense and column-major.
class BlockMatrix {
 public:
  BlockMatrix() = default;
  /// `rowStart`/`colStart`: group g owns rows [rowStart[g], rowStart[g+1]); both have
  /// groups + 1 entries. `stored(gr, gc)` says which blocks exist (zero elsewhere).
  BlockMatrix(std::vector<std::size_t> rowStart, std::vector<std::size_t> colStart,
              const std::vector<std::vector<char>>& stored);

  std::size_t rows() const { return m_rowStart.back(); }
  std::size_t cols() const { return m_colStart.back(); }
  std::size_t groups() const { return m_rowStart.size() - 1; }
  std::size_t storedEntries() const { return m_data.size(); }
  std::size_t rowGroupOf(std::size_t row) const;
  std::size_t colGroupOf(std::size_t col) const;
  const std::vector<std::size_t>& rowStart() const { return m_rowStart; }
  const std::vector<std::size_t>& colStart() const { return m_colStart; }

  /// Calls f(first row, values, count) for each stored block of column `col` (its values are
  /// contiguous: blocks are column-major).
  template <class F>
  void forEachSegment(std::size_t col, F&& f) const {
    const std::size_t gc = colGroupOf(col);
    const std::size_t local = col - m_colStart[gc];
    for (std::size_t gr = 0; gr < groups(); ++gr) {
      const std::int64_t b = m_blockOf[gr][gc];
      if (b < 0) continue;
      const std::size_t rows = m_rowStart[gr + 1] - m_rowStart[gr];
      f(m_rowStart[gr],
        static_cast<const float*>(m_data.data() + m_blocks[static_cast<std::size_t>(b)].offset +
                                  local * rows),
        rows);
    }
  }
  template <class F>
  void forEachSegment(std::size_t col, F&& f) {
    const std::size_t gc = colGroupOf(col);
    const std::size_t local = col - m_colStart[gc];
    for (std::size_t gr = 0; gr < groups(); ++gr) {
      const std::int64_t b = m_blockOf[gr][gc];
      if (b < 0) continue;
      const std::size_t rows = m_rowStart[gr + 1] - m_rowStart[gr];
      f(m_rowStart[gr], m_data.data() + m_blocks[static_cast<std::size_t>(b)].offset + local * rows,
        rows);
    }
  }
  /// The stored block (row group, column group), column-major, or nullptr.
  float* block(std::size_t rowGroup, std::size_t colGroup);
  bool stores(std::size_t rowGroup, std::size_t colGroup) const {
    return m_blockOf[rowGroup][colGroup] >= 0;
  }
  /// The whole column as a dense vector (zero outside stored blocks).
  Eigen::VectorXd denseColumn(std::size_t col) const;
  /// y = M x.
  Eigen::VectorXd multiply(const Eigen::VectorXd& x) const;
  /// Dense copy, for tests and small problems.
  Eigen::MatrixXd dense() const;

  /// Raw storage for the cache file.
  const std::vector<float>& data() const { return m_data; }
  std::vector<float>& data() { return m_data; }
  /// Blocks as (row group, col group, offset into data()), in storage order.
  struct Block {
    std::uint32_t rowGroup = 0, colGroup = 0;
    std::uint64_t offset = 0;
  };
  const std::vector<Block>& blocks() const { return m_blocks; }
  /// Rebuilds from raw storage (as written by the cache); throws luxplan::Error when the parts
  /// do not fit together.
  static BlockMatrix fromParts(std::vector<std::size_t> rowStart, std::vector<std::size_t> colStart,
                               std::vector<Block> blocks, std::vector<float> data);

 private:
  std::vector<std::size_t> m_rowStart, m_colStart;
  std::vector<Block> m_blocks;  // sorted by (colGroup, rowGroup)
  std::vector<std::vector<std::int64_t>>
      m_blockOf;  // [rowGroup][colGroup] → index into m_blocks or −1
  std::vector<float> m_data;
};

struct OperatorSettings {
  /// A light-to-node link is accepted when the node subtends at most this solid angle (sr)
  /// from the candidate; 0 takes every patch separately, with the four points per patch that
  /// patchDirectIrradiance() uses (then an operator column equals a forward solve).
  double solidAngle = 0.02;
  int nodePoints = 4;     ///< irradiance points (one ray each) on an accepted node above a patch
  int batchSamples = 32;  ///< right-hand sides per importance solve
  /// Importance between two rooms, and within a room of many samples, is kept to this relative
  /// tolerance: each sample's importance on a cluster of nodes is projected on a low-rank basis
  /// of that block, with a residual of at most this share of its norm there (area-weighted L²
  /// of the adjoint radiosity). 0 keeps all of W dense.
  double importanceTolerance = 3e-4;
  /// Each batch of samples has its importance solved on its room's neighbourhood: the rooms
  /// it is stored on (the room and the rooms that exchange light with it), grown by the rooms
  /// that receive the most of what leaves them, until what leaves each stored room in one
  /// bounce is at most this share of that room's own importance (Σ A|B'|, for every sample;
  /// a room of less than 1e-3 of the sample's importance counted as 1e-3); outside it is
  /// absorbed. 0 solves every batch on the whole model.
  double neighbourhoodBound = 3e-5;
};

/// Sizes, work and time of an operator build.
struct OperatorStats {
  std::size_t samples = 0, candidates = 0, nodes = 0;
  std::size_t storedEntries = 0;      ///< of T
  std::size_t importanceEntries = 0;  ///< of W: dense blocks, bases and coefficients
  std::size_t denseImportanceEntries =
      0;  ///< of W's dense blocks (rooms of few samples, or all at tolerance 0)
  std::size_t lowRankBlocks = 0;  ///< blocks of W kept at low rank (a sample room × a node cluster)
  std::size_t lowRankTotal = 0;   ///< Σ of their ranks
  std::size_t lowRankMost = 0;    ///< largest of their ranks
  std::size_t lowRankFullEntries = 0;  ///< what those blocks would hold dense
  double importanceTolerance = 0;  ///< OperatorSettings::importanceTolerance they were built with
  std::size_t memoryBytes = 0;     ///< T and W
  std::uint64_t directRays = 0, lightLinkRays = 0, gatherRays = 0;
  std::uint64_t lightLinks = 0;  ///< accepted light-to-node links, all candidates
  double droppedImportance = 0;  ///< share of Σ|W| outside the stored blocks (leaving included)
  double leavingImportance = 0;  ///< share of Σ|W| that left the samples' neighbourhoods
  double leavingImportanceMost = 0;  ///< largest share that left one sample's neighbourhood
  double leavingStoredMost = 0;   ///< largest share that left a stored room of one sample (≤ the
                                  ///< bound unless growth stopped)
  double neighbourhoodBound = 0;  ///< OperatorSettings::neighbourhoodBound it was built with
  double neighbourhoodRoomsMean = 0;       ///< rooms per batch's neighbourhood, mean over batches
  std::size_t neighbourhoodRoomsMost = 0;  ///< and the most
  int importanceIterations = 0;            ///< most sweeps of any batch
  double gatherSeconds = 0, importanceSeconds = 0, directSeconds = 0, lightLinkSeconds = 0,
         productSeconds = 0;
  double totalSeconds = 0;
};

/// The luminaire placed at every candidate: its photometry, aim and spin (its position is
/// ignored).
struct CandidateLuminaire {
  std::shared_ptr<const photometry::Photometry> photometry;
  Vec3 aim = Vec3(0, 0, -1);
  double spinDeg = 0;
  std::string source;  ///< where the photometry came from, for reports
  Luminaire at(const Vec3& position) const;
};

class TransportOperator {
 public:
  /// Builds T for `samples` (sorted by room; room −1 last or first, any order within) and
  /// `candidates`. `model` (with its caster) must outlive the operator for evaluate().
  /// Parallel (TBB); throws Cancelled.
  TransportOperator(const RadiosityModel& model, std::vector<GatherPoint> samples,
                    CandidateSet candidates, CandidateLuminaire luminaire,
                    const OperatorSettings& settings, Progress& progress);

  const BlockMatrix& matrix() const { return m_T; }
  const std::vector<GatherPoint>& samples() const { return m_samples; }
  const CandidateSet& candidates() const { return m_candidates; }
  const OperatorStats& stats() const { return m_stats; }
  const OperatorSettings& settings() const { return m_settings; }

  /// Illuminance at every sample (lx) from candidate emittances `x` (1 = the candidate
  /// luminaire's own output): T x.
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const { return m_T.multiply(x); }

  /// Columns for luminaires at arbitrary `positions` (not on the grid; their room is the one
  /// whose volume contains them, or the nearest candidate's): direct exact, indirect from
  /// their light-to-node links and W. samples × positions. A position exactly at a candidate
  /// takes its column of T, which was computed so (stored in single precision).
  Eigen::MatrixXd evaluate(std::span<const Vec3> positions) const {
    return evaluate(positions, 0, m_samples.size());
  }
  /// The rows of samples [first, last) alone: (last − first) × positions, what a room's
  /// refinement evaluates at every step (its samples are consecutive).
  Eigen::MatrixXd evaluate(std::span<const Vec3> positions, std::size_t first,
                           std::size_t last) const;
  /// The direct part alone, for tests.
  Eigen::MatrixXd evaluateDirect(std::span<const Vec3> positions) const {
    return evaluateDirect(positions, 0, m_samples.size());
  }
  Eigen::MatrixXd evaluateDirect(std::span<const Vec3> positions, std::size_t first,
                                 std::size_t last) const;

  /// The room of a luminaire at `position`: that of the nearest candidate (candidates cover
  /// every room's free volume), the first in candidate order among equally near ones.
  std::int32_t roomOf(const Vec3& position) const;

  /// Importance W(q, s) of every node q for sample `s` (dense, zero outside stored blocks).
  Eigen::VectorXd importance(std::size_t s) const;

  /// Sets W aside: writes it to an unnamed temporary file in `directory` (kept while the
  /// operator lives, so that it is written once; gone when the process ends, however it ends)
  /// and frees its memory, for work that needs T alone while it needs much memory of its own
  /// (a design's forward analyses: W is most of the operator, 1.12 GB of the 100-room
  /// building's). bringImportanceBack() reads it again, bit for bit. Meanwhile evaluate(),
  /// importance() and save() must not be called (they check). Returns false and keeps W,
  /// saying why in `reason`, when the file cannot be written.
  bool setImportanceAside(const std::filesystem::path& directory, std::string& reason);
  /// Throws luxplan::Error when what was set aside cannot be read back.
  void bringImportanceBack();
  bool importanceAside() const { return m_aside.out; }
  /// Bytes of W (dense blocks, bases and coefficients) in memory.
  std::size_t importanceBytes() const;

  /// Writes T, W and the inputs' key to `path` (atomically); loads them back. load() returns
  /// nullopt with `reason` when the file is absent, corrupt or for other inputs.
  void save(const std::filesystem::path& path) const;
  static std::optional<TransportOperator> load(
      const std::filesystem::path& path, const RadiosityModel& model,
      std::vector<GatherPoint> samples, CandidateSet candidates, CandidateLuminaire luminaire,
      const OperatorSettings& settings, std::string& reason);
  /// Hash of everything T depends on: geometry, materials, rooms, radiosity and operator
  /// settings, samples, candidates, photometry, aim.
  static std::uint64_t key(const RadiosityModel& model, std::span<const GatherPoint> samples,
                           const CandidateSet& candidates, const CandidateLuminaire& luminaire,
                           const OperatorSettings& settings);

 private:
  TransportOperator() = default;
  /// Room group of a node, sample or candidate: room + 1, 0 for none.
  std::size_t nodeGroup(std::uint32_t node) const;
  /// Light-to-node links of a luminaire: (node, mean direct irradiance on it in lx).
  /// `nodePoints`, when given: every node's OperatorSettings::nodePoints sample points, node by
  /// node (what Hierarchy::samplePoints gives; T's columns ask for them millions of times).
  void lightLinks(const Luminaire& luminaire, std::int32_t room,
                  std::vector<std::pair<std::uint32_t, double>>& links, std::uint64_t& rays,
                  std::span<const Vec3> nodePoints = {}) const;
  /// Adds Σ_q W(q, ·) L(q) over `links` into `column`: rows of samples [first, first + size).
  void addIndirect(const std::vector<std::pair<std::uint32_t, double>>& links,
                   Eigen::Ref<Eigen::VectorXd> column, std::size_t first = 0) const;
  void buildImportance(Progress& progress);
  void fillStats();
  void indexCandidates();
  /// The candidate at exactly `position`, if one is there.
  std::optional<std::size_t> candidateAt(const Vec3& position) const;

  const RadiosityModel* m_model = nullptr;
  std::vector<GatherPoint> m_samples;
  CandidateSet m_candidates;
  CandidateLuminaire m_luminaire;
  OperatorSettings m_settings;
  std::vector<std::uint32_t> m_nodeOrder;     // nodes sorted by group
  std::vector<std::uint32_t> m_nodeRow;       // node → row of W
  std::vector<std::vector<char>> m_interact;  // [group][group]
  BlockMatrix m_WT;  // Wᵀ: samples × nodes (in m_nodeOrder), so a node's importance is a column
  LowRankBlocks m_WL;  // W's blocks between two rooms (absent from m_WT) unless the tolerance is 0
  BlockMatrix m_T;     // samples × candidates, lx per candidate at its own output
  std::vector<std::uint32_t> m_candidateOrder;  // candidates by position (x, then y, then z)
  OperatorStats m_stats;
  // W once set aside: the file (kept, W does not change), the lengths of the arrays it holds in
  // the order written, and whether W is out of memory now.
  struct Aside {
    AsideFile file;
    std::size_t dense = 0, basis = 0, coefficients = 0;
    bool out = false;
  };
  Aside m_aside;
};

/// Columns at positions near candidates, over the samples [first, last), for a search that
/// evaluates many layouts around candidate cells (a room's Nelder–Mead refinement, which moves
/// each light within a cell of where the annealing put it). The direct light is computed as
/// TransportOperator::evaluate() does; the interreflected light is interpolated between the
/// interreflected parts (the column of T less its direct light) of the candidates at the
/// corners of the position's cell (CandidateLattice), each computed once and kept. A
/// position whose corners are not all candidates of its room, beside a wall or furniture, is
/// evaluated in full. The interreflected light varies slowly with a light's position: its
/// light-to-node links, which evaluate() casts for it, were nine tenths of the refinement's
/// time (docs/operator.md, "Evaluating a layout"). One per search: not thread-safe.
class NearCandidateColumns {
 public:
  NearCandidateColumns(const TransportOperator& op, std::size_t first, std::size_t last);

  /// (last − first) × positions.
  Eigen::MatrixXd evaluate(std::span<const Vec3> positions);
  std::size_t interpolated() const { return m_interpolated; }  ///< columns interpolated so far
  std::size_t computed() const { return m_computed; }          ///< columns evaluated in full

 private:
  const Eigen::VectorXd& indirectOf(std::size_t candidate);

  const TransportOperator* m_op;
  std::size_t m_first, m_last;
  CandidateLattice m_lattice;
  std::vector<std::optional<Eigen::VectorXd>> m_indirect;  // per candidate, once computed
  std::vector<CandidateLattice::Corner> m_corners;
  std::size_t m_interpolated = 0, m_computed = 0;
};

}  // namespace luxplan::transport
