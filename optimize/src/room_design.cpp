// SPDX-License-Identifier: MIT
// One room designed against the light of the others (designRoom): its own problem, annealed
// whole or, with many lights, in zones; refined on its own samples and scaled to its targets.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "annealing.h"
#include "baselines.h"
#include "luxplan/core/error.h"
#include "luxplan/optimize/nnls.h"
#include "refinement.h"
#include "weighted_problem.h"

namespace luxplan::optimize {

using namespace detail;

namespace {

// A room's normalised difference from its goal at its rows, with the background.
double roomError(const DesignResult& result, const std::vector<Eigen::Index>& rows,
                 const Goal& goal, const Eigen::VectorXd& background) {
  double difference = 0, norm = 0;
  for (Eigen::Index i : rows) {
    difference +=
        goal.weight[i] * std::pow(result.illuminance[i] + background[i] - goal.target[i], 2);
    norm += goal.weight[i] * goal.target[i] * goal.target[i];
  }
  return norm > 0 ? std::sqrt(difference / norm) : 0.0;
}

// designRoom() on the room's samples and candidates, or on one zone's (`zoneRows`, `zoneCells`);
// `scale`: the outputs scaled to the room's targets (scaleToTargets), else left as NNLS gave them.
DesignResult designPart(const transport::TransportOperator& op, const Goal& goal,
                        const DesignSettings& s, std::size_t room, int lights,
                        const Eigen::VectorXd& background, Progress& progress,
                        const std::vector<Eigen::Index>* zoneRows,
                        const std::vector<std::uint32_t>* zoneCells, bool scale,
                        const std::vector<std::uint32_t>* startCells = nullptr) {
  std::vector<Eigen::Index> rows;
  const Weighted w = roomProblem(op, goal, room, background, rows, zoneRows, zoneCells);
  const transport::CandidateSet& cs = op.candidates();
  if (w.a.cols() < lights)
    throw Error("inverse design",
                "room " + std::to_string(room) + " has " + std::to_string(w.a.cols()) +
                    " candidate cells, too few for " + std::to_string(lights) + " lights");
  DesignSettings rs = s;
  rs.lights = lights;
  rs.perRoom.clear();
  // The room terms on the room's rows, with the background added to what the lights give.
  RoomTerms terms;
  terms.weight = s.uniformityWeight;
  terms.powerWeight = s.powerWeight;
  const RoomTarget target = room < s.rooms.size() ? s.rooms[room] : RoomTarget{};
  terms.referenceEmittance =
      target.referenceEmittance > 0 ? target.referenceEmittance : s.referenceEmittance;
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
        throw Error("inverse design", "room " + std::to_string(room) +
                                          ": the design to start from has a cell outside the room");
      local.push_back(static_cast<std::uint32_t>(cell - first));
    }
    const Evaluated fit = evaluateCells(w, local, s.maxEmittance, &terms);
    result.emittance = fit.emittance;
    result.coarseError = fit.error;
    result.cost = fit.cost;
  } else if (s.method == Method::Uniform) {
    LUXPLAN_CHECK(zoneCells == nullptr);  // an array covers the whole room
    const std::size_t first = cs.roomStart[room];
    for (std::uint32_t c : arrayCells(cs, room, lights))
      local.push_back(static_cast<std::uint32_t>(c - first));
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(w.a.rows(), 1);
    for (std::uint32_t c : local) a.col(0) += w.a.col(c).cast<double>();
    const NnlsResult fit = nnls(a, w.b, upperBounds(1, s.maxEmittance));
    result.emittance = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(local.size()), fit.x[0]);
    result.coarseError = fit.residual / w.bNorm;
    const std::vector<std::int32_t> of(local.size(), static_cast<std::int32_t>(room));
    result.cost =
        result.coarseError +
        (terms.active() ? roomCost(w.sqrtW, columns(w, local), result.emittance, of, terms) : 0.0);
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
    const auto lo = static_cast<std::size_t>(rows.front()),
               hi = static_cast<std::size_t>(rows.back()) + 1;
    for (std::size_t k = lo; k < hi; ++k)
      LUXPLAN_CHECK(op.samples()[k].room == static_cast<std::int32_t>(room));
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
    adoptRefinement(result, refineWith(op, masked, rs, onRows, result.positions, result.rooms,
                                       s.hybridRefinement, lo, hi));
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
  for (Eigen::Index r : rows)
    box.extend(op.samples()[static_cast<std::size_t>(r)].position.head<2>());
  Eigen::Index axis = 0;
  box.sizes().maxCoeff(&axis);
  std::stable_sort(rows.begin(), rows.end(), [&](Eigen::Index a, Eigen::Index b) {
    return op.samples()[static_cast<std::size_t>(a)].position[axis] <
           op.samples()[static_cast<std::size_t>(b)].position[axis];
  });
  const int left = zones / 2;
  const auto cut = static_cast<std::ptrdiff_t>(rows.size() * static_cast<std::size_t>(left) /
                                               static_cast<std::size_t>(zones));
  splitZones(op, std::vector<Eigen::Index>(rows.begin(), rows.begin() + cut), left, out);
  splitZones(op, std::vector<Eigen::Index>(rows.begin() + cut, rows.end()), zones - left, out);
}

// The lights of a large room annealed in zones of about kZoneLights (designRoom), each zone's
// lights on its own samples and cells, in parallel, against `background`: the zones' designs,
// their outputs not yet fitted together. `rows`, `w`: the room's problem.
std::vector<DesignResult> annealInZones(const transport::TransportOperator& op, const Goal& goal,
                                        const DesignSettings& s, std::size_t room, int lights,
                                        const Eigen::VectorXd& background, Progress& progress,
                                        const std::vector<Eigen::Index>& rows, const Weighted& w) {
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
        const double d =
            (op.samples()[static_cast<std::size_t>(r)].position.head<2>() - p).squaredNorm();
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
    count[z] = zoneCells[z].empty()
                   ? 0
                   : std::max(1, static_cast<int>(std::floor(lights * share[z] / all)));
    count[z] = std::min<int>(count[z], static_cast<int>(zoneCells[z].size()));
    given += count[z];
  }
  while (given != lights) {
    // One light to (or from) the zone furthest below (above) its share that can take it.
    std::size_t pick = zones;
    double gap = 0;
    for (std::size_t z = 0; z < zones; ++z) {
      const double d = lights * share[z] / all - count[z];
      const bool can =
          given < lights ? count[z] < static_cast<int>(zoneCells[z].size()) : count[z] > 1;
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
    parts[z] = designPart(op, goal, zs, room, count[z], background, progress, &zoneRows[z],
                          &zoneCells[z], false);
  });
  return parts;
}

}  // namespace

DesignResult designRoom(const transport::TransportOperator& op, const Goal& goal,
                        const DesignSettings& s, std::size_t room, int lights,
                        const Eigen::VectorXd& background, Progress& progress,
                        const DesignResult* start) {
  if (lights < 1) throw Error("inverse design", "the number of lights must be at least 1");
  if (start && start->cells.size() != static_cast<std::size_t>(lights))
    throw Error("inverse design", "the design to start from has " +
                                      std::to_string(start->cells.size()) + " lights, not " +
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
    throw Error("inverse design",
                "room " + std::to_string(room) + " has " + std::to_string(w.a.cols()) +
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
  for (std::size_t i = 0; i < rows.size(); ++i)
    a.row(static_cast<Eigen::Index>(i)) =
        w.sqrtW[static_cast<Eigen::Index>(i)] * columns.row(rows[i]);
  const NnlsResult fit = nnls(a, w.b, upperBounds(static_cast<int>(a.cols()), s.maxEmittance));
  result.emittance = fit.x;
  result.coarseError = result.cost = fit.residual / w.bNorm;
  scaleToTargets(op, result, s, background);
  result.error = roomError(result, rows, goal, background);
  return result;
}

}  // namespace luxplan::optimize
