// SPDX-License-Identifier: MIT
// The steps `luxplan operator` and `luxplan design` share: goal samples, candidate cells, the
// candidate luminaire, and the transport operator built or loaded from the cache.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "luxplan/compliance/grid.h"
#include "luxplan/io/project.h"
#include "luxplan/transport/operator.h"

namespace luxplan::study {

struct OperatorRequest {
  std::string mount = "ceiling";
  std::optional<int> resolution;
  std::optional<double> spacing;
  double clearance = 0.1;
  std::string photometry;  ///< empty: the project's first luminaire
  std::string cache;       ///< empty: the default cache directory
  bool noCache = false;
  transport::RadiositySettings radiosity;
  transport::OperatorSettings op;
  /// The rooms whose grid points are samples and whose cells are candidates (sorted scene
  /// indices, selectRooms()); empty: every room. The whole model carries the light.
  std::vector<std::int32_t> rooms;
};

/// Everything built on the way to the operator; holds the references the operator keeps.
struct OperatorStudy {
  std::unique_ptr<transport::RayCaster> caster;
  std::vector<compliance::CalcGrid> grids;
  std::vector<transport::GatherPoint> samples;
  transport::CandidateSettings candidateSettings;
  transport::CandidateLuminaire luminaire;
  std::unique_ptr<transport::RadiosityModel> model;  ///< links built only when the cache missed
  std::optional<transport::TransportOperator> op;
  std::filesystem::path cacheFile;
  std::string cacheState = "disabled";  ///< "hit", "miss (why)" or "disabled"
  double candidateSeconds = 0, meshSeconds = 0, linkSeconds = 0, loadSeconds = 0, totalSeconds = 0;
  bool cacheHit() const { return cacheState == "hit"; }
};

/// Builds the study of `project` (whose scene must outlive it). Throws luxplan::Error for bad
/// requests (mount, photometry, no candidates); warnings go to `diagnostics`.
OperatorStudy buildOperatorStudy(const io::Project& project, const std::string& sceneArgument,
                                 const OperatorRequest& request, Progress& progress,
                                 Diagnostics& diagnostics);

/// The cache directory: the request's, else $XDG_CACHE_HOME/luxplan, else ~/.cache/luxplan.
std::filesystem::path cacheDirectory(const std::string& requested);

}  // namespace luxplan::study
