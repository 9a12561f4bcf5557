// SPDX-License-Identifier: MIT
// Inverse design of a project: goal, transport operator, annealing (with --lights auto the count
// search), and the independent re-check of the layout by a forward analysis. `luxplan design`
// and the GUI's Design both run this, so they give the same layout.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "luxplan/io/project.h"
#include "luxplan/optimize/design.h"
#include "luxplan/study/analysis.h"
#include "luxplan/study/operator_study.h"

namespace luxplan::study {

/// The most luminaires one design places (the CLI's and the GUI's bound on the count).
inline constexpr int kMostLights = 1000;

/// What to design for and how.
struct DesignRequest {
  std::optional<int> lights;  ///< number of luminaires (1..kMostLights); empty: auto (the fewest
                              ///< that meet every room)
  std::vector<Luminaire> goalLayout;  ///< goal: this layout's illuminance (empty: not this goal)
  std::filesystem::path goalPaint;    ///< goal: painted regions JSON (empty: not this goal)
  optimize::Method method = optimize::Method::CoverageSA;
  int iterations = 1000;  ///< annealing iterations per chain
  std::uint64_t seed = 1;
  int chains = 8;
  std::optional<double>
      maxOutput;       ///< highest output, × the photometry's flux (default 1 for room targets)
  bool refine = true;  ///< Nelder–Mead refinement of positions
  bool hybridRefinement = true;  ///< false: positions and outputs together by Nelder–Mead
  OperatorRequest request;       ///< candidates, luminaire, radiosity, cache
  /// --lights auto: a line for each step of the count search (each room's count, then how many
  /// rooms pass together); called from worker threads, one call at a time. Empty: silent.
  std::function<void(const std::string&)> log;
};

/// One layout the design made: with --lights auto, each time the rooms' designs are put
/// together (after the rooms' searches, each repair and the refinement); else the one design.
struct DesignAttempt {
  int lights = 0;
  bool refined = false;
  double normalizedError = 0;  ///< the operator's estimate
  bool allRoomsPass = false;   ///< by the operator
  std::vector<int> perRoom;    ///< lights per room (--lights auto), else empty
};

/// Everything a design produced. Holds the operator study (which refers to the project's scene:
/// the project given to design() must outlive this).
struct DesignOutcome {
  OperatorStudy study;
  optimize::DesignSettings settings;
  optimize::Goal goal;
  /// The design. With --lights auto its stage times are those of the room-by-room search: index
  /// the rooms' index builds summed, coarse and refinement the search's wall-clock stages.
  optimize::DesignResult result;
  bool roomTargets = true;  ///< the goal is every room's target Em
  bool autoCount = false;
  bool met = false;  ///< every room passes the forward analysis (`analysis`)
  std::vector<DesignAttempt> tried;
  std::vector<Luminaire> layout;  ///< the designed luminaires (ids D01, D02, ..., none of `kept`'s)
  /// With a part of the building (OperatorRequest::rooms): the project's luminaires outside its
  /// rooms, kept; their light counted towards the goal. Empty otherwise.
  std::vector<Luminaire> kept;
  io::Project check;  ///< the project with `kept` and `layout` as its luminaires
  /// With a part: the rooms outside it that exchange light with it, analysed with `check`'s
  /// luminaires (the part's new lights change their light too). Empty otherwise.
  AnalysisResult outside;
  AnalysisResult analysis;       ///< forward analysis of `check`
  double error = 0;              ///< normalised difference of the forward analysis from the goal
  double installedW = 0;         ///< installed power of the layout (not of `kept`), W
  std::size_t roomsPassing = 0;  ///< by the forward analysis
  double goalSeconds = 0, designSeconds = 0, checkSeconds = 0, totalSeconds = 0;
};

/// Designs a layout for `project`. `sceneArgument` names the model in error messages. Throws
/// luxplan::Error for bad requests, Cancelled when `progress` is cancelled.
std::unique_ptr<DesignOutcome> design(const io::Project& project, const std::string& sceneArgument,
                                      const DesignRequest& request, Progress& progress,
                                      Diagnostics& diagnostics);

}  // namespace luxplan::study
