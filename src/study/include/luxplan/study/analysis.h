// SPDX-License-Identifier: MIT
// One analysis run: grids, light transport at grids and probes, per-room compliance.
#pragma once

#include <string>
#include <vector>

#include "luxplan/compliance/grid.h"
#include "luxplan/compliance/statistics.h"
#include "luxplan/compliance/surfaces.h"
#include "luxplan/io/project.h"
#include "luxplan/transport/direct_light.h"
#include "luxplan/transport/radiosity.h"

namespace luxplan::study {

/// A user probe and its result; illuminances are maintained values in lx.
struct ProbeResult {
  transport::SamplePoint point;
  double total = 0;
  double direct = 0;
  double indirect = 0;
};

/// A room's wall and ceiling points (furniture-covered ones left out) and their maintained lx:
/// the radiosity patches with interreflections, points on the faces with direct light only.
struct RoomSurfaces {
  std::vector<compliance::SurfaceSample> walls;
  std::vector<compliance::SurfaceSample> ceiling;
  std::vector<double> wallIlluminance;     ///< maintained lx at each wall point
  std::vector<double> ceilingIlluminance;  ///< maintained lx at each ceiling point
  double spacing = 0;  ///< sampling length (the patch size with interreflections), m
};

struct AnalysisResult {
  std::vector<compliance::CalcGrid> grids;           ///< one per room
  std::vector<std::vector<double>> gridIlluminance;  ///< maintained lx at each grid point
  std::vector<compliance::RoomResult> rooms;
  std::vector<RoomSurfaces> surfaces;  ///< one per room (empty when not computed)
  std::vector<ProbeResult> probes;
  std::string transport = "direct only";  ///< what light transport was computed
  transport::DirectStats direct;
  transport::RadiosityStats radiosity;  ///< zero when interreflections were not computed
  transport::LightRefinementStats lightRefinement;  ///< links refined for this layout
  int solveIterations = 0;
  double solveResidual = 0;
  bool solveConverged = false;
  double solveSeconds = 0;
  double gatherSeconds = 0;
  std::uint64_t gatherRays = 0;
  double buildSeconds = 0;  ///< ray-casting structure build, s
  double totalSeconds = 0;
};

struct AnalysisOptions {
  bool interreflections = true;  ///< false: direct light only
  bool surfaces = true;          ///< also compute the illuminance on every room's walls and ceiling
  transport::RadiositySettings radiosity;
  /// A ray caster and a linked radiosity model of the same scene and settings to reuse (both or
  /// neither); null: built here.
  const transport::RayCaster* caster = nullptr;
  const transport::RadiosityModel* model = nullptr;
  /// Per room (in room order), per point of its grid (furniture already left out): 1 where the
  /// point is out of every light's reach and counts in no statistics (a design found it so).
  /// Empty: every point counts.
  std::vector<std::vector<std::uint8_t>> unlitPoints;
  /// The rooms to evaluate (sorted scene indices, selectRooms()); empty: every room. Every
  /// luminaire and surface of the model still carries light to them.
  std::vector<std::int32_t> rooms;
  /// Links refined for an earlier lighting of `model` (transport::LightRefinementCache), reused
  /// where this lighting's rounded shares are the same and replaced otherwise; null: none.
  transport::LightRefinementCache* lightCache = nullptr;
};

/// The EN 12464-1 calculation grid of every room in `rooms` (sorted scene indices; empty: every
/// room), in room order, points inside furniture left out.
std::vector<compliance::CalcGrid> roomGrids(const io::Project& project,
                                            const transport::RayCaster& caster,
                                            Diagnostics& diagnostics,
                                            const std::vector<std::int32_t>& rooms = {});
/// Sampling length on walls and ceilings for a room's grid, m: its work-plane spacing p, within
/// [0.25, 1] m.
double surfaceSpacing(const compliance::CalcGrid& grid);

/// The grids' points as gather points (work plane, +z), sorted by room.
std::vector<transport::GatherPoint> gridSamples(const std::vector<compliance::CalcGrid>& grids);

/// Runs the analysis of `project` with its luminaires at its grids and at `probes`.
AnalysisResult analyze(const io::Project& project,
                       const std::vector<transport::SamplePoint>& probes,
                       const AnalysisOptions& options, Progress& progress,
                       Diagnostics& diagnostics);

/// Reads probes from a CSV file with the header x,y,z,nx,ny,nz (m; the normal is normalised).
std::vector<transport::SamplePoint> readProbes(const std::filesystem::path& file);

}  // namespace luxplan::study
