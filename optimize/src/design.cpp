// SPDX-License-Identifier: MIT
// Inverse lighting design: simulated annealing over candidate cells with NNLS emittances and
// the coverage-index mutation, Nelder–Mead refinement, and the uniform-array baseline.
#include "luxplan/optimize/design.h"

#include <nlopt.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>

#include "luxplan/core/error.h"
#include "luxplan/optimize/nnls.h"

namespace luxplan::optimize {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The problem in weighted form: A = √w ⊙ T (samples × candidates, float) and b = √w ⊙ g.
struct Weighted {
  Eigen::MatrixXf a;
  Eigen::VectorXd sqrtW;
  Eigen::VectorXd b;
  double bNorm = 0;
  std::vector<std::int32_t> room;   // of each column
  std::vector<std::uint32_t> cell;  // candidate of each column (a room's problem holds its own)
};

Weighted weighted(const transport::TransportOperator& op, const Goal& goal) {
  const std::size_t samples = op.samples().size();
  if (static_cast<std::size_t>(goal.target.size()) != samples || static_cast<std::size_t>(goal.weight.size()) != samples)
    throw Error("inverse design", "the goal has " + std::to_string(goal.target.size()) + " values for " +
                                      std::to_string(samples) + " samples");
  Weighted w;
  w.sqrtW = goal.weight.cwiseMax(0.0).cwiseSqrt();
  w.b = w.sqrtW.cwiseProduct(goal.target);
  w.bNorm = w.b.norm();
  if (!(w.bNorm > 0)) throw Error("inverse design", "the goal is zero everywhere");
  w.room = op.candidates().room;
  w.cell.resize(w.room.size());
  std::iota(w.cell.begin(), w.cell.end(), 0U);
  const auto& T = op.matrix();
  w.a = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(samples), static_cast<Eigen::Index>(T.cols()));
  const Eigen::VectorXf sqrtWf = w.sqrtW.cast<float>();
  for (std::size_t c = 0; c < T.cols(); ++c)
    T.forEachSegment(c, [&](std::size_t first, const float* values, std::size_t count) {
      for (std::size_t k = 0; k < count; ++k)
        w.a(static_cast<Eigen::Index>(first + k), static_cast<Eigen::Index>(c)) = values[k] * sqrtWf[static_cast<Eigen::Index>(first + k)];
    });
  return w;
}

// One room's problem (designRoom): the rows of the room's samples that carry weight, the columns
// of the room's candidates, and the goal less the light the other rooms' lights give there
// (`background`, computed lx), at least 0. `rows` receives the samples of the rows.
// `zoneRows`/`zoneCells`, when given, restrict it to those samples and candidates of the room
// (one zone of a large room, designRoom()).
Weighted roomProblem(const transport::TransportOperator& op, const Goal& goal, std::size_t room,
                     const Eigen::VectorXd& background, std::vector<Eigen::Index>& rows,
                     const std::vector<Eigen::Index>* zoneRows = nullptr,
                     const std::vector<std::uint32_t>* zoneCells = nullptr) {
  const std::size_t samples = op.samples().size();
  if (static_cast<std::size_t>(goal.target.size()) != samples || static_cast<std::size_t>(goal.weight.size()) != samples ||
      static_cast<std::size_t>(background.size()) != samples)
    throw Error("inverse design", "the goal or the background does not have one value per sample (" +
                                      std::to_string(samples) + ")");
  const transport::CandidateSet& cs = op.candidates();
  if (room + 1 >= cs.roomStart.size() || cs.roomStart[room + 1] == cs.roomStart[room])
    throw Error("inverse design", "room " + std::to_string(room) + " has no candidate cells");
  rows.clear();
  if (zoneRows)
    rows = *zoneRows;
  else
    for (std::size_t s = 0; s < samples; ++s)
      if (op.samples()[s].room == static_cast<std::int32_t>(room) && goal.weight[static_cast<Eigen::Index>(s)] > 0)
        rows.push_back(static_cast<Eigen::Index>(s));
  if (rows.empty()) throw Error("inverse design", "room " + std::to_string(room) + " has no weighted sample");
  std::vector<Eigen::Index> row(samples, -1);
  for (std::size_t i = 0; i < rows.size(); ++i) row[static_cast<std::size_t>(rows[i])] = static_cast<Eigen::Index>(i);
  const std::size_t first = cs.roomStart[room], last = cs.roomStart[room + 1];
  Weighted w;
  const auto m = static_cast<Eigen::Index>(rows.size());
  w.sqrtW.resize(m);
  w.b.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    w.sqrtW[i] = std::sqrt(goal.weight[rows[static_cast<std::size_t>(i)]]);
    const Eigen::Index s = rows[static_cast<std::size_t>(i)];
    w.b[i] = w.sqrtW[i] * std::max(0.0, goal.target[s] - background[s]);
  }
  w.bNorm = w.b.norm();
  if (!(w.bNorm > 0)) {
    // The neighbours already give the room its goal: errors are measured against the goal itself.
    for (Eigen::Index i = 0; i < m; ++i) w.bNorm += std::pow(w.sqrtW[i] * goal.target[rows[static_cast<std::size_t>(i)]], 2);
    w.bNorm = std::sqrt(w.bNorm);
    if (!(w.bNorm > 0)) throw Error("inverse design", "the goal is zero in room " + std::to_string(room));
  }
  std::vector<std::uint32_t> cells;
  if (zoneCells)
    cells = *zoneCells;
  else
    for (std::size_t c = first; c < last; ++c) cells.push_back(static_cast<std::uint32_t>(c));
  w.a = Eigen::MatrixXf::Zero(m, static_cast<Eigen::Index>(cells.size()));
  const auto& T = op.matrix();
  for (std::size_t j = 0; j < cells.size(); ++j) {
    const std::uint32_t c = cells[j];
    w.room.push_back(cs.room[c]);
    w.cell.push_back(c);
    T.forEachSegment(c, [&](std::size_t from, const float* values, std::size_t count) {
      for (std::size_t k = 0; k < count; ++k) {
        const Eigen::Index i = row[from + k];
        if (i >= 0) w.a(i, static_cast<Eigen::Index>(j)) = values[k] * static_cast<float>(w.sqrtW[i]);
      }
    });
  }
  return w;
}

std::optional<Eigen::VectorXd> upperBounds(int k, double maxEmittance) {
  if (!std::isfinite(maxEmittance)) return std::nullopt;
  return Eigen::VectorXd::Constant(k, maxEmittance);
}

// Columns `cells` of A as a double matrix.
Eigen::MatrixXd columns(const Weighted& w, const std::vector<std::uint32_t>& cells) {
  Eigen::MatrixXd m(w.a.rows(), static_cast<Eigen::Index>(cells.size()));
  for (std::size_t j = 0; j < cells.size(); ++j) m.col(static_cast<Eigen::Index>(j)) = w.a.col(cells[j]).cast<double>();
  return m;
}

// What annealing needs to know of the rooms: where each light may go (room targets keep a
// count per room) and the room terms of the cost (uniformity and power).
struct RoomTerms {
  std::vector<std::int32_t> lightRoom;              // per light of the state; empty: unconstrained
  std::vector<std::vector<std::uint32_t>> cells;    // per room: the cells that light some sample
  std::vector<std::vector<Eigen::Index>> samples;   // per room: its samples (room terms only)
  std::vector<double> share, u0, em;                // per room: share of the goal weight, U0 and Em target
  double weight = 0;                                // of the uniformity term
  double powerWeight = 0, referenceEmittance = 1;   // of the power term
  double maintenanceFactor = 1, maxEmittance = std::numeric_limits<double>::infinity();
  Eigen::VectorXd offset;  // per row: illuminance from lights outside the state (computed lx); empty: none
  bool active() const { return weight > 0 || powerWeight > 0; }
};

struct Evaluated {
  double error = 0;  // normalised illumination difference
  double cost = 0;   // error + the room terms
  Eigen::VectorXd emittance;
};

// The room terms of the cost for the layout as it will be judged, each room's lights (`room`
// of each column) scaled to its Em target as scaleToTargets() does (light from the neighbours
// changes a room's U0 when its own lights are scaled): the uniformity term, weight × Σ over
// rooms with a U0 target of share × max(0, 1 − U0 / target), plus the power term, powerWeight
// × Σ emittance / referenceEmittance. `a` holds the weighted columns √w ⊙ T, so √w is divided
// out; `rooms.offset` is added (the light of the other rooms' lights in a room's problem).
double roomCost(const Eigen::VectorXd& sqrtW, const Eigen::MatrixXd& a, Eigen::VectorXd x,
                const std::vector<std::int32_t>& room, const RoomTerms& rooms) {
  const std::size_t n = rooms.samples.size();
  std::vector<double> mean(n), minimum(n);
  Eigen::VectorXd e;
  auto statistics = [&] {
    e = a * x;
    for (std::size_t r = 0; r < n; ++r) {
      double total = 0, least = std::numeric_limits<double>::infinity();
      std::size_t counted = 0;
      for (Eigen::Index smp : rooms.samples[r]) {
        if (!(sqrtW[smp] > 0)) continue;
        const double value = e[smp] / sqrtW[smp] + (rooms.offset.size() > 0 ? rooms.offset[smp] : 0.0);
        total += value;
        least = std::min(least, value);
        ++counted;
      }
      mean[r] = counted > 0 ? total / static_cast<double>(counted) : 0.0;
      minimum[r] = least;
    }
  };
  statistics();
  for (int round = 0; round < 20; ++round) {
    double change = 0;
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const auto r = static_cast<std::size_t>(room[static_cast<std::size_t>(j)]);
      if (r >= n || !(mean[r] > 0) || !(rooms.em[r] > 0)) continue;
      const double f = rooms.em[r] / (rooms.maintenanceFactor * mean[r]);
      const double next = std::min(rooms.maxEmittance, x[j] * f);
      if (x[j] > 0) change = std::max(change, std::abs(next / x[j] - 1));
      x[j] = next;
    }
    if (change < 1e-4) break;
    statistics();
  }
  double shortfall = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (rooms.samples[r].empty() || !(rooms.u0[r] > 0)) continue;
    const double u0 = mean[r] > 0 ? minimum[r] / mean[r] : 0.0;
    shortfall += rooms.share[r] * std::max(0.0, 1.0 - u0 / rooms.u0[r]);
  }
  return rooms.weight * shortfall + rooms.powerWeight * x.sum() / rooms.referenceEmittance;
}

Evaluated evaluateCells(const Weighted& w, const std::vector<std::uint32_t>& cells, double maxEmittance,
                        const RoomTerms* rooms = nullptr) {
  const Eigen::MatrixXd a = columns(w, cells);
  const NnlsResult r = nnls(a, w.b, upperBounds(static_cast<int>(cells.size()), maxEmittance));
  Evaluated e{r.residual / w.bNorm, r.residual / w.bNorm, r.x};
  if (rooms && rooms->active()) {
    std::vector<std::int32_t> room;
    for (std::uint32_t c : cells) room.push_back(w.room[c]);
    e.cost += roomCost(w.sqrtW, a, r.x, room, *rooms);
  }
  return e;
}

// One annealing chain.
struct Chain {
  std::vector<std::uint32_t> best;
  double bestError = std::numeric_limits<double>::infinity();  // of the best state
  double bestCost = std::numeric_limits<double>::infinity();
  std::vector<double> curve;
  int accepted = 0, uphill = 0;
};

Chain anneal(const Weighted& w, const CoverageIndex* index, const DesignSettings& s, const RoomTerms& rooms,
             std::uint64_t seed, Progress& progress) {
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
    const double temperature = t0 * std::pow(t1 / t0, static_cast<double>(it) / std::max(1, s.iterations - 1));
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
        const NnlsResult fit = nnls(a, w.b, upperBounds(static_cast<int>(rest.size()), s.maxEmittance));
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
                                    return contains(rest, c) || (perRoom && w.room[c] != rooms.lightRoom[out]);
                                  }),
                   near.end());
        if (near.size() > static_cast<std::size_t>(s.nearest)) near.resize(static_cast<std::size_t>(s.nearest));
        if (!near.empty()) replacement = near[std::uniform_int_distribution<std::size_t>(0, near.size() - 1)(random)];
      }
    }
    if (replacement == n || contains(next, replacement)) {
      // A random cell; a room whose every cell is taken keeps its light where it is.
      const std::size_t room = perRoom ? static_cast<std::size_t>(rooms.lightRoom[out]) : 0;
      const std::size_t choices = perRoom ? rooms.cells[room].size() : (useful.empty() ? n : useful.size());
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

// Room of each sample, and the samples of each room.
std::vector<std::vector<std::size_t>> samplesByRoom(const transport::TransportOperator& op, std::size_t rooms,
                                                   const DesignSettings& settings) {
  std::vector<std::vector<std::size_t>> byRoom(rooms);
  for (std::size_t s = 0; s < op.samples().size(); ++s) {
    if (s < settings.excludedSamples.size() && settings.excludedSamples[s]) continue;
    const std::int32_t r = op.samples()[s].room;
    if (r >= 0 && static_cast<std::size_t>(r) < rooms) byRoom[static_cast<std::size_t>(r)].push_back(s);
  }
  return byRoom;
}

std::size_t roomCount(const transport::TransportOperator& op, const DesignSettings& s) {
  std::size_t rooms = s.rooms.size();
  for (std::int32_t r : op.candidates().room) rooms = std::max(rooms, static_cast<std::size_t>(r + 1));
  return rooms;
}

// The room terms of the cost (inactive when neither is weighted).
RoomTerms costTerms(const transport::TransportOperator& op, const Goal& goal, const DesignSettings& s) {
  RoomTerms t;
  t.weight = s.uniformityWeight;
  t.powerWeight = s.powerWeight;
  if (s.powerWeight > 0 && !(s.referenceEmittance > 0))
    throw Error("inverse design", "the power term needs a positive reference emittance");
  t.referenceEmittance = s.referenceEmittance;
  if (!t.active()) return t;
  const std::size_t rooms = std::max(roomCount(op, s), s.perRoom.size());
  const auto byRoom = samplesByRoom(op, rooms, s);
  const double total = goal.weight.cwiseMax(0.0).sum();
  t.maintenanceFactor = s.maintenanceFactor;
  t.maxEmittance = s.maxEmittance;
  t.samples.resize(rooms);
  t.share.assign(rooms, 0.0);
  t.u0.assign(rooms, 0.0);
  t.em.assign(rooms, 0.0);
  for (std::size_t r = 0; r < rooms && r < s.rooms.size(); ++r) {
    t.u0[r] = s.rooms[r].u0;
    t.em[r] = s.rooms[r].em;
    for (std::size_t smp : byRoom[r]) {
      t.samples[r].push_back(static_cast<Eigen::Index>(smp));
      t.share[r] += std::max(0.0, goal.weight[static_cast<Eigen::Index>(smp)]) / std::max(total, 1e-300);
    }
  }
  return t;
}

// The room terms of annealing: the cost terms, and counts per room (checked against the
// cells each room has).
RoomTerms roomTerms(const transport::TransportOperator& op, const Weighted& w, const Goal& goal,
                    const DesignSettings& s) {
  RoomTerms t = costTerms(op, goal, s);
  const std::size_t rooms = std::max(roomCount(op, s), s.perRoom.size());
  t.cells.resize(rooms);
  for (std::uint32_t c = 0; c < w.a.cols(); ++c)
    if (w.room[c] >= 0 && w.a.col(c).squaredNorm() > 0) t.cells[static_cast<std::size_t>(w.room[c])].push_back(c);
  if (!s.perRoom.empty()) {
    int sum = 0;
    for (std::size_t r = 0; r < s.perRoom.size(); ++r) {
      const int n = s.perRoom[r];
      if (n < 0 || static_cast<std::size_t>(n) > t.cells[r].size())
        throw Error("inverse design", "room " + std::to_string(r) + " cannot hold " + std::to_string(n) +
                                          " lights: " + std::to_string(t.cells[r].size()) +
                                          " of its candidate cells light the goal's samples");
      for (int j = 0; j < n; ++j) t.lightRoom.push_back(static_cast<std::int32_t>(r));
      sum += n;
    }
    if (sum != s.lights)
      throw Error("inverse design", "the lights per room add up to " + std::to_string(sum) + ", not " +
                                        std::to_string(s.lights));
  }
  return t;
}

// A regular array of `n` cells in room `room`, each the room's candidate nearest its array
// point: ny rows of nx, the shape whose cells are closest to square on the room's candidates'
// bounding box, every row full but the middle one, which holds what is left, evenly spaced (a
// row left short at one end would leave a dark corner).
std::vector<std::uint32_t> arrayCells(const transport::CandidateSet& cs, std::size_t room, int n) {
  std::vector<std::uint32_t> cells;
  if (n <= 0 || room + 1 >= cs.roomStart.size()) return cells;
  const std::size_t first = cs.roomStart[room], last = cs.roomStart[room + 1];
  if (first == last) return cells;
  Eigen::AlignedBox2d box;
  for (std::size_t c = first; c < last; ++c) box.extend(cs.positions[c].head<2>());
  const double width = std::max(1e-6, box.sizes().x()), depth = std::max(1e-6, box.sizes().y());
  int nx = 1, ny = n;
  double best = std::numeric_limits<double>::infinity();
  for (int x = 1; x <= n; ++x) {
    const int y = (n + x - 1) / x;
    const double shape = (width / x) / (depth / y);
    const double score = std::max(shape, 1 / shape);
    if (score < best - 1e-9) {
      best = score;
      nx = x;
      ny = y;
    }
  }
  const int shortRow = ny / 2, inShortRow = n - nx * (ny - 1);
  for (int j = 0; j < ny; ++j) {
    const int m = j == shortRow ? inShortRow : nx;
    for (int i = 0; i < m; ++i) {
      const Vec2 target = box.min() + Vec2((i + 0.5) / m * width, (j + 0.5) / ny * depth);
      std::uint32_t bestCell = static_cast<std::uint32_t>(first);
      double bestDistance = std::numeric_limits<double>::infinity();
      for (std::size_t c = first; c < last; ++c) {
        const double d = (cs.positions[c].head<2>() - target).squaredNorm();
        if (d < bestDistance && std::find(cells.begin(), cells.end(), c) == cells.end()) {
          bestDistance = d;
          bestCell = static_cast<std::uint32_t>(c);
        }
      }
      cells.push_back(bestCell);
    }
  }
  return cells;
}

// The uniform-array baseline: per room an array of `perRoom[r]` cells (arrayCells), one common
// output per room by NNLS.
DesignResult uniformArray(const transport::TransportOperator& op, const Weighted& w, const DesignSettings& s,
                          const std::vector<int>& perRoom) {
  const transport::CandidateSet& cs = op.candidates();
  DesignResult result;
  std::vector<std::vector<std::uint32_t>> groups;
  for (std::size_t r = 0; r + 1 < cs.roomStart.size() && r < perRoom.size(); ++r) {
    std::vector<std::uint32_t> cells = arrayCells(cs, r, perRoom[r]);
    if (!cells.empty()) groups.push_back(std::move(cells));
  }
  // One column per room: the sum of its array's columns.
  Eigen::MatrixXd a(w.a.rows(), static_cast<Eigen::Index>(groups.size()));
  for (std::size_t g = 0; g < groups.size(); ++g) {
    a.col(static_cast<Eigen::Index>(g)).setZero();
    for (std::uint32_t c : groups[g]) a.col(static_cast<Eigen::Index>(g)) += w.a.col(c).cast<double>();
  }
  const NnlsResult fit = nnls(a, w.b, upperBounds(static_cast<int>(groups.size()), s.maxEmittance));
  std::vector<double> emittance;
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (std::uint32_t c : groups[g]) {
      result.cells.push_back(c);
      result.positions.push_back(cs.positions[c]);
      result.rooms.push_back(cs.room[c]);
      emittance.push_back(fit.x[static_cast<Eigen::Index>(g)]);
    }
  result.emittance = Eigen::Map<const Eigen::VectorXd>(emittance.data(), static_cast<Eigen::Index>(emittance.size()));
  result.coarseError = result.error = fit.residual / w.bNorm;
  return result;
}

// The Lin et al. 2013 baseline. Cells are grouped into a hierarchy of cubes (2^l cells a side);
// from the coarsest level with at most 256 cubes down to single cells, NNLS over the active
// cubes (each stands for the mean of its cells' columns) switches cubes off (clamping) and the
// lit ones are subdivided. The lit cells of the finest level are then clustered to k by
// emittance-weighted k-means, each cluster becoming the lit cell nearest its centroid.
std::vector<std::uint32_t> lin2013Cells(const transport::TransportOperator& op, const Weighted& w,
                                        const DesignSettings& s) {
  const transport::CandidateSet& cs = op.candidates();
  const double h = cs.spacing > 0 ? cs.spacing : 1.0;
  // Column c of `w` is candidate w.cell[c].
  auto position = [&](std::size_t c) -> const Vec3& { return cs.positions[w.cell[c]]; };
  Eigen::AlignedBox3d box;
  for (std::size_t c = 0; c < w.cell.size(); ++c) box.extend(position(c));
  auto key = [&](std::size_t c, int level) {
    const double size = h * static_cast<double>(1 << level);
    const Eigen::Array3d q = ((position(c) - box.min()) / size).array().floor();
    return std::array<long, 4>{static_cast<long>(q.x()), static_cast<long>(q.y()), static_cast<long>(q.z()),
                               static_cast<long>(w.room[c])};  // cubes do not span rooms
  };
  auto groupBy = [&](const std::vector<std::uint32_t>& cells, int level) {
    std::map<std::array<long, 4>, std::vector<std::uint32_t>> groups;
    for (std::uint32_t c : cells) groups[key(c, level)].push_back(c);
    std::vector<std::vector<std::uint32_t>> out;
    for (auto& [k, g] : groups) out.push_back(std::move(g));
    return out;
  };
  std::vector<std::uint32_t> all;
  for (std::uint32_t c = 0; c < w.a.cols(); ++c)
    if (w.a.col(c).squaredNorm() > 0) all.push_back(c);
  int level = 0;
  while (groupBy(all, level).size() > 256 && level < 20) ++level;
  std::vector<std::vector<std::uint32_t>> active = groupBy(all, level);
  std::vector<std::uint32_t> lit;
  Eigen::VectorXd litEmittance;
  for (;; --level) {
    Eigen::MatrixXd a(w.a.rows(), static_cast<Eigen::Index>(active.size()));
    for (std::size_t g = 0; g < active.size(); ++g) {
      a.col(static_cast<Eigen::Index>(g)).setZero();
      for (std::uint32_t c : active[g]) a.col(static_cast<Eigen::Index>(g)) += w.a.col(c).cast<double>();
      a.col(static_cast<Eigen::Index>(g)) /= static_cast<double>(active[g].size());
    }
    const NnlsResult fit = nnls(a, w.b);
    const double top = fit.x.size() > 0 ? fit.x.maxCoeff() : 0.0;
    std::vector<std::vector<std::uint32_t>> kept;
    std::vector<double> keptX;
    for (std::size_t g = 0; g < active.size(); ++g)
      if (fit.x[static_cast<Eigen::Index>(g)] > 1e-9 * top) {
        kept.push_back(active[g]);
        keptX.push_back(fit.x[static_cast<Eigen::Index>(g)]);
      }
    if (level == 0 || kept.empty()) {
      for (std::size_t g = 0; g < kept.size(); ++g) lit.push_back(kept[g].front());
      litEmittance = Eigen::Map<Eigen::VectorXd>(keptX.data(), static_cast<Eigen::Index>(keptX.size()));
      break;
    }
    active.clear();
    for (const auto& cube : kept)
      for (auto& child : groupBy(cube, level - 1)) active.push_back(std::move(child));
  }
  const auto k = static_cast<std::size_t>(s.lights);
  if (lit.size() <= k) return lit;
  // Emittance-weighted k-means of the lit cells, seeded with the k brightest.
  std::vector<std::size_t> order(lit.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return litEmittance[a] > litEmittance[b]; });
  std::vector<Vec3> centre;
  for (std::size_t j = 0; j < k; ++j) centre.push_back(position(lit[order[j]]));
  std::vector<std::size_t> cluster(lit.size(), 0);
  for (int it = 0; it < 30; ++it) {
    for (std::size_t i = 0; i < lit.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < k; ++j) {
        const double d = (position(lit[i]) - centre[j]).squaredNorm();
        if (d < best) {
          best = d;
          cluster[i] = j;
        }
      }
    }
    std::vector<Vec3> sum(k, Vec3::Zero());
    std::vector<double> weight(k, 0.0);
    for (std::size_t i = 0; i < lit.size(); ++i) {
      sum[cluster[i]] += litEmittance[static_cast<Eigen::Index>(i)] * position(lit[i]);
      weight[cluster[i]] += litEmittance[static_cast<Eigen::Index>(i)];
    }
    for (std::size_t j = 0; j < k; ++j)
      if (weight[j] > 0) centre[j] = sum[j] / weight[j];
  }
  // Each cluster's light: its lit cell nearest the weighted centroid (a cell in free space).
  std::vector<std::uint32_t> cells;
  for (std::size_t j = 0; j < k; ++j) {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t pick = lit[order[j]];
    for (std::size_t i = 0; i < lit.size(); ++i) {
      const double d = (position(lit[i]) - centre[j]).squaredNorm();
      if (cluster[i] == j && d < best && std::find(cells.begin(), cells.end(), lit[i]) == cells.end()) {
        best = d;
        pick = lit[i];
      }
    }
    if (std::find(cells.begin(), cells.end(), pick) == cells.end()) cells.push_back(pick);
  }
  return cells;
}

}  // namespace

const char* toString(Method method) {
  switch (method) {
    case Method::CoverageSA: return "coverage-sa";
    case Method::RandomSA: return "random-sa";
    case Method::Uniform: return "uniform";
    case Method::Lin2013: return "lin2013";
  }
  return "?";
}

Method parseMethod(const std::string& text) {
  for (Method m : {Method::CoverageSA, Method::RandomSA, Method::Uniform, Method::Lin2013})
    if (text == toString(m)) return m;
  throw Error("--method", "\"" + text + "\" is not a method: use coverage-sa, random-sa, uniform or lin2013");
}

double normalizedError(const Eigen::VectorXd& illuminance, const Goal& goal) {
  const Eigen::VectorXd sqrtW = goal.weight.cwiseMax(0.0).cwiseSqrt();
  const double norm = sqrtW.cwiseProduct(goal.target).norm();
  return norm > 0 ? sqrtW.cwiseProduct(illuminance - goal.target).norm() / norm : 0.0;
}

RoomCompliance roomCompliance(const transport::TransportOperator& op, const Eigen::VectorXd& illuminance,
                              const DesignSettings& settings) {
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

int scaleToTargets(const transport::TransportOperator& op, DesignResult& result, const DesignSettings& settings,
                   const Eigen::VectorXd& background) {
  if (result.emittance.size() == 0) return 0;
  return scaleToTargets(op, op.evaluate(result.positions), result, settings, background);
}

int scaleToTargets(const transport::TransportOperator& op, const Eigen::MatrixXd& columns, DesignResult& result,
                   const DesignSettings& settings, const Eigen::VectorXd& background) {
  const Eigen::Index k = result.emittance.size();
  if (k == 0) return 0;
  if (background.size() != 0 && static_cast<std::size_t>(background.size()) != op.samples().size())
    throw Error("inverse design", "the background has " + std::to_string(background.size()) + " values for " +
                                      std::to_string(op.samples().size()) + " samples");
  LUXPLAN_CHECK(columns.cols() == k && static_cast<std::size_t>(columns.rows()) == op.samples().size());
  auto total = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return background.size() != 0 ? Eigen::VectorXd(columns * x + background) : Eigen::VectorXd(columns * x);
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
      if (lightsOf[r].empty() || r >= settings.rooms.size() || !(c.em[r] > 0) || !(settings.rooms[r].em > 0)) continue;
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
          for (Eigen::Index j : lightsOf[r]) own[static_cast<Eigen::Index>(i)] += columns(smp, j) * result.emittance[j];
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
            if (result.emittance[j] > 0) most = std::min(most, settings.maxEmittance / result.emittance[j]);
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
        if (result.emittance[j] > 0) change = std::max(change, std::abs(next[j] / result.emittance[j] - 1));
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

namespace {

// The refinement with the cost's room terms given (a room's problem adds its background), on
// the samples [first, last): `goal` and the terms' rows are those rows, the result's
// illuminance is at every sample.
DesignResult refineWith(const transport::TransportOperator& op, const Goal& goal, const DesignSettings& s,
                        const RoomTerms& terms, const std::vector<Vec3>& start,
                        const std::vector<std::int32_t>& rooms, bool hybrid, std::size_t first, std::size_t last) {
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
      for (std::size_t d = 0; d < perLight; ++d) p[j][static_cast<Eigen::Index>(d)] += x[j * perLight + d];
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
        sqrtW.asDiagonal() * (s.interpolatedRefinement ? near.evaluate(p) : op.evaluate(p, first, last));
    Eigen::VectorXd emittance;
    if (!hybrid) {
      emittance.resize(static_cast<Eigen::Index>(k));
      for (std::size_t j = 0; j < k; ++j) emittance[static_cast<Eigen::Index>(j)] = x[k * perLight + j];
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
      upper[k * perLight + j] = std::isfinite(s.maxEmittance) ? s.maxEmittance : std::max(1.0, 10 * e);
      step[k * perLight + j] = std::max(0.05, 0.25 * e);
    }
  nlopt::opt opt(nlopt::LN_NELDERMEAD, static_cast<unsigned>(dims));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_initial_step(step);
  opt.set_maxeval(std::max(1, s.refineEvaluations));
  opt.set_xtol_abs(1e-4 * cell);
  opt.set_min_objective(
      [](const std::vector<double>& v, std::vector<double>&, void* data) {
        return (*static_cast<decltype(objective)*>(data))(v);
      },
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

// Independent chains in parallel; the best one's cells (columns of `w`), curve and cost go to
// `result`, with every chain's move counts.
void annealChains(const Weighted& w, const CoverageIndex* index, const DesignSettings& s, const RoomTerms& rooms,
                  DesignResult& result, Progress& progress) {
  const int chains = std::max(1, s.chains);
  std::vector<Chain> runs(static_cast<std::size_t>(chains));
  tbb::parallel_for(0, chains, [&](int c) {
    runs[static_cast<std::size_t>(c)] = anneal(w, index, s, rooms, s.seed * 7919 + static_cast<std::uint64_t>(c), progress);
  });
  progress.check();
  const auto bestChain =
      std::min_element(runs.begin(), runs.end(), [](const Chain& a, const Chain& b) { return a.bestCost < b.bestCost; });
  result.cells = bestChain->best;
  result.curve = bestChain->curve;
  result.coarseError = bestChain->bestError;
  result.cost = bestChain->bestCost;
  for (const Chain& c : runs) {
    result.acceptedMoves += c.accepted;
    result.uphillMoves += c.uphill;
  }
}

// The positions and rooms of result.cells (candidate indices).
void placeCells(const transport::CandidateSet& cs, DesignResult& result) {
  result.positions.clear();
  result.rooms.clear();
  for (std::uint32_t c : result.cells) {
    result.positions.push_back(cs.positions[c]);
    result.rooms.push_back(cs.room[c]);
  }
}

// The refined layout where it costs no more than the coarse one; the refinement's record either way.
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

}  // namespace

DesignResult refineLayout(const transport::TransportOperator& op, const Goal& goal, const DesignSettings& s,
                          const std::vector<Vec3>& start, const std::vector<std::int32_t>& rooms, bool hybrid) {
  return refineWith(op, goal, s, costTerms(op, goal, s), start, rooms, hybrid, 0, op.samples().size());
}

DesignResult design(const transport::TransportOperator& op, const Goal& goal, const DesignSettings& s,
                    Progress& progress) {
  const Weighted w = weighted(op, goal);
  const transport::CandidateSet& cs = op.candidates();
  if (s.lights < 1) throw Error("inverse design", "the number of lights must be at least 1");
  if (cs.size() < static_cast<std::size_t>(s.lights))
    throw Error("inverse design", std::to_string(cs.size()) + " candidate cells cannot hold " +
                                      std::to_string(s.lights) + " lights");
  DesignResult result;
  if (s.method == Method::Uniform) {
    // Lights per room as asked, else in proportion to the room's samples' area, at least one
    // in each room with candidates while there are lights to give.
    const std::size_t rooms = roomCount(op, s);
    const auto byRoom = samplesByRoom(op, rooms, s);
    std::vector<double> area(rooms, 0.0);
    for (std::size_t r = 0; r < rooms; ++r)
      for (std::size_t smp : byRoom[r]) area[r] += goal.weight[static_cast<Eigen::Index>(smp)];
    std::vector<int> perRoom(rooms, 0);
    int left = s.perRoom.empty() ? s.lights : 0;
    if (!s.perRoom.empty()) perRoom = s.perRoom;
    std::vector<std::size_t> order(rooms);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return area[a] > area[b]; });
    for (std::size_t r : order)
      if (left > 0 && r + 1 < cs.roomStart.size() && cs.roomStart[r + 1] > cs.roomStart[r] && area[r] > 0) {
        perRoom[r] = 1;
        --left;
      }
    const double total = std::accumulate(area.begin(), area.end(), 0.0);
    while (left > 0 && total > 0) {
      // The room with the most area per light gets the next one.
      std::size_t pick = order.front();
      double most = -1;
      for (std::size_t r : order)
        if (perRoom[r] > 0 && area[r] / perRoom[r] > most) {
          most = area[r] / perRoom[r];
          pick = r;
        }
      ++perRoom[pick];
      --left;
    }
    const auto t = Clock::now();
    result = uniformArray(op, w, s, perRoom);
    result.cost = result.error;
    result.coarseSeconds = since(t);
  } else if (s.method == Method::Lin2013) {
    const auto t = Clock::now();
    result.cells = lin2013Cells(op, w, s);
    const RoomTerms terms = costTerms(op, goal, s);
    const Evaluated fit = evaluateCells(w, result.cells, s.maxEmittance, &terms);
    result.emittance = fit.emittance;
    result.coarseError = fit.error;
    result.cost = fit.cost;
    placeCells(cs, result);
    result.coarseSeconds = since(t);
  } else {
    auto t = Clock::now();
    std::unique_ptr<CoverageIndex> index;
    IndexSettings indexSettings = s.index;
    indexSettings.seed = static_cast<unsigned>(s.seed);  // reproducible for the design's seed
    if (s.method == Method::CoverageSA) index = std::make_unique<CoverageIndex>(w.a, indexSettings);
    result.indexSeconds = since(t);
    t = Clock::now();
    const RoomTerms rooms = roomTerms(op, w, goal, s);
    annealChains(w, index.get(), s, rooms, result, progress);
    result.coarseSeconds = since(t);
    const Evaluated fit = evaluateCells(w, result.cells, s.maxEmittance);
    result.emittance = fit.emittance;
    placeCells(cs, result);
  }
  progress.report("refinement", 0);
  if (s.refine && s.method != Method::Uniform) {  // a uniform array stays on its grid
    adoptRefinement(result, refineLayout(op, goal, s, result.positions, result.rooms, s.hybridRefinement));
  }
  result.illuminance = op.evaluate(result.positions) * result.emittance;
  result.error = normalizedError(result.illuminance, goal);
  return result;
}

namespace {

// A room's normalised difference from its goal at its rows, with the background.
double roomError(const DesignResult& result, const std::vector<Eigen::Index>& rows, const Goal& goal,
                 const Eigen::VectorXd& background) {
  double difference = 0, norm = 0;
  for (Eigen::Index i : rows) {
    difference += goal.weight[i] * std::pow(result.illuminance[i] + background[i] - goal.target[i], 2);
    norm += goal.weight[i] * goal.target[i] * goal.target[i];
  }
  return norm > 0 ? std::sqrt(difference / norm) : 0.0;
}

// designRoom() on the room's samples and candidates, or on one zone's (`zoneRows`, `zoneCells`);
// `scale`: the outputs scaled to the room's targets (scaleToTargets), else left as NNLS gave them.
DesignResult designPart(const transport::TransportOperator& op, const Goal& goal, const DesignSettings& s,
                        std::size_t room, int lights, const Eigen::VectorXd& background, Progress& progress,
                        const std::vector<Eigen::Index>* zoneRows, const std::vector<std::uint32_t>* zoneCells,
                        bool scale, const std::vector<std::uint32_t>* startCells = nullptr) {
  std::vector<Eigen::Index> rows;
  const Weighted w = roomProblem(op, goal, room, background, rows, zoneRows, zoneCells);
  const transport::CandidateSet& cs = op.candidates();
  if (w.a.cols() < lights)
    throw Error("inverse design", "room " + std::to_string(room) + " has " + std::to_string(w.a.cols()) +
                                      " candidate cells, too few for " + std::to_string(lights) + " lights");
  DesignSettings rs = s;
  rs.lights = lights;
  rs.perRoom.clear();
  // The room terms on the room's rows, with the background added to what the lights give.
  RoomTerms terms;
  terms.weight = s.uniformityWeight;
  terms.powerWeight = s.powerWeight;
  const RoomTarget target = room < s.rooms.size() ? s.rooms[room] : RoomTarget{};
  terms.referenceEmittance = target.referenceEmittance > 0 ? target.referenceEmittance : s.referenceEmittance;
  if (s.powerWeight > 0 && !(terms.referenceEmittance > 0))
    throw Error("inverse design", "the power term needs a positive reference emittance");
  terms.maintenanceFactor = s.maintenanceFactor;
  terms.maxEmittance = s.maxEmittance;
  const std::size_t rooms = std::max(roomCount(op, s), room + 1);
  terms.samples.resize(rooms);
  terms.share.assign(rooms, 0.0);
  terms.u0.assign(rooms, 0.0);
  terms.em.assign(rooms, 0.0);
  terms.share[room] = 1;
  terms.u0[room] = target.u0;
  terms.em[room] = target.em;
  terms.offset.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    terms.samples[room].push_back(static_cast<Eigen::Index>(i));
    terms.offset[static_cast<Eigen::Index>(i)] = background[rows[i]];
  }
  DesignResult result;
  auto t = Clock::now();
  std::vector<std::uint32_t> local;  // columns of w
  if (startCells) {
    // An earlier design's cells (designRoom's `start`), their outputs fitted to this problem.
    LUXPLAN_CHECK(zoneCells == nullptr);  // a room's design covers the whole room
    const std::size_t first = cs.roomStart[room];
    for (std::uint32_t cell : *startCells) {
      if (cell < first || cell >= cs.roomStart[room + 1])
        throw Error("inverse design", "room " + std::to_string(room) + ": the design to start from has a cell outside the room");
      local.push_back(static_cast<std::uint32_t>(cell - first));
    }
    const Evaluated fit = evaluateCells(w, local, s.maxEmittance, &terms);
    result.emittance = fit.emittance;
    result.coarseError = fit.error;
    result.cost = fit.cost;
  } else if (s.method == Method::Uniform) {
    LUXPLAN_CHECK(zoneCells == nullptr);  // an array covers the whole room
    const std::size_t first = cs.roomStart[room];
    for (std::uint32_t c : arrayCells(cs, room, lights)) local.push_back(static_cast<std::uint32_t>(c - first));
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(w.a.rows(), 1);
    for (std::uint32_t c : local) a.col(0) += w.a.col(c).cast<double>();
    const NnlsResult fit = nnls(a, w.b, upperBounds(1, s.maxEmittance));
    result.emittance = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(local.size()), fit.x[0]);
    result.coarseError = fit.residual / w.bNorm;
    const std::vector<std::int32_t> of(local.size(), static_cast<std::int32_t>(room));
    result.cost =
        result.coarseError + (terms.active() ? roomCost(w.sqrtW, columns(w, local), result.emittance, of, terms) : 0.0);
  } else if (s.method == Method::Lin2013) {
    local = lin2013Cells(op, w, rs);
    const Evaluated fit = evaluateCells(w, local, s.maxEmittance, &terms);
    result.emittance = fit.emittance;
    result.coarseError = fit.error;
    result.cost = fit.cost;
  } else {
    std::unique_ptr<CoverageIndex> index;
    IndexSettings indexSettings = s.index;
    indexSettings.seed = static_cast<unsigned>(s.seed);
    if (s.method == Method::CoverageSA) index = std::make_unique<CoverageIndex>(w.a, indexSettings);
    result.indexSeconds = since(t);
    t = Clock::now();
    annealChains(w, index.get(), rs, terms, result, progress);
    local = result.cells;
    result.emittance = evaluateCells(w, local, s.maxEmittance).emittance;
  }
  result.coarseSeconds = since(t);
  result.cells.clear();
  for (std::uint32_t c : local) result.cells.push_back(w.cell[c]);
  placeCells(cs, result);
  if (s.refine && s.method != Method::Uniform) {
    // The same problem on the room's samples (consecutive, as the operator orders them; those
    // of weight 0 among them count 0): each step evaluates the room's rows alone, not the
    // building's (the 99-room building's refinement took 64 s over every sample).
    const auto lo = static_cast<std::size_t>(rows.front()), hi = static_cast<std::size_t>(rows.back()) + 1;
    for (std::size_t k = lo; k < hi; ++k) LUXPLAN_CHECK(op.samples()[k].room == static_cast<std::int32_t>(room));
    const auto span = static_cast<Eigen::Index>(hi - lo);
    Goal masked{Eigen::VectorXd::Zero(span), Eigen::VectorXd::Zero(span)};
    RoomTerms onRows = terms;
    onRows.samples[room].clear();
    onRows.offset = background.segment(static_cast<Eigen::Index>(lo), span);
    for (Eigen::Index i : rows) {
      const Eigen::Index k = i - static_cast<Eigen::Index>(lo);
      masked.weight[k] = goal.weight[i];
      masked.target[k] = std::max(0.0, goal.target[i] - background[i]);
      onRows.samples[room].push_back(k);
    }
    adoptRefinement(result,
                    refineWith(op, masked, rs, onRows, result.positions, result.rooms, s.hybridRefinement, lo, hi));
  }
  if (!scale) return result;
  scaleToTargets(op, result, s, background);
  // The room's normalised difference from its goal, with the background.
  result.error = roomError(result, rows, goal, background);
  return result;
}

// A room that needs more than this many lights is designed in zones of about kZoneLights each:
// annealing with NNLS at every mutation costs about the cube of the lights it places, so a
// 100-light open-plan office designed whole took minutes per count tried.
constexpr int kZoneLightsMost = 16;
constexpr int kZoneLights = 12;

// Splits `rows` (samples) into `zones` parts of about equal count by cuts across the longer side
// of their extent in plan, recursively.
void splitZones(const transport::TransportOperator& op, std::vector<Eigen::Index> rows, int zones,
                std::vector<std::vector<Eigen::Index>>& out) {
  if (zones <= 1 || rows.size() < 2) {
    out.push_back(std::move(rows));
    return;
  }
  Eigen::AlignedBox2d box;
  for (Eigen::Index r : rows) box.extend(op.samples()[static_cast<std::size_t>(r)].position.head<2>());
  Eigen::Index axis = 0;
  box.sizes().maxCoeff(&axis);
  std::stable_sort(rows.begin(), rows.end(), [&](Eigen::Index a, Eigen::Index b) {
    return op.samples()[static_cast<std::size_t>(a)].position[axis] < op.samples()[static_cast<std::size_t>(b)].position[axis];
  });
  const int left = zones / 2;
  const auto cut = static_cast<std::ptrdiff_t>(rows.size() * static_cast<std::size_t>(left) / static_cast<std::size_t>(zones));
  splitZones(op, std::vector<Eigen::Index>(rows.begin(), rows.begin() + cut), left, out);
  splitZones(op, std::vector<Eigen::Index>(rows.begin() + cut, rows.end()), zones - left, out);
}

// The lights of a large room annealed in zones of about kZoneLights (designRoom), each zone's
// lights on its own samples and cells, in parallel, against `background`: the zones' designs,
// their outputs not yet fitted together. `rows`, `w`: the room's problem.
std::vector<DesignResult> annealInZones(const transport::TransportOperator& op, const Goal& goal, const DesignSettings& s,
                                        std::size_t room, int lights, const Eigen::VectorXd& background,
                                        Progress& progress, const std::vector<Eigen::Index>& rows, const Weighted& w) {
  const int zoneCount = (lights + kZoneLights - 1) / kZoneLights;
  std::vector<std::vector<Eigen::Index>> zoneRows;
  splitZones(op, rows, zoneCount, zoneRows);
  const std::size_t zones = zoneRows.size();
  // Each cell to the zone of its nearest sample in plan.
  std::vector<std::vector<std::uint32_t>> zoneCells(zones);
  for (std::uint32_t c : w.cell) {
    const Vec2 p = op.candidates().positions[c].head<2>();
    std::size_t best = 0;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t z = 0; z < zones; ++z)
      for (Eigen::Index r : zoneRows[z]) {
        const double d = (op.samples()[static_cast<std::size_t>(r)].position.head<2>() - p).squaredNorm();
        if (d < nearest) {
          nearest = d;
          best = z;
        }
      }
    zoneCells[best].push_back(c);
  }
  // Lights per zone in proportion to its samples' weight (largest remainders), at least one
  // where it has cells, at most its cells.
  std::vector<double> share(zones, 0.0);
  double all = 0;
  for (std::size_t z = 0; z < zones; ++z) {
    for (Eigen::Index r : zoneRows[z]) share[z] += goal.weight[r];
    all += share[z];
  }
  std::vector<int> count(zones, 0);
  int given = 0;
  for (std::size_t z = 0; z < zones; ++z) {
    count[z] = zoneCells[z].empty() ? 0 : std::max(1, static_cast<int>(std::floor(lights * share[z] / all)));
    count[z] = std::min<int>(count[z], static_cast<int>(zoneCells[z].size()));
    given += count[z];
  }
  while (given != lights) {
    // One light to (or from) the zone furthest below (above) its share that can take it.
    std::size_t pick = zones;
    double gap = 0;
    for (std::size_t z = 0; z < zones; ++z) {
      const double d = lights * share[z] / all - count[z];
      const bool can = given < lights ? count[z] < static_cast<int>(zoneCells[z].size()) : count[z] > 1;
      if (can && (pick == zones || (given < lights ? d > gap : d < gap))) {
        pick = z;
        gap = d;
      }
    }
    LUXPLAN_CHECK(pick < zones);  // the room has at least `lights` cells
    count[pick] += given < lights ? 1 : -1;
    given += given < lights ? 1 : -1;
  }
  std::vector<DesignResult> parts(zones);
  tbb::parallel_for(std::size_t{0}, zones, [&](std::size_t z) {
    if (count[z] == 0) return;
    DesignSettings zs = s;
    zs.seed = s.seed * 7919 + z;  // each zone its own random sequence
    // No position refinement in zones: Nelder–Mead moves each light within a cell, and a
    // 140-light room's 12 zones took 3.8 min of it for what a 0.75 m cell grid already places.
    zs.refine = false;
    parts[z] = designPart(op, goal, zs, room, count[z], background, progress, &zoneRows[z], &zoneCells[z], false);
  });
  return parts;
}

}  // namespace

DesignResult designRoom(const transport::TransportOperator& op, const Goal& goal, const DesignSettings& s,
                        std::size_t room, int lights, const Eigen::VectorXd& background, Progress& progress,
                        const DesignResult* start) {
  if (lights < 1) throw Error("inverse design", "the number of lights must be at least 1");
  if (start && start->cells.size() != static_cast<std::size_t>(lights))
    throw Error("inverse design", "the design to start from has " + std::to_string(start->cells.size()) + " lights, not " +
                                      std::to_string(lights));
  const bool annealing = s.method == Method::CoverageSA || s.method == Method::RandomSA;
  if (!annealing || lights <= kZoneLightsMost)
    return designPart(op, goal, s, room, lights, background, progress, nullptr, nullptr, true,
                      start ? &start->cells : nullptr);

  // A large room in zones: each zone's lights annealed on its own samples and cells (in
  // parallel, against the other rooms' light), then the outputs of all of them fitted together
  // on the room's samples (light crosses the zones' borders) and scaled to the room's targets.
  std::vector<Eigen::Index> rows;
  const Weighted w = roomProblem(op, goal, room, background, rows);
  if (w.a.cols() < lights)
    throw Error("inverse design", "room " + std::to_string(room) + " has " + std::to_string(w.a.cols()) +
                                      " candidate cells, too few for " + std::to_string(lights) + " lights");
  std::vector<DesignResult> parts;
  if (start) {
    // The earlier design's cells stand (zones are not refined); the outputs are fitted below.
    parts.assign(1, DesignResult{});
    parts[0].cells = start->cells;
    placeCells(op.candidates(), parts[0]);
  } else {
    parts = annealInZones(op, goal, s, room, lights, background, progress, rows, w);
  }
  progress.check();
  DesignResult result;
  for (const DesignResult& part : parts) {
    result.cells.insert(result.cells.end(), part.cells.begin(), part.cells.end());
    result.positions.insert(result.positions.end(), part.positions.begin(), part.positions.end());
    result.rooms.insert(result.rooms.end(), part.rooms.begin(), part.rooms.end());
    result.indexSeconds += part.indexSeconds;
    result.coarseSeconds += part.coarseSeconds;
    result.refineSeconds += part.refineSeconds;
    result.refineEvaluations += part.refineEvaluations;
  }
  // The outputs together, by NNLS on the room's weighted samples.
  const Eigen::MatrixXd columns = op.evaluate(result.positions);
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), columns.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) a.row(static_cast<Eigen::Index>(i)) = w.sqrtW[static_cast<Eigen::Index>(i)] * columns.row(rows[i]);
  const NnlsResult fit = nnls(a, w.b, upperBounds(static_cast<int>(a.cols()), s.maxEmittance));
  result.emittance = fit.x;
  result.coarseError = result.cost = fit.residual / w.bNorm;
  scaleToTargets(op, result, s, background);
  result.error = roomError(result, rows, goal, background);
  return result;
}
}  // namespace luxplan::optimize
