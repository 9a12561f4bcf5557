// SPDX-License-Identifier: MIT
// Inverse lighting design of the whole operator (design()): the method's coarse layout
// (annealing, a uniform array or Lin et al. 2013), then its refinement. The parts: the weighted
// problem and its cost (weighted_problem), annealing, baselines, refinement, room targets
// (room_targets.cpp) and a room's design (room_design.cpp).
#include "luxplan/optimize/design.h"

#include <algorithm>
#include <memory>
#include <numeric>

#include "annealing.h"
#include "baselines.h"
#include "luxplan/core/error.h"
#include "luxplan/core/setting.h"
#include "refinement.h"
#include "weighted_problem.h"

namespace luxplan::optimize {

using namespace detail;

const char* toString(Method method) {
  switch (method) {
    case Method::CoverageSA:
      return "coverage-sa";
    case Method::RandomSA:
      return "random-sa";
    case Method::Uniform:
      return "uniform";
    case Method::Lin2013:
      return "lin2013";
  }
  return "?";
}

Method parseMethod(const std::string& text) {
  for (Method m : {Method::CoverageSA, Method::RandomSA, Method::Uniform, Method::Lin2013})
    if (text == toString(m)) return m;
  throw SettingError(
      Setting::Method,
      "\"" + text + "\" is not a method: use coverage-sa, random-sa, uniform or lin2013");
}

DesignResult design(const transport::TransportOperator& op, const Goal& goal,
                    const DesignSettings& s, Progress& progress) {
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
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return area[a] > area[b]; });
    for (std::size_t r : order)
      if (left > 0 && r + 1 < cs.roomStart.size() && cs.roomStart[r + 1] > cs.roomStart[r] &&
          area[r] > 0) {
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
    adoptRefinement(result,
                    refineLayout(op, goal, s, result.positions, result.rooms, s.hybridRefinement));
  }
  result.illuminance = op.evaluate(result.positions) * result.emittance;
  result.error = normalizedError(result.illuminance, goal);
  return result;
}

}  // namespace luxplan::optimize
