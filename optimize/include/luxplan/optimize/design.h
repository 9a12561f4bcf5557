// SPDX-License-Identifier: MIT
// Inverse lighting design (Gkaravelis, Papaioannou & Kalampokis 2015): choose k luminaire
// positions among the candidate cells of a transport operator and their outputs so that the
// illuminance at the samples matches a goal. Coarse stage: simulated annealing over k cell
// indices with emittances by NNLS inside, mutations guided by the coverage index. Refinement:
// Nelder–Mead (NLopt) over the k positions within ±1 cell, transport recomputed for those k,
// NNLS inside. Baselines on the same operator: random-mutation annealing, a uniform array per
// room.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "luxplan/core/progress.h"
#include "luxplan/optimize/coverage_index.h"
#include "luxplan/transport/operator.h"

namespace luxplan::optimize {

enum class Method : std::uint8_t {
  CoverageSA,  ///< the paper's: coverage-guided mutation, random after an accepted uphill move
  RandomSA,    ///< baseline (paper Fig. 7): every mutation replaces a light by a random cell
  Uniform,     ///< baseline: a regular array of equal luminaires per room
  Lin2013,  ///< baseline (Lin et al. 2013): coarse-to-fine NNLS over a cell hierarchy, clustered to
            ///< k
};
const char* toString(Method method);  ///< "coverage-sa", "random-sa", "uniform", "lin2013"
/// Parses toString()'s names; throws luxplan::Error naming `text` otherwise.
Method parseMethod(const std::string& text);

/// What the illuminance should be at every sample of the operator.
struct Goal {
  Eigen::VectorXd target;  ///< computed (not maintained) illuminance, lx, per sample
  Eigen::VectorXd weight;  ///< area each sample stands for, m² (the cost weighs samples by it)
};

/// Per-room requirement, for compliance checks of a design and for the uniform baseline.
struct RoomTarget {
  double em = 0;  ///< maintained illuminance to reach, lx
  double u0 = 0;  ///< uniformity Emin / Em to reach
  /// designRoom's power term: what the room's total emittance is measured against (e.g. the
  /// lumen method's count for the room); 0: DesignSettings::referenceEmittance.
  double referenceEmittance = 0;
};

struct DesignSettings {
  int lights = 10;
  /// Lights per room (indexed by room), summing to `lights`: annealing then keeps every room's
  /// count, replacing a light only by a cell of its own room (room targets). Empty: the lights
  /// may go to any cell.
  std::vector<int> perRoom;
  /// Weight of the uniformity term in the annealing cost (room targets): the cost is the
  /// normalised error plus this × Σ over rooms with a U0 target of the room's share of the goal's
  /// weight × max(0, 1 − U0 / U0_target), U0 of the NNLS fit after each room's lights are scaled
  /// to its Em. 0: the error alone (the paper's).
  double uniformityWeight = 0;
  /// Weight of the power term in the annealing cost (room targets): this × the layout's total
  /// emittance, after each room's lights are scaled to its Em (as scaleToTargets does), over
  /// `referenceEmittance`. 0: no power term (the paper's cost).
  double powerWeight = 0;
  double referenceEmittance =
      1;  ///< what the power term divides by (> 0), e.g. the lumen method's count
  Method method = Method::CoverageSA;
  int iterations = 1000;  ///< annealing iterations per chain
  std::uint64_t seed = 1;
  int chains = 8;   ///< independent annealing chains (in parallel); the best is kept
  int nearest = 8;  ///< coverage index: neighbours per query, one picked at random
  IndexSettings index;
  bool refine = true;
  int refineEvaluations = 150;  ///< Nelder–Mead evaluations
  /// Refinement: Nelder–Mead over positions with NNLS emittances inside (the paper's hybrid);
  /// false: Nelder–Mead over positions and emittances together (the paper's Fig. 5 baseline).
  bool hybridRefinement = true;
  /// Refinement: the interreflected light of a moved light interpolated between the
  /// candidates around it (transport::NearCandidateColumns), its direct light computed; false:
  /// both computed at every step (TransportOperator::evaluate).
  bool interpolatedRefinement = true;
  double maxEmittance = std::numeric_limits<double>::infinity();  ///< per light, × its rated output
  /// Whether a refined position is allowed (in the light's room, clear of surfaces); refinement
  /// treats a disallowed position as much worse than any allowed one. Empty: all allowed.
  std::function<bool(const Vec3& position, std::int32_t room)> allowed;
  /// Per sample, 1 where it counts in no room's statistics (Em, U0, scaling): a grid point that
  /// no candidate cell can light (inside a column or shaft, cut off by the model). Empty: all
  /// count.
  std::vector<char> excludedSamples;
  /// Uniform baseline and compliance: the requirement of each room and the maintenance factor.
  std::vector<RoomTarget> rooms;
  double maintenanceFactor = 0.8;
};

/// Normalised illumination difference ‖√w (E − g)‖₂ / ‖√w g‖₂.
double normalizedError(const Eigen::VectorXd& illuminance, const Goal& goal);

struct DesignResult {
  std::vector<std::uint32_t> cells;  ///< coarse choice: candidate indices
  std::vector<Vec3> positions;       ///< final positions (refined when asked), m
  std::vector<std::int32_t> rooms;   ///< room of each light
  Eigen::VectorXd emittance;    ///< output of each light, × the candidate luminaire's rated output
  Eigen::VectorXd illuminance;  ///< at the samples from the operator, computed lx
  double coarseError = 0;       ///< normalised error after the coarse stage
  double error = 0;             ///< after refinement
  double cost = 0;  ///< what annealing and refinement minimise: the error, plus the room terms
                    ///< (uniformity, power) when weighted (of the coarse choice until refined)
  std::vector<double> curve;        ///< best cost after each annealing iteration (best chain): the
                                    ///< normalised error, plus the room terms when weighted
  std::vector<double> refineCurve;  ///< best normalised error after each refinement evaluation
  double indexSeconds = 0, coarseSeconds = 0, refineSeconds = 0;
  int refineEvaluations = 0;
  int acceptedMoves = 0, uphillMoves = 0;
};

/// Designs a layout for `goal` on the operator. Throws luxplan::Error when there are fewer
/// candidates than lights; Cancelled.
DesignResult design(const transport::TransportOperator& op, const Goal& goal,
                    const DesignSettings& settings, Progress& progress);

/// The same refinement alone, from given positions (for the convergence experiment): hybrid
/// (NNLS inside, positions by Nelder–Mead) or, with `hybrid` false, Nelder–Mead over positions
/// and emittances together.
DesignResult refineLayout(const transport::TransportOperator& op, const Goal& goal,
                          const DesignSettings& settings, const std::vector<Vec3>& positions,
                          const std::vector<std::int32_t>& rooms, bool hybrid);

/// Per-room maintained Em and U0 of operator illuminance `illuminance` (computed lx) and whether
/// each room meets `settings.rooms`.
struct RoomCompliance {
  std::vector<double> em, u0;
  std::vector<bool> pass;
  bool all = true;
};
RoomCompliance roomCompliance(const transport::TransportOperator& op,
                              const Eigen::VectorXd& illuminance, const DesignSettings& settings);

/// One room of a design for room targets (the room-by-room count search of --lights auto):
/// `lights` luminaires among room `room`'s candidates, placed by settings.method on that room's
/// weighted samples alone against the goal less `background` (computed lx per sample: the light
/// the other rooms' luminaires give; the goal less it is taken at least 0), and refined when
/// settings.refine. Annealing and refinement minimise the room's normalised error plus its room
/// terms: uniformity, and power against settings.rooms[room].referenceEmittance (when set). The
/// emittances are then scaled so that the room, with its background, reaches its Em within
/// maxEmittance (scaleToTargets). In the result, `illuminance` is the room's lights' own at every
/// sample, `error` the room's normalised difference from its goal with the background, `cells`
/// candidate indices. settings.lights and perRoom are not used. Throws luxplan::Error when the
/// room has no candidate cell, fewer cells than lights or no weighted sample; Cancelled.
///
/// `start`: an earlier design of the room with `lights` lights (its `cells`), kept instead of
/// annealing a new one, its outputs fitted against `background`, then refined when
/// settings.refine (a search refines the design it chose against the light its neighbours'
/// designs now give, and need not anneal it again).
DesignResult designRoom(const transport::TransportOperator& op, const Goal& goal,
                        const DesignSettings& settings, std::size_t room, int lights,
                        const Eigen::VectorXd& background, Progress& progress,
                        const DesignResult* start = nullptr);

/// Scales the emittances so that every room reaches its Em with as little light as the layout
/// allows: the lights of each room by one factor (its target over its Em), repeated since light
/// crosses rooms, each light within maxEmittance. A room whose U0 falls short at that factor
/// (its neighbours' light is uneven, and its own lights dimmed to its Em do not even it out) gets
/// the smallest higher factor that meets its U0, if its lights reach that within their rating
/// and twice the Em factor; otherwise it stays at its Em (and fails, so that a count search gives
/// it another light rather than twice its light: a layout whose U0 needs more is a poor one, and
/// with a bound of 16× the office floor's design lit an office to 1,475 lx of its 500 for a U0 of
/// 0.60 instead of 0.59 in the forward analysis). A room without lights of its own keeps what
/// its neighbours give it. `background` (computed lx per sample, or empty) is light from
/// luminaires outside `result` that the rooms also receive; result.illuminance stays that of
/// `result`'s lights alone. Returns the number of rounds.
int scaleToTargets(const transport::TransportOperator& op, DesignResult& result,
                   const DesignSettings& settings,
                   const Eigen::VectorXd& background = Eigen::VectorXd());
/// The same with the layout's columns given (op.evaluate(result.positions), which the scaling
/// does not change): op's samples and rooms alone are read, so its importance may be set aside.
int scaleToTargets(const transport::TransportOperator& op, const Eigen::MatrixXd& columns,
                   DesignResult& result, const DesignSettings& settings,
                   const Eigen::VectorXd& background = Eigen::VectorXd());

}  // namespace luxplan::optimize
