// SPDX-License-Identifier: MIT
// NNLS / bounded least squares against exhaustive active-set enumeration, the KKT conditions and
// closed forms.
#include "luxplan/optimize/nnls.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../check_failure.h"

namespace luxplan::optimize {
namespace {

using luxplan::testing::kCheckFailed;

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The minimum of ‖A x − b‖ over 0 ≤ x ≤ upper by brute force: every assignment of each variable to
// {at 0, free, at upper}, the free ones by minimum-norm least squares with the others held, kept
// when feasible. Some minimiser has linearly independent free columns (move along a null direction
// of the free columns until a variable hits a bound; the residual does not change), and for those
// the least-squares solution is unique, so the minimum over feasible assignments is the optimum.
struct Enumerated {
  double residual = kInf;
  VectorXd x;
};

Enumerated enumerateActiveSets(const MatrixXd& A, const VectorXd& b, const VectorXd& upper) {
  const Index n = A.cols();
  Enumerated best;
  std::vector<int> assignment(static_cast<std::size_t>(n), 0);  // 0: at 0, 1: free, 2: at upper
  for (;;) {
    VectorXd x = VectorXd::Zero(n);
    std::vector<Index> free;
    for (Index j = 0; j < n; ++j) {
      const int a = assignment[static_cast<std::size_t>(j)];
      if (a == 1) free.push_back(j);
      if (a == 2) x[j] = upper[j];
    }
    bool feasible = true;
    if (!free.empty()) {
      MatrixXd freeColumns(A.rows(), static_cast<Index>(free.size()));
      for (std::size_t i = 0; i < free.size(); ++i)
        freeColumns.col(static_cast<Index>(i)) = A.col(free[i]);
      const VectorXd z =
          Eigen::CompleteOrthogonalDecomposition<MatrixXd>(freeColumns).solve(b - A * x);
      for (std::size_t i = 0; i < free.size(); ++i) {
        const double v = z[static_cast<Index>(i)];
        const double u = upper[free[i]];
        // The slack only decides which candidates are looked at; each is clamped into the box,
        // so every residual kept is that of a feasible point.
        const double slack = 1e-9 * (1 + std::abs(v));
        if (v < -slack || v > u + slack) feasible = false;
        x[free[i]] = std::clamp(v, 0.0, u);
      }
    }
    if (feasible) {
      const double residual = (A * x - b).norm();
      if (residual < best.residual) best = {residual, x};
    }
    // Next assignment; "at upper" only where the bound is finite.
    Index j = 0;
    for (; j < n; ++j) {
      int& a = assignment[static_cast<std::size_t>(j)];
      const int last = std::isfinite(upper[j]) ? 2 : 1;
      if (a < last) {
        ++a;
        break;
      }
      a = 0;
    }
    if (j == n) return best;
  }
}

// The KKT conditions of min ½‖A x − b‖², 0 ≤ x ≤ u, checked on A itself: feasibility, and the
// gradient w = Aᵀ(b − A x) is ≤ 0 where x = 0, ≥ 0 where x = u, and 0 in between; the
// tolerance is the solver's documented one, relative to ‖Aᵀ b‖∞.
::testing::AssertionResult satisfiesKkt(const MatrixXd& A, const VectorXd& b, const VectorXd& upper,
                                        const VectorXd& x, double relativeTolerance = 1e-10) {
  const double tolerance = relativeTolerance * (A.transpose() * b).lpNorm<Eigen::Infinity>();
  const VectorXd w = A.transpose() * (b - A * x);
  for (Index j = 0; j < x.size(); ++j) {
    const std::string where = "x[" + std::to_string(j) + "] = " + std::to_string(x[j]) +
                              ", u = " + std::to_string(upper[j]) +
                              ", w = " + std::to_string(w[j]) +
                              ", tolerance = " + std::to_string(tolerance);
    if (!(x[j] >= 0 && x[j] <= upper[j]))
      return ::testing::AssertionFailure() << "infeasible " << where;
    const bool atLower = x[j] == 0;
    const bool atUpper = x[j] == upper[j];
    if (atLower && atUpper) continue;
    if (atLower && w[j] > tolerance) return ::testing::AssertionFailure() << "at 0 but " << where;
    if (atUpper && w[j] < -tolerance) return ::testing::AssertionFailure() << "at u but " << where;
    if (!atLower && !atUpper && std::abs(w[j]) > tolerance)
      return ::testing::AssertionFailure() << "free but " << where;
  }
  return ::testing::AssertionSuccess();
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : m_engine(seed) {}
  double normal() { return m_normal(m_engine); }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(m_engine);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(m_engine); }
  MatrixXd gaussian(Index rows, Index cols) {
    MatrixXd M(rows, cols);
    for (Index j = 0; j < cols; ++j)
      for (Index i = 0; i < rows; ++i) M(i, j) = normal();
    return M;
  }
  VectorXd gaussian(Index size) { return gaussian(size, 1).col(0); }

 private:
  std::mt19937_64 m_engine;
  std::normal_distribution<double> m_normal;
};

enum class Family {
  Overdetermined,   // Gaussian A, m > n, b Gaussian: many variables at 0
  Underdetermined,  // Gaussian A, m < n
  Bounded,        // Gaussian A, b = A x₀ + noise with x₀ past the bounds; some bounds +∞ or 0
  RankDeficient,  // duplicated, scaled, negated and combined columns, a zero column
  NonNegative,    // A ≥ 0 and b > 0 like the lighting operator, with bounds
  ScaledColumns,  // column norms spread over six decades, with bounds
};

struct Problem {
  MatrixXd A;
  VectorXd b;
  VectorXd upper;  // +∞ where unbounded
  bool uniqueMinimiser = false;
};

VectorXd randomBounds(Random& random, Index n, bool allowZero) {
  VectorXd upper(n);
  for (Index j = 0; j < n; ++j) {
    const double pick = random.uniform(0, 1);
    upper[j] = pick < 0.2 ? kInf : (allowZero && pick < 0.27 ? 0.0 : random.uniform(0.05, 1.5));
  }
  return upper;
}

Problem randomProblem(Random& random, Family family) {
  Problem p;
  const Index n = random.integer(1, 8);
  switch (family) {
    case Family::Overdetermined: {
      const Index m = n + random.integer(1, 12);
      p.A = random.gaussian(m, n);
      p.b = random.gaussian(m);
      p.upper = VectorXd::Constant(n, kInf);
      p.uniqueMinimiser = true;
      break;
    }
    case Family::Underdetermined: {
      const Index nWide = std::max<Index>(n, 2);
      const Index m = random.integer(1, static_cast<int>(nWide) - 1);
      p.A = random.gaussian(m, nWide);
      p.b = random.gaussian(m);
      p.upper = random.uniform(0, 1) < 0.5 ? VectorXd::Constant(nWide, kInf)
                                           : randomBounds(random, nWide, false);
      break;
    }
    case Family::Bounded: {
      const Index m = n + random.integer(0, 10);
      p.A = random.gaussian(m, n);
      VectorXd x0(n);
      for (Index j = 0; j < n; ++j) x0[j] = random.uniform(-1, 2);
      p.b = p.A * x0 + 0.1 * random.gaussian(m);
      p.upper = randomBounds(random, n, true);
      p.uniqueMinimiser = true;
      break;
    }
    case Family::RankDeficient: {
      const Index nWide = std::max<Index>(n, 3);
      const Index independent = random.integer(1, static_cast<int>(nWide) - 1);
      const Index m = random.integer(static_cast<int>(independent), static_cast<int>(nWide) + 6);
      p.A.resize(m, nWide);
      p.A.leftCols(independent) = random.gaussian(m, independent);
      for (Index j = independent; j < nWide; ++j) {
        const Index i = random.integer(0, static_cast<int>(j) - 1);
        const Index k = random.integer(0, static_cast<int>(j) - 1);
        switch (random.integer(0, 4)) {
          case 0:
            p.A.col(j) = p.A.col(i);
            break;
          case 1:
            p.A.col(j) = random.uniform(0.1, 3) * p.A.col(i);
            break;
          case 2:
            p.A.col(j) = -random.uniform(0.1, 3) * p.A.col(i);
            break;
          case 3:
            p.A.col(j) = random.normal() * p.A.col(i) + random.normal() * p.A.col(k);
            break;
          default:
            p.A.col(j).setZero();
            break;
        }
      }
      // Shuffle so the dependent columns are not always last.
      std::vector<Index> order(static_cast<std::size_t>(nWide));
      for (Index j = 0; j < nWide; ++j) order[static_cast<std::size_t>(j)] = j;
      for (std::size_t j = order.size() - 1; j > 0; --j)
        std::swap(order[j],
                  order[static_cast<std::size_t>(random.integer(0, static_cast<int>(j)))]);
      MatrixXd shuffled(m, nWide);
      for (Index j = 0; j < nWide; ++j)
        shuffled.col(j) = p.A.col(order[static_cast<std::size_t>(j)]);
      p.A = shuffled;
      p.b = random.uniform(0, 1) < 0.5
                ? VectorXd(random.gaussian(m))
                : VectorXd(p.A * (random.gaussian(nWide).array() + 0.5).matrix() +
                           0.05 * random.gaussian(m));
      p.upper = random.uniform(0, 1) < 0.5 ? VectorXd::Constant(nWide, kInf)
                                           : randomBounds(random, nWide, true);
      break;
    }
    case Family::NonNegative: {
      const Index m = n + random.integer(0, 20);
      p.A = MatrixXd::NullaryExpr(m, n, [&] { return random.uniform(0, 1); });
      p.b = VectorXd::NullaryExpr(m, [&] { return random.uniform(0.5, 1.5); });
      p.upper = randomBounds(random, n, false);
      break;
    }
    case Family::ScaledColumns: {
      const Index m = n + random.integer(0, 10);
      p.A = random.gaussian(m, n);
      for (Index j = 0; j < n; ++j) p.A.col(j) *= std::pow(10.0, random.uniform(-3, 3));
      p.b = random.gaussian(m);
      p.upper = randomBounds(random, n, false);
      for (Index j = 0; j < n; ++j) p.upper[j] /= p.A.col(j).norm();  // bounds that matter
      p.uniqueMinimiser = true;
      break;
    }
  }
  return p;
}

const char* name(Family family) {
  switch (family) {
    case Family::Overdetermined:
      return "overdetermined";
    case Family::Underdetermined:
      return "underdetermined";
    case Family::Bounded:
      return "bounded";
    case Family::RankDeficient:
      return "rank-deficient";
    case Family::NonNegative:
      return "non-negative";
    case Family::ScaledColumns:
      return "scaled columns";
  }
  return "?";
}

class NnlsEnumeration : public ::testing::TestWithParam<Family> {};

TEST_P(NnlsEnumeration, MatchesExhaustiveActiveSetsAndSatisfiesKkt) {
  constexpr int kProblems = 1000;
  Random random(20250611 + static_cast<std::uint64_t>(GetParam()));
  double worstRelative = 0;  // |r − r*| / r* where r* > 1e-6 ‖b‖
  double worstExact = 0;     // |r − r*| / ‖b‖ where the fit is exact
  int exactFits = 0;
  for (int trial = 0; trial < kProblems; ++trial) {
    const Problem p = randomProblem(random, GetParam());
    const bool bounded = (p.upper.array() < kInf).any();
    const NnlsResult result = bounded ? nnls(p.A, p.b, p.upper) : nnls(p.A, p.b);
    const Enumerated reference = enumerateActiveSets(p.A, p.b, p.upper);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + std::to_string(p.A.rows()) + " × " +
                 std::to_string(p.A.cols()));

    ASSERT_EQ(result.x.size(), p.A.cols());
    EXPECT_TRUE(result.converged);
    EXPECT_TRUE(satisfiesKkt(p.A, p.b, p.upper, result.x));
    EXPECT_NEAR(result.residual, (p.A * result.x - p.b).norm(), 1e-14 * (1 + p.b.norm()));
    // 1e-9 of the optimum, with an absolute floor of 1e-12 ‖b‖ for exact fits (r* ≈ 0).
    const double mismatch = std::abs(result.residual - reference.residual);
    EXPECT_LE(mismatch, 1e-9 * reference.residual + 1e-12 * p.b.norm())
        << "nnls " << result.residual << ", enumeration " << reference.residual;
    if (reference.residual > 1e-6 * p.b.norm()) {
      worstRelative = std::max(worstRelative, mismatch / reference.residual);
    } else {
      ++exactFits;
      worstExact = std::max(worstExact, mismatch / p.b.norm());
    }
    // Full column rank and m ≥ n: the objective is strictly convex, the minimiser unique.
    if (p.uniqueMinimiser) {
      EXPECT_LE((result.x - reference.x).norm(), 1e-7 * (1 + reference.x.norm()));
    }
  }
  std::printf(
      "  %s: %d problems, worst |r − r*|/r* = %.2e; %d exact fits, worst |r − r*|/‖b‖ = %.2e\n",
      name(GetParam()), kProblems, worstRelative, exactFits, worstExact);
}

INSTANTIATE_TEST_SUITE_P(Nnls, NnlsEnumeration,
                         ::testing::Values(Family::Overdetermined, Family::Underdetermined,
                                           Family::Bounded, Family::RankDeficient,
                                           Family::NonNegative, Family::ScaledColumns),
                         [](const ::testing::TestParamInfo<Family>& family) {
                           std::string n = name(family.param);
                           std::replace(n.begin(), n.end(), ' ', '_');
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// With a zero tolerance, columns that depend exactly on the free ones have noise-level gradients
// and are picked to enter; the solver must refuse them as dependent instead of returning a
// cancelling pair of huge coefficients. Converged is mostly false (KKT with no tolerance is out of
// reach in floating point); the result must still be feasible and optimal.
TEST(NnlsRankDeficient, ZeroToleranceKeepsTheSolutionOptimalAndBounded) {
  constexpr int kProblems = 1000;
  Random random(424242);
  NnlsOptions options;
  options.tolerance = 0;
  double worstRelative = 0;
  for (int trial = 0; trial < kProblems; ++trial) {
    const Problem p = randomProblem(random, Family::RankDeficient);
    const NnlsResult result = nnls(p.A, p.b, p.upper, options);
    const Enumerated reference = enumerateActiveSets(p.A, p.b, p.upper);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_TRUE((result.x.array() >= 0).all() && (result.x.array() <= p.upper.array()).all());
    // Entries of the test problems are O(1); a dependent pair solved without rank detection
    // comes back near 1e14.
    EXPECT_LE(result.x.lpNorm<Eigen::Infinity>(), 1e3);
    const double mismatch = std::abs(result.residual - reference.residual);
    EXPECT_LE(mismatch, 1e-9 * reference.residual + 1e-12 * p.b.norm());
    if (reference.residual > 1e-6 * p.b.norm())
      worstRelative = std::max(worstRelative, mismatch / reference.residual);
  }
  std::printf("  tolerance 0: %d problems, worst |r − r*|/r* = %.2e\n", kProblems, worstRelative);
}

TEST(NnlsClosedForm, RightHandSideInThePositiveConeIsFitExactly) {
  Random random(7);
  for (int trial = 0; trial < 50; ++trial) {
    const MatrixXd A = random.gaussian(40, 8);
    VectorXd x0(8);
    for (Index j = 0; j < 8; ++j) x0[j] = j % 3 == 0 ? 0.0 : random.uniform(0.1, 2);
    const VectorXd b = A * x0;
    const NnlsResult result = nnls(A, b);
    EXPECT_TRUE(result.converged);
    // Full column rank: the exact fit is the unique minimiser; rounding of a 40 × 8 QR.
    EXPECT_LE(result.residual, 1e-12 * b.norm());
    EXPECT_LE((result.x - x0).norm(), 1e-10 * x0.norm());
  }
}

// The plain least-squares solution, when it lies strictly inside the box, is the bounded
// problem's answer (the problem is convex); one just past a bound is not, and the active set
// must move that variable onto its bound.
TEST(NnlsClosedForm, LeastSquaresSolutionInsideTheBoxIsTheAnswer) {
  Random random(21);
  for (int trial = 0; trial < 50; ++trial) {
    const MatrixXd A = random.gaussian(60, 10);
    VectorXd x0(10);
    for (Index j = 0; j < 10; ++j) x0[j] = random.uniform(0.3, 0.7);
    const VectorXd b = A * x0 + 0.05 * random.gaussian(60, 1).col(0);  // not in A's range
    const VectorXd leastSquares = A.colPivHouseholderQr().solve(b);
    const VectorXd upper = VectorXd::Constant(10, 1.0);
    ASSERT_TRUE((leastSquares.array() > 0).all() && (leastSquares.array() < 1).all());
    const NnlsResult inside = nnls(A, b, upper);
    EXPECT_TRUE(inside.converged);
    EXPECT_LE((inside.x - leastSquares).norm(), 1e-12 * leastSquares.norm());
    EXPECT_LE(std::abs(inside.residual - (b - A * leastSquares).norm()), 1e-12 * b.norm());
    // An upper bound below one variable's least-squares value: that variable ends on it.
    VectorXd lower = upper;
    lower[3] = 0.9 * leastSquares[3];
    const NnlsResult bounded = nnls(A, b, lower);
    EXPECT_TRUE(bounded.converged);
    EXPECT_TRUE(satisfiesKkt(A, b, lower, bounded.x));
    EXPECT_EQ(bounded.x[3], lower[3]);
    EXPECT_GT(bounded.residual, inside.residual);
  }
}

TEST(NnlsClosedForm, UnderdeterminedPositiveConeIsFitExactly) {
  Random random(8);
  for (int trial = 0; trial < 50; ++trial) {
    const MatrixXd A = random.gaussian(5, 12);
    const VectorXd x0 = VectorXd::NullaryExpr(12, [&] { return random.uniform(0, 1); });
    const VectorXd b = A * x0;
    const NnlsResult result = nnls(A, b);
    EXPECT_TRUE(result.converged);
    EXPECT_LE(result.residual, 1e-12 * b.norm());
    EXPECT_TRUE((result.x.array() >= 0).all());
  }
}

TEST(NnlsClosedForm, AllNegativeCorrelationsGiveZero) {
  Random random(9);
  const MatrixXd A = MatrixXd::NullaryExpr(100, 10, [&] { return random.uniform(0, 1); });
  const VectorXd b = VectorXd::NullaryExpr(100, [&] { return -random.uniform(0.1, 1); });
  ASSERT_TRUE(((A.transpose() * b).array() < 0).all());
  const NnlsResult result = nnls(A, b);
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.x, VectorXd::Zero(10));
  EXPECT_DOUBLE_EQ(result.residual, b.norm());
}

TEST(NnlsClosedForm, SingleColumnIsClampedProjection) {
  Random random(10);
  for (int trial = 0; trial < 200; ++trial) {
    const Index m = random.integer(1, 30);
    const MatrixXd a = random.gaussian(m, 1);
    const VectorXd b = random.gaussian(m);
    const double u = trial % 3 == 0 ? kInf : random.uniform(0, 1);
    const double expected = std::clamp(a.col(0).dot(b) / a.col(0).squaredNorm(), 0.0, u);
    const NnlsResult result = nnls(a, b, VectorXd::Constant(1, u));
    EXPECT_TRUE(result.converged);
    EXPECT_NEAR(result.x[0], expected, 1e-12 * (1 + std::abs(expected)));
  }
}

TEST(NnlsClosedForm, OrthogonalColumnsAreClampedIndependently) {
  // With orthonormal columns the problem separates: x_j = clamp(q_jᵀ b, 0, u_j).
  Random random(11);
  const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(random.gaussian(30, 6)).householderQ() *
                     MatrixXd::Identity(30, 6);
  const VectorXd b = random.gaussian(30);
  const VectorXd upper = (VectorXd(6) << 0.2, kInf, 0.0, 0.5, kInf, 1.0).finished();
  const NnlsResult result = nnls(Q, b, upper);
  EXPECT_TRUE(result.converged);
  for (Index j = 0; j < 6; ++j)
    EXPECT_NEAR(result.x[j], std::clamp(Q.col(j).dot(b), 0.0, upper[j]), 1e-13);
}

TEST(NnlsBounds, InfiniteBoundsEqualNoBounds) {
  Random random(12);
  const MatrixXd A = random.gaussian(25, 7);
  const VectorXd b = random.gaussian(25);
  const NnlsResult unbounded = nnls(A, b);
  const NnlsResult infinite = nnls(A, b, VectorXd::Constant(7, kInf));
  EXPECT_EQ(unbounded.x, infinite.x);
  EXPECT_EQ(unbounded.residual, infinite.residual);
}

TEST(NnlsBounds, ZeroBoundsAndZeroColumnsStayAtZero) {
  Random random(13);
  MatrixXd A = MatrixXd::NullaryExpr(20, 5, [&] { return random.uniform(0, 1); });
  A.col(3).setZero();
  const VectorXd b = VectorXd::Constant(20, 1.0);
  const VectorXd upper = (VectorXd(5) << kInf, 0.0, kInf, kInf, kInf).finished();
  const NnlsResult result = nnls(A, b, upper);
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.x[1], 0.0);
  EXPECT_EQ(result.x[3], 0.0);
  EXPECT_TRUE(satisfiesKkt(A, b, upper, result.x));
  EXPECT_EQ(nnls(A, b, VectorXd::Zero(5)).x, VectorXd::Zero(5));
}

TEST(NnlsBounds, ZeroRightHandSideGivesZero) {
  Random random(14);
  const NnlsResult result = nnls(random.gaussian(10, 4), VectorXd::Zero(10));
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.x, VectorXd::Zero(4));
  EXPECT_EQ(result.residual, 0.0);
}

TEST(NnlsBounds, EmptyProblems) {
  const NnlsResult noColumns = nnls(MatrixXd(3, 0), VectorXd::Constant(3, 2.0));
  EXPECT_EQ(noColumns.x.size(), 0);
  EXPECT_DOUBLE_EQ(noColumns.residual, std::sqrt(12.0));
  EXPECT_TRUE(noColumns.converged);
  const NnlsResult noRows = nnls(MatrixXd(0, 4), VectorXd(0));
  EXPECT_EQ(noRows.x, VectorXd::Zero(4));
  EXPECT_TRUE(noRows.converged);
}

TEST(NnlsIterations, CapLeavesAFeasiblePointMarkedNotConverged) {
  Random random(15);
  const MatrixXd A = MatrixXd::NullaryExpr(60, 10, [&] { return random.uniform(0, 1); });
  const VectorXd b = A * VectorXd::Constant(10, 1.0);  // every variable free at the optimum
  NnlsOptions options;
  options.maxIterations = 2;
  const NnlsResult capped = nnls(A, b, std::nullopt, options);
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.iterations, 2);
  EXPECT_TRUE((capped.x.array() >= 0).all());
  const NnlsResult full = nnls(A, b);
  EXPECT_TRUE(full.converged);
  EXPECT_GE(full.iterations, 10);
  EXPECT_GT(capped.residual, full.residual);
}

// The shape inverse design calls it with: thousands of non-negative rows, tens of columns. No
// enumeration at this size; the KKT conditions are sufficient for optimality of this convex
// problem, so they are the check.
TEST(NnlsLarge, OperatorShapedProblemsSatisfyKkt) {
  Random random(16);
  for (const Index cols : {10, 40}) {
    MatrixXd A = MatrixXd::NullaryExpr(2000, cols, [&] { return random.uniform(0, 1); });
    A.array() = A.array().pow(4);  // peaked, like the light of one luminaire on a grid
    A.col(cols - 1) = A.col(0);    // a duplicated candidate
    const VectorXd b = VectorXd::Constant(2000, 1.0);
    for (const bool bounded : {false, true}) {
      const VectorXd upper =
          bounded ? VectorXd::Constant(cols, 0.5) : VectorXd::Constant(cols, kInf);
      const NnlsResult result = nnls(A, b, upper);
      EXPECT_TRUE(result.converged) << cols << " columns";
      EXPECT_TRUE(satisfiesKkt(A, b, upper, result.x)) << cols << " columns";
    }
  }
}

TEST(NnlsInput, BadInputFailsACheck) {
  const MatrixXd A = MatrixXd::Ones(4, 2);
  const VectorXd b = VectorXd::Ones(4);
  EXPECT_DEATH(nnls(A, VectorXd::Ones(3)), kCheckFailed);
  EXPECT_DEATH(nnls(A, b, VectorXd::Ones(3)), kCheckFailed);
  EXPECT_DEATH(nnls(A, b, VectorXd::Constant(2, -1.0)), kCheckFailed);
  EXPECT_DEATH(nnls(A, b, VectorXd::Constant(2, std::nan(""))), kCheckFailed);
  EXPECT_DEATH(nnls(A, b, VectorXd::Constant(2, -kInf)), kCheckFailed);
  MatrixXd badA = A;
  badA(1, 1) = std::nan("");
  EXPECT_DEATH(nnls(badA, b), kCheckFailed);
  MatrixXd infiniteWhereBIsZero = A;  // ∞ · 0 in Aᵀ b is NaN: still caught
  infiniteWhereBIsZero(3, 0) = kInf;
  VectorXd zeroRow = b;
  zeroRow[3] = 0;
  EXPECT_DEATH(nnls(infiniteWhereBIsZero, zeroRow), kCheckFailed);
  EXPECT_DEATH(nnls(MatrixXd(2, 0), (VectorXd(2) << 1.0, kInf).finished()), kCheckFailed);
  EXPECT_DEATH(nnls(MatrixXd::Constant(4, 2, 1e200), VectorXd::Constant(4, 1e200)),
               kCheckFailed);  // Aᵀ b overflows
  VectorXd badB = b;
  badB[2] = kInf;
  EXPECT_DEATH(nnls(A, badB), kCheckFailed);
  NnlsOptions options;
  options.maxIterations = -1;
  EXPECT_DEATH(nnls(A, b, std::nullopt, options), kCheckFailed);
  options = {};
  options.tolerance = -1e-3;
  EXPECT_DEATH(nnls(A, b, std::nullopt, options), kCheckFailed);
  EXPECT_NO_THROW(nnls(A, b, VectorXd::Constant(2, kInf)));
}

}  // namespace
}  // namespace luxplan::optimize
