// SPDX-License-Identifier: MIT
// Coverage index: brute force against a naive reference, FLANN recall against brute force.
#include "luxplan/optimize/coverage_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../check_failure.h"

namespace luxplan::optimize {
namespace {

using luxplan::testing::kCheckFailed;

Eigen::MatrixXf uniformColumns(int samples, int candidates, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Eigen::MatrixXf m(samples, candidates);
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = u(rng);
  return m;
}

// Shaped like a transport operator over a plan of rooms on a grid (4 m × 4 m each): every
// sample lies in one room; a candidate lights the samples of its own room by the cosine law
// h / r³ from 2 m above the work plane, a uniform interreflected share, and, through a door to
// half of the neighbouring rooms, 3 % of that. Everything else is zero.
struct OperatorLike {
  Eigen::MatrixXf columns;
  std::vector<int> roomOfSample;
  int rooms = 0;
};

OperatorLike operatorLike(int samples, int candidates, int rooms, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int roomsX = static_cast<int>(std::ceil(std::sqrt(rooms)));
  const double roomSize = 4.0, height = 2.0;
  auto origin = [&](int room) {
    return Eigen::Vector2d((room % roomsX) * roomSize, (room / roomsX) * roomSize);
  };
  std::vector<bool> door(static_cast<std::size_t>(rooms * rooms));
  for (int a = 0; a < rooms; ++a)
    for (int b = a + 1; b < rooms; ++b) {
      const bool adjacent = (b == a + 1 && b % roomsX != 0) || b == a + roomsX;
      door[a * rooms + b] = door[b * rooms + a] = adjacent && u(rng) < 0.5;
    }

  OperatorLike op;
  op.rooms = rooms;
  op.columns = Eigen::MatrixXf::Zero(samples, candidates);
  std::vector<Eigen::Vector2d> samplePoints(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    op.roomOfSample.push_back(i % rooms);
    samplePoints[i] = origin(i % rooms) + roomSize * Eigen::Vector2d(u(rng), u(rng));
  }
  for (int j = 0; j < candidates; ++j) {
    const int room = j % rooms;
    const Eigen::Vector2d light = origin(room) + roomSize * Eigen::Vector2d(u(rng), u(rng));
    const double indirect = 0.02 + 0.03 * u(rng);
    for (int i = 0; i < samples; ++i) {
      const int r = op.roomOfSample[i];
      if (r != room && !door[room * rooms + r]) continue;
      const double d2 = (samplePoints[i] - light).squaredNorm() + height * height;
      double e = height / (d2 * std::sqrt(d2)) + indirect;
      if (r != room) e *= 0.03;
      op.columns(i, j) = static_cast<float>(e);
    }
  }
  return op;
}

// Residuals of the kind annealing asks about: what a few lights leave out of a uniform goal, or
// the samples of one or two rooms that are missing light.
std::vector<Eigen::VectorXf> residualQueries(const OperatorLike& op, int count,
                                             std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::uniform_int_distribution<int> column(0, static_cast<int>(op.columns.cols()) - 1);
  std::uniform_int_distribution<int> room(0, op.rooms - 1);
  const Eigen::Index samples = op.columns.rows();
  std::vector<Eigen::VectorXf> queries;
  for (int q = 0; q < count; ++q) {
    Eigen::VectorXf r(samples);
    if (q % 2 == 0) {
      Eigen::VectorXf lit = Eigen::VectorXf::Zero(samples);
      const int lights = 1 + q % 5;
      for (int l = 0; l < lights; ++l) lit += (0.5f + u(rng)) * op.columns.col(column(rng));
      r = (Eigen::VectorXf::Constant(samples, lit.maxCoeff() * 0.8f) - lit).cwiseMax(0.0f);
    } else {
      const int a = room(rng), b = room(rng);
      for (Eigen::Index i = 0; i < samples; ++i)
        r[i] = (op.roomOfSample[i] == a || op.roomOfSample[i] == b) ? 0.5f + u(rng) : 0.0f;
    }
    queries.push_back(r);
  }
  return queries;
}

// Sorts every non-zero column by its Euclidean distance (in double) to the normalised query.
std::vector<std::uint32_t> naiveNearest(const Eigen::MatrixXf& columns,
                                        const Eigen::VectorXf& residual, int k) {
  const Eigen::VectorXd q = residual.cast<double>().normalized();
  std::vector<std::pair<double, std::uint32_t>> byDistance;
  for (Eigen::Index j = 0; j < columns.cols(); ++j) {
    const Eigen::VectorXd c = columns.col(j).cast<double>();
    if (c.norm() == 0) continue;
    byDistance.emplace_back((c / c.norm() - q).norm(), static_cast<std::uint32_t>(j));
  }
  std::sort(byDistance.begin(), byDistance.end());
  std::vector<std::uint32_t> result;
  for (std::size_t i = 0; i < byDistance.size() && static_cast<int>(i) < k; ++i)
    result.push_back(byDistance[i].second);
  return result;
}

IndexSettings flannSettings(bool kmeans, int checks) {
  IndexSettings s;
  s.kind = IndexKind::Flann;
  s.kmeans = kmeans;
  s.checks = checks;
  return s;
}

const IndexSettings kExact = [] {
  IndexSettings s;
  s.kind = IndexKind::Exact;
  return s;
}();
const IndexSettings kFlann = flannSettings(false, 128);

TEST(CoverageIndexExact, MatchesNaiveReference) {
  // Small (one matrix–vector product) and large (split over threads, above 4 M entries).
  for (const auto& [samples, candidates] : {std::pair{40, 600}, std::pair{600, 8000}}) {
    Eigen::MatrixXf columns = uniformColumns(samples, candidates, 7);
    for (int j = 0; j < candidates; j += 37) columns.col(j).setZero();
    const CoverageIndex index(columns, kExact);
    EXPECT_EQ(index.size(), static_cast<std::size_t>(candidates));
    EXPECT_EQ(index.dimension(), static_cast<std::size_t>(samples));
    EXPECT_EQ(index.kind(), IndexKind::Exact);
    std::mt19937 rng(11);
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (int q = 0; q < 20; ++q) {
      // Signed queries too: the index does not rely on non-negative data.
      Eigen::VectorXf residual(samples);
      for (Eigen::Index i = 0; i < residual.size(); ++i)
        residual[i] = q % 2 == 0 ? std::abs(n(rng)) : n(rng);
      for (int k : {1, 10, 50})
        EXPECT_EQ(index.nearest(residual, k), naiveNearest(columns, residual, k))
            << samples << " × " << candidates << ", query " << q << ", k " << k;
    }
  }
}

TEST(CoverageIndexExact, ScalingAColumnKeepsItsNeighbours) {
  const OperatorLike op = operatorLike(100, 800, 6, 3);
  Eigen::MatrixXf scaled = op.columns;
  scaled.col(17) *= 5.0f;
  for (Eigen::Index j = 100; j < scaled.cols(); j += 50) scaled.col(j) *= 1e-4f;  // dim lights
  const CoverageIndex original(op.columns, kExact), rescaled(scaled, kExact);
  for (const Eigen::VectorXf& residual : residualQueries(op, 40, 5))
    EXPECT_EQ(original.nearest(residual, 10), rescaled.nearest(residual, 10));
  // Scaling the query changes nothing either.
  const Eigen::VectorXf residual = residualQueries(op, 1, 9).front();
  EXPECT_EQ(original.nearest(residual, 10), original.nearest(1e3f * residual, 10));
  // A scaled column is still its own nearest neighbour.
  EXPECT_EQ(rescaled.nearest(op.columns.col(17), 1), std::vector<std::uint32_t>{17});
}

TEST(CoverageIndex, ZeroColumnsAreNeverReturned) {
  OperatorLike op = operatorLike(60, 300, 4, 13);
  const std::vector<Eigen::VectorXf> queries = residualQueries(op, 10, 17);
  for (Eigen::Index j = 0; j < op.columns.cols(); j += 3) op.columns.col(j).setZero();
  const std::size_t nonZero = 200;
  for (const IndexSettings& settings : {kExact, kFlann}) {
    const CoverageIndex index(op.columns, settings);
    EXPECT_EQ(index.size(), 300u);
    for (const Eigen::VectorXf& residual : queries) {
      // Asking for every candidate gets every non-zero one, once.
      std::vector<std::uint32_t> all = index.nearest(residual, 300);
      ASSERT_EQ(all.size(), nonZero);
      for (std::uint32_t j : all) EXPECT_NE(j % 3, 0u) << "zero column " << j;
      std::sort(all.begin(), all.end());
      EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end());
    }
  }
  const Eigen::MatrixXf dark = Eigen::MatrixXf::Zero(60, 50);
  for (const IndexSettings& settings : {kExact, kFlann})
    EXPECT_TRUE(CoverageIndex(dark, settings).nearest(Eigen::VectorXf::Ones(60), 5).empty());
}

TEST(CoverageIndex, QueryEqualToAColumnReturnsItFirst) {
  const OperatorLike op = operatorLike(120, 1500, 8, 21);
  for (const IndexSettings& settings : {kExact, kFlann}) {
    const CoverageIndex index(op.columns, settings);
    for (Eigen::Index j = 0; j < op.columns.cols(); j += 7) {
      const std::vector<std::uint32_t> found = index.nearest(3.0f * op.columns.col(j), 5);
      ASSERT_EQ(found.size(), 5u);
      EXPECT_EQ(found.front(), static_cast<std::uint32_t>(j))
          << (settings.kind == IndexKind::Flann ? "Flann" : "Exact") << ", column " << j;
    }
  }
}

TEST(CoverageIndex, ZeroResidualGivesNothing) {
  const OperatorLike op = operatorLike(50, 200, 4, 23);
  for (const IndexSettings& settings : {kExact, kFlann}) {
    const CoverageIndex index(op.columns, settings);
    EXPECT_TRUE(index.nearest(Eigen::VectorXf::Zero(50), 10).empty());
    EXPECT_TRUE(index.nearest(Eigen::VectorXf::Ones(50), 0).empty());
    EXPECT_DEATH(index.nearest(Eigen::VectorXf::Ones(49), 10), kCheckFailed);
    EXPECT_DEATH(index.nearest(Eigen::VectorXf::Ones(50), -1), kCheckFailed);
    Eigen::VectorXf bad = Eigen::VectorXf::Ones(50);
    bad[3] = std::nanf("");
    EXPECT_DEATH(index.nearest(bad, 10), kCheckFailed);
  }
  Eigen::MatrixXf bad = op.columns;
  bad(0, 0) = INFINITY;
  EXPECT_DEATH(CoverageIndex(bad, kExact), kCheckFailed);
  EXPECT_DEATH(CoverageIndex(op.columns,
                             [] {
                               IndexSettings noTrees = flannSettings(false, 128);
                               noTrees.trees = 0;
                               return noTrees;
                             }()),
               kCheckFailed);
}

TEST(CoverageIndexFlann, RecallOnOperatorLikeData) {
  // 300 samples in 12 rooms, 5000 candidates, 4 trees. Over 500 rebuilds (the trees take their
  // randomness from std::random_device) recall@10 against brute force lay in [0.234, 0.374]
  // (mean 0.284, sd 0.024) at 128 checks and [0.513, 0.730] (mean 0.612, sd 0.039) at 512: k-d
  // trees do poorly in 300 dimensions. The bounds are about 4 sd below the means; an index that
  // returned random candidates would score about 10 / 5000.
  const OperatorLike op = operatorLike(300, 5000, 12, 31);
  const std::vector<Eigen::VectorXf> queries = residualQueries(op, 200, 37);
  const CoverageIndex exact(op.columns, kExact);
  const CoverageIndex flann128(op.columns, flannSettings(false, 128));
  const CoverageIndex flann512(op.columns, flannSettings(false, 512));
  EXPECT_EQ(flann128.kind(), IndexKind::Flann);
  EXPECT_GT(flann128.buildSeconds(), 0.0);
  const double recall128 = recallAt(flann128, exact, queries, 10);
  const double recall512 = recallAt(flann512, exact, queries, 10);
  RecordProperty("recall_at_10_checks_128", std::to_string(recall128));
  RecordProperty("recall_at_10_checks_512", std::to_string(recall512));
  EXPECT_GE(recall128, 0.18);
  EXPECT_GE(recall512, 0.45);
  EXPECT_GT(recall512, recall128);  // more leaves visited, more true neighbours found
  EXPECT_LE(recall512, 1.0);
}

TEST(CoverageIndex, RecallOfExactAgainstItselfIsOne) {
  const OperatorLike op = operatorLike(50, 300, 4, 41);
  const CoverageIndex exact(op.columns, kExact);
  EXPECT_DOUBLE_EQ(recallAt(exact, exact, residualQueries(op, 20, 43), 10), 1.0);
  EXPECT_DOUBLE_EQ(recallAt(exact, exact, {Eigen::VectorXf::Zero(50)}, 10), 1.0);
  const CoverageIndex other(op.columns.leftCols(299), kExact);
  EXPECT_DEATH(recallAt(other, exact, {}, 10), kCheckFailed);
}

TEST(CoverageIndex, ParallelQueriesMatchSequential) {
  const OperatorLike op = operatorLike(300, 5000, 12, 51);
  const std::vector<Eigen::VectorXf> queries = residualQueries(op, 300, 53);
  for (const IndexSettings& settings : {kExact, kFlann}) {
    const CoverageIndex index(op.columns, settings);
    std::vector<std::vector<std::uint32_t>> sequential;
    for (const Eigen::VectorXf& q : queries) sequential.push_back(index.nearest(q, 10));
    constexpr int kThreads = 8;
    std::vector<std::vector<std::vector<std::uint32_t>>> parallel(
        kThreads, std::vector<std::vector<std::uint32_t>>(queries.size()));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        // Every thread asks every query, starting at a different one, so calls overlap.
        for (std::size_t n = 0; n < queries.size(); ++n) {
          const std::size_t q = (n + static_cast<std::size_t>(t) * 37) % queries.size();
          parallel[t][q] = index.nearest(queries[q], 10);
        }
      });
    for (std::thread& thread : threads) thread.join();
    for (int t = 0; t < kThreads; ++t) EXPECT_EQ(parallel[t], sequential) << "thread " << t;
  }
}

// The hierarchical k-means tree (the default FLANN index): reproducible for a seed, and its
// recall on operator-like data measured against exact search.
TEST(CoverageKMeans, IsReproducibleAndRecallsTheNearest) {
  const auto op = operatorLike(300, 5000, 12, 5);
  const std::vector<Eigen::VectorXf> queries = residualQueries(op, 200, 37);
  const CoverageIndex exact(op.columns, kExact);
  const CoverageIndex a(op.columns, flannSettings(true, 128));
  const CoverageIndex b(op.columns, flannSettings(true, 128));
  for (const Eigen::VectorXf& q : queries) EXPECT_EQ(a.nearest(q, 10), b.nearest(q, 10));
  const double recall128 = recallAt(a, exact, queries, 10);
  const double recall512 =
      recallAt(CoverageIndex(op.columns, flannSettings(true, 512)), exact, queries, 10);
  std::cout << "  k-means tree recall@10: " << recall128 << " at 128 checks, " << recall512
            << " at 512\n";
  EXPECT_GT(recall512, recall128);
  EXPECT_GT(recall128, 0.95);  // measured 0.989 (the k-d trees: 0.28)
}

// Indices built at once on several threads (the room-by-room design builds one per room) answer
// as one built alone with the same seed: FLANN's k-means draws from the process's one std::rand
// sequence, which the builds must not share out between them.
TEST(CoverageKMeans, IndicesBuiltOnSeveralThreadsMatchOneBuiltAlone) {
  const auto op = operatorLike(200, 3000, 8, 11);
  const std::vector<Eigen::VectorXf> queries = residualQueries(op, 50, 3);
  const CoverageIndex alone(op.columns, flannSettings(true, 32));
  std::vector<std::vector<std::uint32_t>> expected;
  for (const Eigen::VectorXf& q : queries) expected.push_back(alone.nearest(q, 10));
  for (int round = 0; round < 3; ++round) {
    std::vector<std::unique_ptr<CoverageIndex>> built(4);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < built.size(); ++t)
      threads.emplace_back([&, t] {
        built[t] = std::make_unique<CoverageIndex>(op.columns, flannSettings(true, 32));
      });
    for (std::thread& t : threads) t.join();
    for (const auto& index : built)
      for (std::size_t i = 0; i < queries.size(); ++i)
        ASSERT_EQ(index->nearest(queries[i], 10), expected[i]) << i;
  }
}

}  // namespace
}  // namespace luxplan::optimize
