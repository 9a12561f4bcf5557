// SPDX-License-Identifier: MIT
// A design judged and scaled against its rooms' targets: Em and U0 per room from the operator,
// and each room's outputs scaled to its Em (and lifted for its U0).
#include <algorithm>
#include <cmath>
#include <limits>

#include "luxplan/core/error.h"
#include "luxplan/optimize/design.h"
#include "weighted_problem.h"

namespace luxplan::optimize {

using detail::roomCount;
using detail::samplesByRoom;

double normalizedError(const Eigen::VectorXd& illuminance, const Goal& goal) {
  const Eigen::VectorXd sqrtW = goal.weight.cwiseMax(0.0).cwiseSqrt();
  const double norm = sqrtW.cwiseProduct(goal.target).norm();
  return norm > 0 ? sqrtW.cwiseProduct(illuminance - goal.target).norm() / norm : 0.0;
}

RoomCompliance roomCompliance(const transport::TransportOperator& op,
                              const Eigen::VectorXd& illuminance, const DesignSettings& settings) {
  const auto byRoom = samplesByRoom(op, roomCount(op, settings), settings);
  RoomCompliance c;
  for (std::size_t r = 0; r < byRoom.size(); ++r) {
    double sum = 0, minimum = std::numeric_limits<double>::infinity();
    for (std::size_t s : byRoom[r]) {
      const double e = settings.maintenanceFactor * illuminance[static_cast<Eigen::Index>(s)];
      sum += e;
      minimum = std::min(minimum, e);
    }
    const double em = byRoom[r].empty() ? 0.0 : sum / static_cast<double>(byRoom[r].size());
    const double u0 = em > 0 ? minimum / em : 0.0;
    c.em.push_back(em);
    c.u0.push_back(u0);
    const RoomTarget target = r < settings.rooms.size() ? settings.rooms[r] : RoomTarget{};
    const bool pass = byRoom[r].empty() || (em >= target.em * (1 - 1e-9) && u0 >= target.u0 - 1e-9);
    c.pass.push_back(pass);
    c.all = c.all && pass;
  }
  return c;
}

// The most a room's lights go over its Em factor for its U0 (scaleToTargets).
constexpr double kMostUniformityLift = 2;

int scaleToTargets(const transport::TransportOperator& op, DesignResult& result,
                   const DesignSettings& settings, const Eigen::VectorXd& background) {
  if (result.emittance.size() == 0) return 0;
  return scaleToTargets(op, op.evaluate(result.positions), result, settings, background);
}

int scaleToTargets(const transport::TransportOperator& op, const Eigen::MatrixXd& columns,
                   DesignResult& result, const DesignSettings& settings,
                   const Eigen::VectorXd& background) {
  const Eigen::Index k = result.emittance.size();
  if (k == 0) return 0;
  if (background.size() != 0)
    LUXPLAN_CHECK_EQ(static_cast<std::size_t>(background.size()), op.samples().size());
  LUXPLAN_CHECK(columns.cols() == k &&
                static_cast<std::size_t>(columns.rows()) == op.samples().size());
  auto total = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return background.size() != 0 ? Eigen::VectorXd(columns * x + background)
                                  : Eigen::VectorXd(columns * x);
  };
  const std::size_t rooms = roomCount(op, settings);
  const auto byRoom = samplesByRoom(op, rooms, settings);
  std::vector<std::vector<Eigen::Index>> lightsOf(rooms);
  for (Eigen::Index j = 0; j < k; ++j) {
    const auto r = static_cast<std::size_t>(result.rooms[static_cast<std::size_t>(j)]);
    if (r < rooms) lightsOf[r].push_back(j);
  }
  // Jacobi rounds: every room's lights by its target over its Em. Light crossing rooms is a
  // small share of a room's own, so the factors converge geometrically.
  int rounds = 0;
  for (; rounds < 50; ++rounds) {
    const Eigen::VectorXd e = total(result.emittance);
    const RoomCompliance c = roomCompliance(op, e, settings);
    double change = 0;
    Eigen::VectorXd next = result.emittance;
    for (std::size_t r = 0; r < rooms; ++r) {
      if (lightsOf[r].empty() || r >= settings.rooms.size() || !(c.em[r] > 0) ||
          !(settings.rooms[r].em > 0))
        continue;
      double f = settings.rooms[r].em / c.em[r];
      const double u0 = settings.rooms[r].u0;
      if (u0 > 0 && !byRoom[r].empty()) {
        // Where the neighbours' light is uneven, the room's own lights dimmed to its Em can leave
        // it short of its U0 though they would meet it on their own: they then go up until the
        // room meets its U0, within their rating (a room they cannot lift stays at its Em).
        Eigen::VectorXd own = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(byRoom[r].size()));
        Eigen::VectorXd rest(own.size());
        for (std::size_t i = 0; i < byRoom[r].size(); ++i) {
          const auto smp = static_cast<Eigen::Index>(byRoom[r][i]);
          for (Eigen::Index j : lightsOf[r])
            own[static_cast<Eigen::Index>(i)] += columns(smp, j) * result.emittance[j];
          rest[static_cast<Eigen::Index>(i)] = e[smp] - own[static_cast<Eigen::Index>(i)];
        }
        auto uniformity = [&](double g) {
          const Eigen::VectorXd v = g * own + rest;
          const double mean = v.mean();
          return mean > 0 ? v.minCoeff() / mean : 0.0;
        };
        if (uniformity(f) < u0) {
          double most = kMostUniformityLift * f;
          for (Eigen::Index j : lightsOf[r])
            if (result.emittance[j] > 0)
              most = std::min(most, settings.maxEmittance / result.emittance[j]);
          if (most > f && uniformity(most) >= u0) {
            double low = f, high = most;
            for (int it = 0; it < 60 && high - low > 1e-12 * high; ++it) {
              const double mid = 0.5 * (low + high);
              (uniformity(mid) >= u0 ? high : low) = mid;
            }
            f = high;
          }
        }
      }
      for (Eigen::Index j : lightsOf[r]) {
        next[j] = std::min(settings.maxEmittance, result.emittance[j] * f);
        if (result.emittance[j] > 0)
          change = std::max(change, std::abs(next[j] / result.emittance[j] - 1));
      }
    }
    result.emittance = next;
    if (change < 1e-9) break;
  }
  // Rounding can leave a room a hair under its target: a last nudge up, within the rating.
  result.emittance = (result.emittance * (1 + 1e-9)).cwiseMin(settings.maxEmittance);
  result.illuminance = columns * result.emittance;
  return rounds + 1;
}

}  // namespace luxplan::optimize
