// SPDX-License-Identifier: MIT
// Coverage index: normalised operator columns, searched by brute force or by FLANN k-d trees.
#include "luxplan/optimize/coverage_index.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <flann/flann.hpp>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>
#include <unordered_set>

#include "luxplan/core/check.h"

namespace luxplan::optimize {

namespace {

// Brute force splits the matrix–vector product over TBB tasks of about kEntriesPerTask stored
// entries once the matrix has kParallelEntries. Best of 30 on the 2 shared cores this was
// written on, with other jobs running, so the split gained only while the second core was free:
// 3000 × 30000 (memory-bound) 26–27 ms serial against 19–28 ms split; 225 × 29000 0.92–1.04
// against 0.48–0.65 ms; 3000 × 1000 0.40 against 0.20–0.42 ms. Never measurably slower above
// 1 M entries; below (225 × 2500: 0.07 ms) it gained nothing.
constexpr Eigen::Index kParallelEntries = Eigen::Index{1} << 20;
constexpr Eigen::Index kEntriesPerTask = Eigen::Index{1} << 18;

}  // namespace

struct CoverageIndex::Impl {
  IndexSettings settings;
  std::size_t candidates = 0;
  std::size_t samples = 0;
  // samples × stored: column i is the unit coverage vector of candidate candidateOf[i]. Column-
  // major, so the same memory is FLANN's row-major (stored × samples) dataset; FLANN keeps
  // pointers into it, so it lives as long as the index and never moves.
  Eigen::MatrixXf coverage;
  std::vector<std::uint32_t> candidateOf;
  std::unique_ptr<flann::Index<flann::L2<float>>> flannIndex;
  double buildSeconds = 0;

  std::vector<std::uint32_t> exactNearest(const Eigen::VectorXf& query, std::size_t k) const;
  std::vector<std::uint32_t> flannNearest(Eigen::VectorXf& query, std::size_t k) const;
};

CoverageIndex::CoverageIndex(const Eigen::MatrixXf& columns, const IndexSettings& settings)
    : m_impl(std::make_unique<Impl>()) {
  const auto start = std::chrono::steady_clock::now();
  LUXPLAN_CHECK_GE(settings.trees, 1);
  LUXPLAN_CHECK_GE(settings.checks, 1);
  if (settings.kmeans) LUXPLAN_CHECK_GE(settings.branching, 2);
  LUXPLAN_CHECK_LE(columns.cols(), Eigen::Index{std::numeric_limits<std::uint32_t>::max()});
  LUXPLAN_CHECK_MSG(columns.allFinite(), "CoverageIndex: the operator has a non-finite entry");

  Impl& impl = *m_impl;
  impl.settings = settings;
  impl.candidates = static_cast<std::size_t>(columns.cols());
  impl.samples = static_cast<std::size_t>(columns.rows());

  // Norms in double: unit-emittance irradiance can be small enough for float squares to underflow.
  std::vector<double> norms(impl.candidates);
  for (Eigen::Index j = 0; j < columns.cols(); ++j) {
    norms[j] = columns.col(j).cast<double>().norm();
    if (norms[j] > 0) impl.candidateOf.push_back(static_cast<std::uint32_t>(j));
  }
  impl.coverage.resize(columns.rows(), static_cast<Eigen::Index>(impl.candidateOf.size()));
  for (std::size_t i = 0; i < impl.candidateOf.size(); ++i) {
    const std::uint32_t j = impl.candidateOf[i];
    impl.coverage.col(static_cast<Eigen::Index>(i)) =
        (columns.col(j).cast<double>() / norms[j]).cast<float>();
  }

  // FLANN needs at least one point and one dimension; with none, every query is empty anyway.
  if (settings.kind == IndexKind::Flann && impl.coverage.size() > 0) {
    const flann::Matrix<float> dataset(impl.coverage.data(), impl.candidateOf.size(), impl.samples);
    if (settings.kmeans) {
      // FLANN's hierarchical k-means tree with k-means++ centres draws from std::rand only, so a
      // fixed seed makes it reproducible (its randomised k-d trees shuffle with
      // std::random_device and cannot be seeded). std::rand is one sequence for the process:
      // indices built at once on several threads (one per room) would interleave their draws,
      // so seeding and building hold a lock.
      static std::mutex randomSequence;
      const std::lock_guard lock(randomSequence);
      flann::seed_random(settings.seed);
      impl.flannIndex = std::make_unique<flann::Index<flann::L2<float>>>(
          dataset, flann::KMeansIndexParams(settings.branching, 11, flann::FLANN_CENTERS_KMEANSPP));
      impl.flannIndex->buildIndex();
    } else {
      impl.flannIndex = std::make_unique<flann::Index<flann::L2<float>>>(
          dataset, flann::KDTreeIndexParams(settings.trees));
      impl.flannIndex->buildIndex();
    }
  }
  impl.buildSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

CoverageIndex::~CoverageIndex() = default;
CoverageIndex::CoverageIndex(CoverageIndex&&) noexcept = default;
CoverageIndex& CoverageIndex::operator=(CoverageIndex&&) noexcept = default;

std::vector<std::uint32_t> CoverageIndex::Impl::exactNearest(const Eigen::VectorXf& query,
                                                             std::size_t k) const {
  // On unit vectors ‖f − q‖² = 2 − 2 f·q: the nearest are the largest dot products.
  const Eigen::Index stored = coverage.cols();
  Eigen::VectorXf dots(stored);
  if (coverage.size() >= kParallelEntries) {
    const Eigen::Index grain = std::max<Eigen::Index>(64, kEntriesPerTask / coverage.rows());
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, stored, grain),
                      [&](const tbb::blocked_range<Eigen::Index>& r) {
                        const Eigen::Index n = r.end() - r.begin();
                        dots.segment(r.begin(), n).noalias() =
                            coverage.middleCols(r.begin(), n).transpose() * query;
                      });
  } else {
    dots.noalias() = coverage.transpose() * query;
  }
  std::vector<std::uint32_t> order(static_cast<std::size_t>(stored));
  std::iota(order.begin(), order.end(), 0u);
  // Ties go to the lower candidate index, so results do not depend on the sort.
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(),
                    [&](std::uint32_t a, std::uint32_t b) {
                      return dots[a] > dots[b] || (dots[a] == dots[b] && a < b);
                    });
  order.resize(k);
  for (std::uint32_t& i : order) i = candidateOf[i];
  return order;
}

std::vector<std::uint32_t> CoverageIndex::Impl::flannNearest(Eigen::VectorXf& query,
                                                             std::size_t k) const {
  // knnSearch on a built k-d tree index is const and keeps its search state (heap, visited
  // bitset, result set) on the stack of the call, so concurrent queries with their own buffers
  // are safe. cores = 1 keeps FLANN's OpenMP path (not compiled in here) out of it.
  flann::SearchParams params(settings.checks);
  params.cores = 1;
  std::vector<std::size_t> found(k);
  std::vector<float> distances(k);
  const flann::Matrix<float> queries(query.data(), 1, samples);
  flann::Matrix<std::size_t> indices(found.data(), 1, k);
  flann::Matrix<float> dists(distances.data(), 1, k);
  const int count = flannIndex->knnSearch(queries, indices, dists, k, params);
  std::vector<std::uint32_t> result;
  result.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) result.push_back(candidateOf[found[static_cast<std::size_t>(i)]]);
  return result;
}

std::vector<std::uint32_t> CoverageIndex::nearest(const Eigen::VectorXf& residual, int k) const {
  const Impl& impl = *m_impl;
  LUXPLAN_CHECK_EQ(static_cast<std::size_t>(residual.size()), impl.samples);
  LUXPLAN_CHECK_GE(k, 0);
  const double norm = residual.cast<double>().norm();
  LUXPLAN_CHECK_MSG(std::isfinite(norm),
                    "CoverageIndex::nearest: the residual has a non-finite entry");
  const std::size_t count = std::min(static_cast<std::size_t>(k), impl.candidateOf.size());
  if (norm == 0 || count == 0) return {};
  Eigen::VectorXf query = (residual.cast<double>() / norm).cast<float>();
  return impl.flannIndex ? impl.flannNearest(query, count) : impl.exactNearest(query, count);
}

std::size_t CoverageIndex::size() const { return m_impl->candidates; }
std::size_t CoverageIndex::dimension() const { return m_impl->samples; }
IndexKind CoverageIndex::kind() const { return m_impl->settings.kind; }
double CoverageIndex::buildSeconds() const { return m_impl->buildSeconds; }

double recallAt(const CoverageIndex& approximate, const CoverageIndex& exact,
                const std::vector<Eigen::VectorXf>& queries, int k) {
  LUXPLAN_CHECK_EQ(approximate.size(), exact.size());
  LUXPLAN_CHECK_EQ(approximate.dimension(), exact.dimension());
  double sum = 0;
  int counted = 0;
  for (const Eigen::VectorXf& query : queries) {
    const std::vector<std::uint32_t> truth = exact.nearest(query, k);
    if (truth.empty()) continue;
    const std::vector<std::uint32_t> found = approximate.nearest(query, k);
    const std::unordered_set<std::uint32_t> truthSet(truth.begin(), truth.end());
    const auto hits = std::count_if(found.begin(), found.end(),
                                    [&](std::uint32_t i) { return truthSet.count(i) > 0; });
    sum += static_cast<double>(hits) / static_cast<double>(truth.size());
    ++counted;
  }
  return counted > 0 ? sum / counted : 1.0;
}

}  // namespace luxplan::optimize
