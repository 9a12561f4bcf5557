// SPDX-License-Identifier: MIT
// The coverage index of inverse design (Gkaravelis et al. 2015, §4.2): the normalised operator
// columns (coverage vectors f_j = T_j / ‖T_j‖) in a nearest-neighbour index, queried with a
// normalised residual to find candidates whose light falls where light is missing.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace luxplan::optimize {

enum class IndexKind : std::uint8_t {
  Exact,  ///< brute force over all normalised columns (exact; fast at small sizes)
  Flann,  ///< FLANN randomised k-d trees (approximate)
};

struct IndexSettings {
  IndexKind kind = IndexKind::Flann;
  /// FLANN: a hierarchical k-means tree (reproducible with `seed`) instead of randomised k-d
  /// trees (not reproducible: FLANN seeds their shuffles from std::random_device).
  bool kmeans = true;
  int branching = 16;  ///< FLANN k-means: branching factor
  unsigned seed = 1;   ///< FLANN k-means: seed of its k-means++ centres
  int trees = 4;       ///< FLANN: randomised k-d trees (≥ 1)
  int checks = 128;    ///< FLANN: leaves visited per query (≥ 1; accuracy against speed)
};

/// Normalised columns of a (samples × candidates) matrix and nearest-neighbour queries.
/// Coverage vectors are unit vectors, so the units of the operator (lx per unit emittance) drop
/// out. The index keeps its own float copy of the normalised non-zero columns (memory about
/// samples × non-zero candidates × 4 bytes). A moved-from index may only be destroyed or assigned.
class CoverageIndex {
 public:
  /// `columns` is samples × candidates (float, the operator T); zero columns are never returned.
  /// Flann builds its trees with FLANN's own random numbers (std::random_device), so two indices
  /// over the same columns may answer an approximate query differently; Exact is deterministic.
  /// A non-finite entry, trees < 1 or checks < 1 fails a check (core/check.h).
  CoverageIndex(const Eigen::MatrixXf& columns, const IndexSettings& settings);
  ~CoverageIndex();
  CoverageIndex(CoverageIndex&&) noexcept;
  CoverageIndex& operator=(CoverageIndex&&) noexcept;

  /// Indices (columns of T) of the `k` candidates whose coverage vectors are nearest (Euclidean)
  /// to `residual` / ‖residual‖, nearest first; fewer when fewer columns are non-zero. Exact
  /// breaks ties by the lower index. Thread-safe: concurrent calls on one index are allowed.
  /// Empty when the residual is zero or k is 0. A residual without dimension() entries or with a
  /// non-finite entry, or a negative k, fails a check.
  std::vector<std::uint32_t> nearest(const Eigen::VectorXf& residual, int k) const;

  std::size_t size() const;       ///< candidates (columns of T, zero ones included)
  std::size_t dimension() const;  ///< samples (rows of T)
  IndexKind kind() const;
  /// Wall-clock time of the constructor in s: normalisation, plus the k-d trees for Flann.
  double buildSeconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

/// Recall of `approximate` against `exact`: the mean over queries of |A ∩ E| / |E| for the k
/// nearest, in [0, 1]. Queries for which `exact` returns nothing (zero residual) are left out;
/// 1 when no query is left. A tie at the k-th distance counts a tied alternative as a miss.
/// The two indices must agree in size() and dimension() (checked).
double recallAt(const CoverageIndex& approximate, const CoverageIndex& exact,
                const std::vector<Eigen::VectorXf>& queries, int k);

}  // namespace luxplan::optimize
