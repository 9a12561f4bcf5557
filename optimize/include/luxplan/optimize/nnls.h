// SPDX-License-Identifier: MIT
// Non-negative least squares, min ‖A x − b‖₂ subject to 0 ≤ x ≤ u, by the Lawson–Hanson active-set
// method (Lawson & Hanson, Solving Least Squares Problems, 1974, ch. 23), with the upper bounds
// handled as a second active set (bounded-variable least squares, Stark & Parker 1995).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace luxplan::optimize {

struct NnlsResult {
  Eigen::VectorXd x;       ///< the solution, 0 ≤ x ≤ upper
  double residual = 0;     ///< ‖A x − b‖₂
  int iterations = 0;      ///< outer iterations (variables freed)
  bool converged = false;  ///< the KKT conditions hold within the tolerance
};

struct NnlsOptions {
  int maxIterations = 0;     ///< cap on outer iterations (variables freed); 0: 3 × columns
  double tolerance = 1e-10;  ///< on the gradient Aᵀ(b − A x), relative to ‖Aᵀ b‖∞
};

/// Solves min ‖A x − b‖₂, x ≥ 0 (and x ≤ upper where given; an entry of +∞ is unbounded).
/// x is in the units of b per unit of A's entries: for the transport operator T (irradiance in lx
/// at each sample from each candidate at unit emittance) and a goal in lx, x is each candidate's
/// emittance in multiples of that unit. A may be rank-deficient; the solution is then one of the
/// minimisers (a column within 1e-12, as the sine of an angle, of the span of the free columns is
/// treated as dependent on them). A variable whose column is zero, or whose bound is 0, stays 0.
/// A is reduced once by a Householder QR (O(m n²)); the active-set steps then work on the n × n
/// triangle with an updated QR of the free columns, so for m ≫ n a call costs about one QR of A.
/// A result that is not `converged` (iteration cap, or a tolerance below rounding) is still
/// feasible. No shared state: safe to call from several threads. Mismatched sizes, a negative or
/// NaN bound, a non-finite entry in A or b or negative options are the caller's bug: a failed
/// LUXPLAN_CHECK (core/check.h).
NnlsResult nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                const std::optional<Eigen::VectorXd>& upper = std::nullopt,
                const NnlsOptions& options = {});

}  // namespace luxplan::optimize
