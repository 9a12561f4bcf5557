// SPDX-License-Identifier: MIT
#include "weighted_problem.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "luxplan/core/error.h"
#include "luxplan/optimize/nnls.h"

namespace luxplan::optimize::detail {

Weighted weighted(const transport::TransportOperator& op, const Goal& goal) {
  const std::size_t samples = op.samples().size();
  LUXPLAN_CHECK_EQ(static_cast<std::size_t>(goal.target.size()), samples);
  LUXPLAN_CHECK_EQ(static_cast<std::size_t>(goal.weight.size()), samples);
  Weighted w;
  w.sqrtW = goal.weight.cwiseMax(0.0).cwiseSqrt();
  w.b = w.sqrtW.cwiseProduct(goal.target);
  w.bNorm = w.b.norm();
  if (!(w.bNorm > 0)) throw Error("inverse design", "the goal is zero everywhere");
  w.room = op.candidates().room;
  w.cell.resize(w.room.size());
  std::iota(w.cell.begin(), w.cell.end(), 0U);
  const auto& T = op.matrix();
  w.a = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(samples),
                              static_cast<Eigen::Index>(T.cols()));
  const Eigen::VectorXf sqrtWf = w.sqrtW.cast<float>();
  for (std::size_t c = 0; c < T.cols(); ++c)
    T.forEachSegment(c, [&](std::size_t first, const float* values, std::size_t count) {
      for (std::size_t k = 0; k < count; ++k)
        w.a(static_cast<Eigen::Index>(first + k), static_cast<Eigen::Index>(c)) =
            values[k] * sqrtWf[static_cast<Eigen::Index>(first + k)];
    });
  return w;
}

Weighted roomProblem(const transport::TransportOperator& op, const Goal& goal, std::size_t room,
                     const Eigen::VectorXd& background, std::vector<Eigen::Index>& rows,
                     const std::vector<Eigen::Index>* zoneRows,
                     const std::vector<std::uint32_t>* zoneCells) {
  const std::size_t samples = op.samples().size();
  LUXPLAN_CHECK_EQ(static_cast<std::size_t>(goal.target.size()), samples);
  LUXPLAN_CHECK_EQ(static_cast<std::size_t>(goal.weight.size()), samples);
  LUXPLAN_CHECK_EQ(static_cast<std::size_t>(background.size()), samples);
  const transport::CandidateSet& cs = op.candidates();
  if (room + 1 >= cs.roomStart.size() || cs.roomStart[room + 1] == cs.roomStart[room])
    throw Error("inverse design", "room " + std::to_string(room) + " has no candidate cells");
  rows.clear();
  if (zoneRows)
    rows = *zoneRows;
  else
    for (std::size_t s = 0; s < samples; ++s)
      if (op.samples()[s].room == static_cast<std::int32_t>(room) &&
          goal.weight[static_cast<Eigen::Index>(s)] > 0)
        rows.push_back(static_cast<Eigen::Index>(s));
  if (rows.empty())
    throw Error("inverse design", "room " + std::to_string(room) + " has no weighted sample");
  std::vector<Eigen::Index> row(samples, -1);
  for (std::size_t i = 0; i < rows.size(); ++i)
    row[static_cast<std::size_t>(rows[i])] = static_cast<Eigen::Index>(i);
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
    for (Eigen::Index i = 0; i < m; ++i)
      w.bNorm += std::pow(w.sqrtW[i] * goal.target[rows[static_cast<std::size_t>(i)]], 2);
    w.bNorm = std::sqrt(w.bNorm);
    if (!(w.bNorm > 0))
      throw Error("inverse design", "the goal is zero in room " + std::to_string(room));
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
        if (i >= 0)
          w.a(i, static_cast<Eigen::Index>(j)) = values[k] * static_cast<float>(w.sqrtW[i]);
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
  for (std::size_t j = 0; j < cells.size(); ++j)
    m.col(static_cast<Eigen::Index>(j)) = w.a.col(cells[j]).cast<double>();
  return m;
}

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
        const double value =
            e[smp] / sqrtW[smp] + (rooms.offset.size() > 0 ? rooms.offset[smp] : 0.0);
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

Evaluated evaluateCells(const Weighted& w, const std::vector<std::uint32_t>& cells,
                        double maxEmittance, const RoomTerms* rooms) {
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

// Room of each sample, and the samples of each room.
std::vector<std::vector<std::size_t>> samplesByRoom(const transport::TransportOperator& op,
                                                    std::size_t rooms,
                                                    const DesignSettings& settings) {
  std::vector<std::vector<std::size_t>> byRoom(rooms);
  for (std::size_t s = 0; s < op.samples().size(); ++s) {
    if (s < settings.excludedSamples.size() && settings.excludedSamples[s]) continue;
    const std::int32_t r = op.samples()[s].room;
    if (r >= 0 && static_cast<std::size_t>(r) < rooms)
      byRoom[static_cast<std::size_t>(r)].push_back(s);
  }
  return byRoom;
}

std::size_t roomCount(const transport::TransportOperator& op, const DesignSettings& s) {
  std::size_t rooms = s.rooms.size();
  for (std::int32_t r : op.candidates().room)
    rooms = std::max(rooms, static_cast<std::size_t>(r + 1));
  return rooms;
}

// The room terms of the cost (inactive when neither is weighted).
RoomTerms costTerms(const transport::TransportOperator& op, const Goal& goal,
                    const DesignSettings& s) {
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
      t.share[r] +=
          std::max(0.0, goal.weight[static_cast<Eigen::Index>(smp)]) / std::max(total, 1e-300);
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
    if (w.room[c] >= 0 && w.a.col(c).squaredNorm() > 0)
      t.cells[static_cast<std::size_t>(w.room[c])].push_back(c);
  if (!s.perRoom.empty()) {
    int sum = 0;
    for (std::size_t r = 0; r < s.perRoom.size(); ++r) {
      const int n = s.perRoom[r];
      if (n < 0 || static_cast<std::size_t>(n) > t.cells[r].size())
        throw Error("inverse design", "room " + std::to_string(r) + " cannot hold " +
                                          std::to_string(n) +
                                          " lights: " + std::to_string(t.cells[r].size()) +
                                          " of its candidate cells light the goal's samples");
      for (int j = 0; j < n; ++j) t.lightRoom.push_back(static_cast<std::int32_t>(r));
      sum += n;
    }
    if (sum != s.lights)
      throw Error("inverse design", "the lights per room add up to " + std::to_string(sum) +
                                        ", not " + std::to_string(s.lights));
  }
  return t;
}

void placeCells(const transport::CandidateSet& cs, DesignResult& result) {
  result.positions.clear();
  result.rooms.clear();
  for (std::uint32_t c : result.cells) {
    result.positions.push_back(cs.positions[c]);
    result.rooms.push_back(cs.room[c]);
  }
}

}  // namespace luxplan::optimize::detail
