// SPDX-License-Identifier: MIT
#include "annealing.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "luxplan/optimize/nnls.h"

namespace luxplan::optimize::detail {
namespace {

// One annealing chain.
struct Chain {
  std::vector<std::uint32_t> best;
  double bestError = std::numeric_limits<double>::infinity();  // of the best state
  double bestCost = std::numeric_limits<double>::infinity();
  std::vector<double> curve;
  int accepted = 0, uphill = 0;
};

Chain anneal(const Weighted& w, const CoverageIndex* index, const DesignSettings& s,
             const RoomTerms& rooms, std::uint64_t seed, Progress& progress) {
  const auto n = static_cast<std::uint32_t>(w.a.cols());
  const auto k = static_cast<std::size_t>(s.lights);
  const bool perRoom = !rooms.lightRoom.empty();
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<std::uint32_t> anyCell(0, n - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto contains = [](const std::vector<std::uint32_t>& state, std::uint32_t c) {
    return std::find(state.begin(), state.end(), c) != state.end();
  };
  // Cells that light no sample can never help: draw among the others (of the light's room when
  // rooms keep their counts).
  std::vector<std::uint32_t> useful;
  std::vector<char> isUseful(n, 0);
  for (std::uint32_t c = 0; c < n; ++c)
    if (w.a.col(c).squaredNorm() > 0) {
      useful.push_back(c);
      isUseful[c] = 1;
    }
  if (useful.size() < k) {
    useful.resize(0);
    std::fill(isUseful.begin(), isUseful.end(), 1);
  }
  auto randomCell = [&](std::size_t light) {
    const std::vector<std::uint32_t>& from =
        perRoom ? rooms.cells[static_cast<std::size_t>(rooms.lightRoom[light])] : useful;
    if (from.empty()) return anyCell(random);
    return from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(random)];
  };
  std::vector<std::uint32_t> state;
  while (state.size() < k) {
    const std::uint32_t c = randomCell(state.size());
    if (!contains(state, c)) state.push_back(c);
  }
  Evaluated current = evaluateCells(w, state, s.maxEmittance, &rooms);
  Chain chain;
  chain.best = state;
  chain.bestError = current.error;
  chain.bestCost = current.cost;
  // Temperature from the cost scale: a tenth of the starting cost, cooled geometrically to a
  // thousandth of that over the run.
  const double t0 = 0.1 * current.cost, t1 = 1e-3 * t0;
  bool randomNext = s.method == Method::RandomSA;
  for (int it = 0; it < s.iterations; ++it) {
    if (it % 64 == 0) progress.check();
    const double temperature =
        t0 * std::pow(t1 / t0, static_cast<double>(it) / std::max(1, s.iterations - 1));
    std::vector<std::uint32_t> next = state;
    const std::size_t out = std::uniform_int_distribution<std::size_t>(0, k - 1)(random);
    std::uint32_t replacement = n;
    if (!randomNext && index) {
      // The paper's mutation: drop one light, fit the rest, and look up cells whose coverage
      // matches what is still missing.
      std::vector<std::uint32_t> rest = state;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(out));
      Eigen::VectorXd residual = w.b;
      if (!rest.empty()) {
        const Eigen::MatrixXd a = columns(w, rest);
        const NnlsResult fit =
            nnls(a, w.b, upperBounds(static_cast<int>(rest.size()), s.maxEmittance));
        residual -= a * fit.x;
      }
      residual = residual.cwiseMax(0.0);
      if (residual.squaredNorm() > 0) {
        // Cells the others hold are left out, and with counts per room those of other rooms:
        // ask for that many more neighbours.
        const int asked = (perRoom ? 4 : 1) * s.nearest + static_cast<int>(rest.size() > 0 ? k : 0);
        std::vector<std::uint32_t> near = index->nearest(residual.cast<float>(), asked);
        near.erase(std::remove_if(near.begin(), near.end(),
                                  [&](std::uint32_t c) {
                                    return contains(rest, c) ||
                                           (perRoom && w.room[c] != rooms.lightRoom[out]);
                                  }),
                   near.end());
        if (near.size() > static_cast<std::size_t>(s.nearest))
          near.resize(static_cast<std::size_t>(s.nearest));
        if (!near.empty())
          replacement =
              near[std::uniform_int_distribution<std::size_t>(0, near.size() - 1)(random)];
      }
    }
    if (replacement == n || contains(next, replacement)) {
      // A random cell; a room whose every cell is taken keeps its light where it is.
      const std::size_t room = perRoom ? static_cast<std::size_t>(rooms.lightRoom[out]) : 0;
      const std::size_t choices =
          perRoom ? rooms.cells[room].size() : (useful.empty() ? n : useful.size());
      // Cells of the pool the layout holds: when it holds them all (a zone or room with as many
      // lights as useful cells), there is nothing to draw.
      std::size_t taken = 0;
      for (std::uint32_t c : state)
        taken += (perRoom ? w.room[c] == rooms.lightRoom[out] : isUseful[c] != 0) ? 1 : 0;
      if (choices <= taken) {
        replacement = state[out];
      } else {
        do replacement = randomCell(out);
        while (contains(next, replacement));
      }
    }
    next[out] = replacement;
    const Evaluated candidate = evaluateCells(w, next, s.maxEmittance, &rooms);
    const double delta = candidate.cost - current.cost;
    const bool accept = delta <= 0 || unit(random) < std::exp(-delta / temperature);
    if (accept) {
      ++chain.accepted;
      state = std::move(next);
      current = candidate;
      // After an accepted uphill move the next mutation is a plain random one (paper §4.2).
      randomNext = s.method == Method::RandomSA || delta > 0;
      if (delta > 0) ++chain.uphill;
    } else {
      randomNext = s.method == Method::RandomSA;
    }
    if (current.cost < chain.bestCost) {
      chain.bestCost = current.cost;
      chain.bestError = current.error;
      chain.best = state;
    }
    chain.curve.push_back(chain.bestCost);
  }
  return chain;
}

}  // namespace

void annealChains(const Weighted& w, const CoverageIndex* index, const DesignSettings& s,
                  const RoomTerms& rooms, DesignResult& result, Progress& progress) {
  const int chains = std::max(1, s.chains);
  std::vector<Chain> runs(static_cast<std::size_t>(chains));
  tbb::parallel_for(0, chains, [&](int c) {
    runs[static_cast<std::size_t>(c)] =
        anneal(w, index, s, rooms, s.seed * 7919 + static_cast<std::uint64_t>(c), progress);
  });
  progress.check();
  const auto bestChain =
      std::min_element(runs.begin(), runs.end(),
                       [](const Chain& a, const Chain& b) { return a.bestCost < b.bestCost; });
  result.cells = bestChain->best;
  result.curve = bestChain->curve;
  result.coarseError = bestChain->bestError;
  result.cost = bestChain->bestCost;
  for (const Chain& c : runs) {
    result.acceptedMoves += c.accepted;
    result.uphillMoves += c.uphill;
  }
}

}  // namespace luxplan::optimize::detail
