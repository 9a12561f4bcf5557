// SPDX-License-Identifier: MIT
#include "refinement.h"

#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "luxplan/core/error.h"
#include "luxplan/optimize/nnls.h"

namespace luxplan::optimize {
namespace detail {

DesignResult refineWith(const transport::TransportOperator& op, const Goal& goal,
                        const DesignSettings& s, const RoomTerms& terms,
                        const std::vector<Vec3>& start, const std::vector<std::int32_t>& rooms,
                        bool hybrid, std::size_t first, std::size_t last) {
  LUXPLAN_CHECK(first <= last && last <= op.samples().size() &&
                static_cast<std::size_t>(goal.target.size()) == last - first);
  const auto t0 = Clock::now();
  const Eigen::VectorXd sqrtW = goal.weight.cwiseMax(0.0).cwiseSqrt();
  const Eigen::VectorXd b = sqrtW.cwiseProduct(goal.target);
  const double bNorm = b.norm();
  const std::size_t k = start.size();
  const double cell = op.candidates().spacing;
  // Heights move only when the candidates fill a volume (free mounting).
  bool volume = false;
  for (std::size_t c = 1; c < op.candidates().size() && !volume; ++c)
    volume = std::abs(op.candidates().positions[c].z() - op.candidates().positions[0].z()) > 1e-9 &&
             op.candidates().room[c] == op.candidates().room[0];
  const std::size_t perLight = volume ? 3 : 2;
  DesignResult result;
  result.rooms = rooms;
  // The annealing's cost: the normalised error, plus the room terms when weighted.
  auto costOf = [&](double error, const Eigen::MatrixXd& a, const Eigen::VectorXd& emittance) {
    return terms.active() ? error + roomCost(sqrtW, a, emittance, rooms, terms) : error;
  };
  double best = std::numeric_limits<double>::infinity(), bestError = best;
  std::vector<Vec3> bestPositions = start;
  Eigen::VectorXd bestEmittance;

  auto positionsOf = [&](const std::vector<double>& x) {
    std::vector<Vec3> p = start;
    for (std::size_t j = 0; j < k; ++j)
      for (std::size_t d = 0; d < perLight; ++d)
        p[j][static_cast<Eigen::Index>(d)] += x[j * perLight + d];
    return p;
  };
  // The emittances from the coarse fit start the non-hybrid variant.
  Eigen::VectorXd startEmittance;
  {
    const Eigen::MatrixXd m = op.evaluate(start, first, last);
    const Eigen::MatrixXd a = sqrtW.asDiagonal() * m;
    startEmittance = nnls(a, b, upperBounds(static_cast<int>(k), s.maxEmittance)).x;
  }
  // The normalised error of columns `a` (weighted) with `emittance`: the hybrid variant fits
  // the emittances by NNLS first, the joint one takes them as given.
  auto fitError = [&](const Eigen::MatrixXd& a, Eigen::VectorXd& emittance) {
    if (!hybrid) return (a * emittance - b).norm() / bNorm;
    const NnlsResult fit = nnls(a, b, upperBounds(static_cast<int>(k), s.maxEmittance));
    emittance = fit.x;
    return fit.residual / bNorm;
  };
  transport::NearCandidateColumns near(op, first, last);
  auto objective = [&](const std::vector<double>& x) {
    const std::vector<Vec3> p = positionsOf(x);
    if (s.allowed)
      for (std::size_t j = 0; j < k; ++j)
        if (!s.allowed(p[j], rooms[j])) return 10.0 + best;  // outside free space: much worse
    const Eigen::MatrixXd a =
        sqrtW.asDiagonal() *
        (s.interpolatedRefinement ? near.evaluate(p) : op.evaluate(p, first, last));
    Eigen::VectorXd emittance;
    if (!hybrid) {
      emittance.resize(static_cast<Eigen::Index>(k));
      for (std::size_t j = 0; j < k; ++j)
        emittance[static_cast<Eigen::Index>(j)] = x[k * perLight + j];
    }
    const double error = fitError(a, emittance);
    ++result.refineEvaluations;
    const double cost = costOf(error, a, emittance);
    if (cost < best) {
      best = cost;
      bestError = error;
      bestPositions = p;
      bestEmittance = emittance;
    }
    result.refineCurve.push_back(best);
    return cost;
  };
  const std::size_t dims = k * perLight + (hybrid ? 0 : k);
  std::vector<double> x(dims, 0.0), lower(dims, -cell), upper(dims, cell), step(dims, 0.5 * cell);
  if (!hybrid)
    for (std::size_t j = 0; j < k; ++j) {
      const double e = startEmittance[static_cast<Eigen::Index>(j)];
      x[k * perLight + j] = e;
      lower[k * perLight + j] = 0;
      upper[k * perLight + j] =
          std::isfinite(s.maxEmittance) ? s.maxEmittance : std::max(1.0, 10 * e);
      step[k * perLight + j] = std::max(0.05, 0.25 * e);
    }
  nlopt::opt opt(nlopt::LN_NELDERMEAD, static_cast<unsigned>(dims));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_initial_step(step);
  opt.set_maxeval(std::max(1, s.refineEvaluations));
  opt.set_xtol_abs(1e-4 * cell);
  opt.set_min_objective([](const std::vector<double>& v, std::vector<double>&,
                           void* data) { return (*static_cast<decltype(objective)*>(data))(v); },
                        &objective);
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // The simplex collapsed: the best point seen stands.
  }
  if (bestEmittance.size() == 0) {
    // No evaluated layout was allowed (not even the start): the coarse one stands.
    bestPositions = start;
    bestEmittance = startEmittance;
    const Eigen::MatrixXd a = sqrtW.asDiagonal() * op.evaluate(start, first, last);
    bestError = (a * startEmittance - b).norm() / bNorm;
    best = costOf(bestError, a, startEmittance);
  }
  if (s.interpolatedRefinement && bestEmittance.size() > 0) {
    // The best layout's error and cost on its computed columns: the interpolated ones guided
    // the search, and its result is compared with the coarse layout's (adoptRefinement).
    const Eigen::MatrixXd a = sqrtW.asDiagonal() * op.evaluate(bestPositions, first, last);
    bestError = fitError(a, bestEmittance);
    best = costOf(bestError, a, bestEmittance);
  }
  result.positions = bestPositions;
  result.emittance = bestEmittance;
  result.error = bestError;
  result.cost = best;
  result.illuminance = op.evaluate(bestPositions) * bestEmittance;
  result.refineSeconds = since(t0);
  return result;
}

void adoptRefinement(DesignResult& result, DesignResult refined) {
  if (refined.cost <= result.cost) {
    result.positions = std::move(refined.positions);
    result.emittance = std::move(refined.emittance);
    result.cost = refined.cost;
  }
  result.refineCurve = std::move(refined.refineCurve);
  result.refineEvaluations = refined.refineEvaluations;
  result.refineSeconds = refined.refineSeconds;
}

}  // namespace detail

DesignResult refineLayout(const transport::TransportOperator& op, const Goal& goal,
                          const DesignSettings& s, const std::vector<Vec3>& start,
                          const std::vector<std::int32_t>& rooms, bool hybrid) {
  return detail::refineWith(op, goal, s, detail::costTerms(op, goal, s), start, rooms, hybrid, 0,
                            op.samples().size());
}

}  // namespace luxplan::optimize
