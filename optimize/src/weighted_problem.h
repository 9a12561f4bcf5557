// SPDX-License-Identifier: MIT
// The inverse design's problem in weighted least-squares form, and its cost: what annealing,
// the baselines, the refinement and a room's design share (internal to luxplan::optimize).
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "luxplan/optimize/design.h"

namespace luxplan::optimize::detail {

using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The problem in weighted form: A = √w ⊙ T (samples × candidates, float) and b = √w ⊙ g.
struct Weighted {
  Eigen::MatrixXf a;
  Eigen::VectorXd sqrtW;
  Eigen::VectorXd b;
  double bNorm = 0;
  std::vector<std::int32_t> room;   // of each column
  std::vector<std::uint32_t> cell;  // candidate of each column (a room's problem holds its own)
};

/// The whole operator's problem for `goal` (design()).
Weighted weighted(const transport::TransportOperator& op, const Goal& goal);

// One room's problem (designRoom): the rows of the room's samples that carry weight, the columns
// of the room's candidates, and the goal less the light the other rooms' lights give there
// (`background`, computed lx), at least 0. `rows` receives the samples of the rows.
// `zoneRows`/`zoneCells`, when given, restrict it to those samples and candidates of the room
// (one zone of a large room, designRoom()).
Weighted roomProblem(const transport::TransportOperator& op, const Goal& goal, std::size_t room,
                     const Eigen::VectorXd& background, std::vector<Eigen::Index>& rows,
                     const std::vector<Eigen::Index>* zoneRows = nullptr,
                     const std::vector<std::uint32_t>* zoneCells = nullptr);

/// Upper bounds of `k` emittances for NNLS: none when `maxEmittance` is infinite.
std::optional<Eigen::VectorXd> upperBounds(int k, double maxEmittance);

/// Columns `cells` of A as a double matrix.
Eigen::MatrixXd columns(const Weighted& w, const std::vector<std::uint32_t>& cells);

// What annealing needs to know of the rooms: where each light may go (room targets keep a
// count per room) and the room terms of the cost (uniformity and power).
struct RoomTerms {
  std::vector<std::int32_t> lightRoom;             // per light of the state; empty: unconstrained
  std::vector<std::vector<std::uint32_t>> cells;   // per room: the cells that light some sample
  std::vector<std::vector<Eigen::Index>> samples;  // per room: its samples (room terms only)
  std::vector<double> share, u0, em;  // per room: share of the goal weight, U0 and Em target
  double weight = 0;                  // of the uniformity term
  double powerWeight = 0, referenceEmittance = 1;  // of the power term
  double maintenanceFactor = 1, maxEmittance = std::numeric_limits<double>::infinity();
  Eigen::VectorXd
      offset;  // per row: illuminance from lights outside the state (computed lx); empty: none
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
                const std::vector<std::int32_t>& room, const RoomTerms& rooms);

/// The NNLS emittances of `cells` (columns of `w`), their normalised error, and the cost with
/// the room terms when `rooms` is given and active.
Evaluated evaluateCells(const Weighted& w, const std::vector<std::uint32_t>& cells,
                        double maxEmittance, const RoomTerms* rooms = nullptr);

/// The samples of each of `rooms` rooms, less the settings' excluded samples.
std::vector<std::vector<std::size_t>> samplesByRoom(const transport::TransportOperator& op,
                                                    std::size_t rooms,
                                                    const DesignSettings& settings);

/// Rooms the settings and the candidates name.
std::size_t roomCount(const transport::TransportOperator& op, const DesignSettings& s);

/// The room terms of the cost (inactive when neither is weighted).
RoomTerms costTerms(const transport::TransportOperator& op, const Goal& goal,
                    const DesignSettings& s);

/// The room terms of annealing: the cost terms, and counts per room (checked against the
/// cells each room has).
RoomTerms roomTerms(const transport::TransportOperator& op, const Weighted& w, const Goal& goal,
                    const DesignSettings& s);

/// The positions and rooms of result.cells (candidate indices).
void placeCells(const transport::CandidateSet& cs, DesignResult& result);

}  // namespace luxplan::optimize::detail
