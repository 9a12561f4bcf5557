// SPDX-License-Identifier: MIT
// Non-negative least squares, min ‖A x − b‖₂ subject to 0 ≤ x ≤ u, by the Lawson–Hanson active-set
// method (Lawson & Hanson, Solving Least Squares Problems, 1974, ch. 23), with the upper bounds
// handled as a second active set (bounded-variable least squares, Stark & Parker 1995).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace luxplan::optimize {

struct NnlsResult {
  Eigen::VectorXd x;      ///< the solution, 0 ≤ x ≤ upper
  double residual = 0;    ///< ‖A x − b‖₂
  int iterations = 0;     ///< outer iterations (variables freed)
  bool converged = false; ///< the KKT conditions hold within the tolerance
};

struct NnlsOptions {
  int maxIterations = 0;     ///< 0: 3 × columns
  double tolerance = 1e-10;  ///< on the gradient, relative to ‖Aᵀ b‖∞
};

/// Solves min ‖A x − b‖₂, x ≥ 0 (and x ≤ upper where given; an entry of +∞ is unbounded).
/// A may be rank-deficient; the solution is then one of the minimisers. Throws
/// std::invalid_argument on mismatched sizes or a negative or NaN bound.
NnlsResult nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                const std::optional<Eigen::VectorXd>& upper = std::nullopt, const NnlsOptions& options = {});

}  // namespace luxplan::optimize
