// SPDX-License-Identifier: MIT
// Bounded-variable least squares: Lawson–Hanson's active-set NNLS with the upper bounds as a second
// active set (Stark & Parker 1995). Every variable is at 0, at its upper bound, or free.
#include "luxplan/optimize/nnls.h"

#include <Eigen/Jacobi>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "luxplan/core/check.h"

namespace luxplan::optimize {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

enum class Bound : unsigned char {
  Lower,   // x = 0
  Upper,   // x = upper
  Free,    // 0 < x < upper, set by the least-squares solve on the free columns
  Pinned,  // x = 0 for good: a zero column, or an upper bound of 0
};

// Sine of the angle to the span of the free columns (all scaled to unit norm) below which a column
// counts as dependent on them and is not freed. Householder QR of a few thousand rows has a
// backward error of order 1e-14 per column, so exact dependencies (duplicated columns,
// combinations) land well below this; a column refused changes the residual by less than 1e-12
// of its norm times its coefficient.
constexpr double kRankTolerance = 1e-12;

// Sizes, bounds and options; the entries of A and b are checked through Aᵀ b (see nnls()).
void validate(const MatrixXd& A, const VectorXd& b, const std::optional<VectorXd>& upper,
              const NnlsOptions& options) {
  LUXPLAN_CHECK_EQ(b.size(), A.rows());
  if (upper) {
    LUXPLAN_CHECK_EQ(upper->size(), A.cols());
    for (Index j = 0; j < upper->size(); ++j) {
      const double u = (*upper)[j];
      LUXPLAN_CHECK_MSG(!std::isnan(u) && u >= 0, "nnls: upper bound " + std::to_string(j) +
                                                      " is " + std::to_string(u) +
                                                      " (must be ≥ 0 or +inf)");
    }
  }
  LUXPLAN_CHECK_GE(options.maxIterations, 0);
  LUXPLAN_CHECK_MSG(options.tolerance >= 0 && std::isfinite(options.tolerance),
                    "nnls: tolerance must be finite and ≥ 0");
}

// QR factorisation of the free columns, [r_F1 … r_Ff] = Q [T; 0] with Q square and T upper
// triangular, updated as columns enter (one Householder reflection) and leave (Givens rotations)
// (Golub & Van Loan, Matrix Computations, §6.5), so an active-set step costs O(k²) instead of a
// fresh O(k³) factorisation. A column is refused when its part outside the span of the free ones
// is below kRankTolerance: the free columns stay numerically independent, which is what makes
// rank-deficient A work (a duplicated or combined column never joins its partners).
class FreeColumnsQr {
 public:
  FreeColumnsQr(Index rows, Index maxColumns)
      : m_Q(MatrixXd::Identity(rows, rows)), m_T(MatrixXd::Zero(rows, maxColumns)), m_work(rows) {}

  Index size() const { return m_size; }

  // Appends `column` (unit norm); false, and nothing changed, when it depends on the others.
  bool append(const VectorXd& column) {
    const Index rows = m_Q.rows();
    if (m_size >= rows) return false;
    VectorXd v = m_Q.transpose() * column;
    const Index outside = rows - m_size;
    if (v.tail(outside).norm() <= kRankTolerance * column.norm()) return false;
    VectorXd essential(outside - 1);
    double tau = 0;
    double beta = 0;
    v.tail(outside).makeHouseholder(essential, tau, beta);
    m_Q.rightCols(outside).applyHouseholderOnTheRight(essential, tau, m_work.data());
    m_T.col(m_size).head(m_size) = v.head(m_size);
    m_T(m_size, m_size) = beta;
    ++m_size;
    return true;
  }

  // Removes the column at `position`; the later ones move one to the left.
  void remove(Index position) {
    for (Index c = position; c + 1 < m_size; ++c) m_T.col(c) = m_T.col(c + 1);
    --m_size;
    m_T.col(m_size).setZero();
    // T is now upper Hessenberg from `position` on; rotate the subdiagonal away.
    for (Index l = position; l < m_size; ++l) {
      Eigen::JacobiRotation<double> rotation;
      rotation.makeGivens(m_T(l, l), m_T(l + 1, l));
      m_T.middleCols(l, m_size - l).applyOnTheLeft(l, l + 1, rotation.adjoint());
      m_T(l + 1, l) = 0;
      m_Q.applyOnTheRight(l, l + 1, rotation);
    }
  }

  // The least-squares coefficients of `rhs` on the free columns, in their order.
  VectorXd solve(const VectorXd& rhs) const {
    VectorXd z = m_Q.leftCols(m_size).transpose() * rhs;
    m_T.topLeftCorner(m_size, m_size).triangularView<Eigen::Upper>().solveInPlace(z);
    return z;
  }

 private:
  MatrixXd m_Q;
  MatrixXd m_T;
  VectorXd m_work;
  Index m_size = 0;
};

// The problem after one Householder QR of A (A = Q R): ‖A x − b‖² = ‖R x − d‖² + ‖b⊥‖², with R
// of size min(m, n) × n and d the head of Qᵀ b. The reduction is orthogonal, so it keeps the
// conditioning of A (normal equations would square it); everything after it works on at most
// n × n, so for m ≫ n a call costs about one QR of A. Columns are scaled to unit norm
// (y_j = ‖a_j‖ x_j) so rank decisions and the choice of the entering variable do not depend on
// the units of a column.
class BoundedLeastSquares {
 public:
  BoundedLeastSquares(const MatrixXd& A, const VectorXd& b, const std::optional<VectorXd>& upper)
      : m_cols(A.cols()),
        m_y(VectorXd::Zero(A.cols())),
        m_upper(VectorXd::Constant(A.cols(), std::numeric_limits<double>::infinity())),
        m_bound(static_cast<std::size_t>(A.cols()), Bound::Lower) {
    const Index reducedRows = std::min(A.rows(), A.cols());
    const Eigen::HouseholderQR<MatrixXd> qr(A);
    m_R = qr.matrixQR().topRows(reducedRows).triangularView<Eigen::Upper>();
    m_d = (qr.householderQ().adjoint() * b).head(reducedRows);
    m_columnNorm = m_R.colwise().norm().transpose();
    for (Index j = 0; j < m_cols; ++j) {
      const double bound = upper ? (*upper)[j] : std::numeric_limits<double>::infinity();
      if (m_columnNorm[j] == 0 || bound == 0) {
        m_bound[idx(j)] = Bound::Pinned;
        m_R.col(j).setZero();
        continue;
      }
      m_R.col(j) /= m_columnNorm[j];
      m_upper[j] = bound * m_columnNorm[j];  // +inf stays +inf
    }
  }

  // The least-squares solution R y = d when it lies inside the box, every variable free: then it
  // is the bounded problem's solution too (the problem is convex), and the active-set steps that
  // free the variables one at a time are not needed. A design's lights, each dimmed below its
  // rated output, are mostly such a problem: the annealing solves two per mutation. False, and
  // nothing changed, when a variable is pinned, the columns are dependent by kRankTolerance (the
  // test append() makes, in column order) or the solution leaves the box.
  bool solveInside() {
    if (m_R.rows() < m_cols) return false;
    for (Index j = 0; j < m_cols; ++j)
      if (m_bound[idx(j)] == Bound::Pinned || !(std::abs(m_R(j, j)) > kRankTolerance)) return false;
    const VectorXd y = m_R.triangularView<Eigen::Upper>().solve(m_d);
    for (Index j = 0; j < m_cols; ++j)
      if (!(y[j] > 0 && y[j] < m_upper[j])) return false;
    m_y = y;
    std::fill(m_bound.begin(), m_bound.end(), Bound::Free);
    return true;
  }

  // Runs the active-set iteration; returns the number of variables freed. `tolerance` is on the
  // unscaled gradient w = Aᵀ(b − A x).
  int solve(double tolerance, int maxIterations) {
    m_factor.emplace(m_R.rows(), m_cols);
    int iterations = 0;
    // Variables whose freeing made no progress (dependent on the free columns, or rounding);
    // skipped until the next successful step changes the free set.
    std::vector<bool> excluded(static_cast<std::size_t>(m_cols), false);
    for (;;) {
      const VectorXd gradient = scaledGradient();
      Index entering = -1;
      double steepest = 0;
      for (Index j = 0; j < m_cols; ++j) {
        if (excluded[idx(j)]) continue;
        // Scaled gradient: w_j / ‖a_j‖, the correlation of the residual with the unit column.
        double descent = 0;
        if (m_bound[idx(j)] == Bound::Lower)
          descent = gradient[j];
        else if (m_bound[idx(j)] == Bound::Upper)
          descent = -gradient[j];
        else
          continue;
        if (descent * m_columnNorm[j] > tolerance && descent > steepest) {
          steepest = descent;
          entering = j;
        }
      }
      if (entering < 0 || iterations >= maxIterations) return iterations;
      if (freeAndStep(entering)) {
        ++iterations;
        std::fill(excluded.begin(), excluded.end(), false);
      } else {
        excluded[idx(entering)] = true;
      }
    }
  }

  // The solution in the caller's units, exactly on the bounds where a variable is at one.
  VectorXd solution(const std::optional<VectorXd>& upper) const {
    VectorXd x = VectorXd::Zero(m_cols);
    for (Index j = 0; j < m_cols; ++j) {
      if (m_bound[idx(j)] == Bound::Upper)
        x[j] = (*upper)[j];
      else if (m_bound[idx(j)] == Bound::Free)
        x[j] = std::clamp(m_y[j] / m_columnNorm[j], 0.0,
                          upper ? (*upper)[j] : std::numeric_limits<double>::infinity());
    }
    return x;
  }

  Bound bound(Index j) const { return m_bound[idx(j)]; }

 private:
  static std::size_t idx(Index j) { return static_cast<std::size_t>(j); }

  VectorXd scaledGradient() const { return m_R.transpose() * (m_d - m_R * m_y); }

  // Least squares over the free columns with the bounded ones held: min ‖R_F z − (d − R_U u_U)‖.
  VectorXd solveFree() const {
    VectorXd rhs = m_d;
    for (Index j = 0; j < m_cols; ++j)
      if (m_bound[idx(j)] == Bound::Upper) rhs -= m_upper[j] * m_R.col(j);
    return m_factor->solve(rhs);
  }

  // Frees `entering` and runs Lawson–Hanson's inner loop: solve on the free set; if the solution
  // leaves the box, step from the current point towards it as far as feasibility allows, move the
  // variables that hit a bound out of the free set, and solve again. False, and nothing changed,
  // when `entering` depends on the free columns or the first solve does not move it into the box;
  // exact arithmetic rules both out (a positive gradient is a correlation of the residual with the
  // part of its column outside the free columns' span).
  bool freeAndStep(Index entering) {
    if (!m_factor->append(m_R.col(entering))) return false;
    const Bound origin = m_bound[idx(entering)];
    m_bound[idx(entering)] = Bound::Free;
    m_free.push_back(entering);
    for (bool first = true;; first = false) {
      const VectorXd z = solveFree();
      if (first) {
        const double moved = z[z.size() - 1];
        const bool intoBox = origin == Bound::Lower ? moved > 0 : moved < m_upper[entering];
        if (!intoBox) {
          m_factor->remove(m_factor->size() - 1);
          m_free.pop_back();
          m_bound[idx(entering)] = origin;
          return false;
        }
      }
      // Largest step along z − y that keeps every free variable within [0, upper].
      double step = 1;
      std::size_t blocking = m_free.size();
      Bound blockedAt = Bound::Lower;
      for (std::size_t i = 0; i < m_free.size(); ++i) {
        const Index j = m_free[i];
        const double target = z[static_cast<Index>(i)];
        double limit;
        Bound at;
        if (target <= 0) {
          const double span = m_y[j] - target;
          limit = span > 0 ? m_y[j] / span : 0;
          at = Bound::Lower;
        } else if (target >= m_upper[j]) {
          const double span = target - m_y[j];
          limit = span > 0 ? (m_upper[j] - m_y[j]) / span : 0;
          at = Bound::Upper;
        } else {
          continue;
        }
        if (blocking == m_free.size() || limit < step) {
          step = std::min(limit, 1.0);
          blocking = i;
          blockedAt = at;
        }
      }
      if (blocking == m_free.size()) {
        for (std::size_t i = 0; i < m_free.size(); ++i) m_y[m_free[i]] = z[static_cast<Index>(i)];
        return true;
      }
      for (std::size_t i = 0; i < m_free.size(); ++i) {
        const Index j = m_free[i];
        m_y[j] += step * (z[static_cast<Index>(i)] - m_y[j]);
      }
      m_bound[idx(m_free[blocking])] = blockedAt;
      // The blocking variable, and any that rounding put on or past a bound, leave the free set;
      // from the back, so the positions of those still to visit do not move.
      for (std::size_t i = m_free.size(); i-- > 0;) {
        const Index j = m_free[i];
        Bound& state = m_bound[idx(j)];
        if (state == Bound::Free && m_y[j] <= 0) state = Bound::Lower;
        if (state == Bound::Free && m_y[j] >= m_upper[j]) state = Bound::Upper;
        if (state == Bound::Free) continue;
        m_y[j] = state == Bound::Lower ? 0 : m_upper[j];
        m_factor->remove(static_cast<Index>(i));
        m_free.erase(m_free.begin() + static_cast<std::ptrdiff_t>(i));
      }
      if (m_free.empty()) return true;
    }
  }

  Index m_cols;
  MatrixXd m_R;           // min(m, n) × n, columns scaled to unit norm (zero where pinned)
  VectorXd m_d;           // the head of Qᵀ b
  VectorXd m_columnNorm;  // ‖a_j‖
  VectorXd m_y;           // scaled variables, y_j = ‖a_j‖ x_j
  VectorXd m_upper;       // scaled upper bounds
  std::vector<Bound> m_bound;
  std::vector<Index> m_free;              // the free variables, in the column order of m_factor
  std::optional<FreeColumnsQr> m_factor;  // made by solve(): solveInside() needs none
};

}  // namespace

NnlsResult nnls(const MatrixXd& A, const VectorXd& b, const std::optional<VectorXd>& upper,
                const NnlsOptions& options) {
  validate(A, b, upper, options);
  // Aᵀ b is needed for the tolerance, and a NaN or ±∞ anywhere in A or b makes some entry of it
  // non-finite (∞ · 0 is NaN too), so a full scan of A runs only to name the culprit.
  const VectorXd correlation = A.transpose() * b;
  if (!correlation.allFinite() || (A.cols() == 0 && !b.allFinite())) {
    LUXPLAN_CHECK_MSG(A.allFinite(), "nnls: A has a non-finite entry");
    LUXPLAN_CHECK_MSG(b.allFinite(), "nnls: b has a non-finite entry");
    LUXPLAN_CHECK_MSG(false, "nnls: Aᵀ b overflows");
  }
  NnlsResult result;
  result.x = VectorXd::Zero(A.cols());
  if (A.rows() == 0 || A.cols() == 0) {
    result.residual = b.norm();
    result.converged = true;
    return result;
  }
  const double tolerance = options.tolerance * correlation.lpNorm<Eigen::Infinity>();
  const int maxIterations =
      options.maxIterations > 0 ? options.maxIterations : 3 * static_cast<int>(A.cols());

  BoundedLeastSquares problem(A, b, upper);
  // The interior solution frees every variable: only where the cap allows that many.
  result.iterations = maxIterations >= A.cols() && problem.solveInside()
                          ? static_cast<int>(A.cols())
                          : problem.solve(tolerance, maxIterations);
  result.x = problem.solution(upper);

  // Residual and KKT conditions on A itself, not on the reduced problem.
  const VectorXd residual = b - A * result.x;
  result.residual = residual.norm();
  const VectorXd gradient = A.transpose() * residual;
  result.converged = true;
  for (Index j = 0; j < A.cols(); ++j) {
    const double w = gradient[j];
    switch (problem.bound(j)) {
      case Bound::Lower:
        result.converged &= w <= tolerance;
        break;
      case Bound::Upper:
        result.converged &= w >= -tolerance;
        break;
      case Bound::Free:
        result.converged &= std::abs(w) <= tolerance;
        break;
      case Bound::Pinned:
        break;
    }
  }
  return result;
}

}  // namespace luxplan::optimize
