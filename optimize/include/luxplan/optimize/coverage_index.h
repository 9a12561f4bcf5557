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
  int trees = 4;     ///< FLANN: randomised k-d trees
  int checks = 128;  ///< FLANN: leaves visited per query (accuracy against speed)
};

/// Normalised columns of a (samples × candidates) matrix and nearest-neighbour queries.
class CoverageIndex {
 public:
  /// `columns` is samples × candidates (float); zero columns are never returned.
  CoverageIndex(const Eigen::MatrixXf& columns, const IndexSettings& settings);
  ~CoverageIndex();
  CoverageIndex(CoverageIndex&&) noexcept;
  CoverageIndex& operator=(CoverageIndex&&) noexcept;

  /// Indices of the `k` candidates whose coverage vectors are nearest (Euclidean) to
  /// `residual` / ‖residual‖, nearest first. Thread-safe. Empty when the residual is zero.
  std::vector<std::uint32_t> nearest(const Eigen::VectorXf& residual, int k) const;

  std::size_t size() const;          ///< candidates
  std::size_t dimension() const;     ///< samples
  IndexKind kind() const;
  double buildSeconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

/// Recall of `approximate` against `exact`: the mean over queries of |A ∩ E| / |E| for the k
/// nearest.
double recallAt(const CoverageIndex& approximate, const CoverageIndex& exact,
                const std::vector<Eigen::VectorXf>& queries, int k);

}  // namespace luxplan::optimize
