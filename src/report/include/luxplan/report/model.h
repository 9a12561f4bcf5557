// SPDX-License-Identifier: MIT
// The compliance report as plain data: what the CLI computed, ready to be drawn or exported.
// Nothing here is computed by the report library; every number is filled in by the caller.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "luxplan/core/geometry.h"

namespace luxplan::report {

/// Who, what and when.
struct ProjectInfo {
  std::string name;
  std::string modelFile;  ///< the model or project file analysed
  std::string date;       ///< date of the calculation, ISO 8601 (YYYY-MM-DD)
  std::string standard = "EN 12464-1";
  std::string edition;           ///< "EN 12464-1:2021" or "EN 12464-1:2011"
  double maintenanceFactor = 0;  ///< maintained / initial illuminance
  std::string softwareVersion;   ///< LUXPLAN_VERSION
  std::string command;           ///< "analyze" or "design"
  /// The part of the building the report covers ("storey Level 2 (12 of 36 rooms)"); empty:
  /// the whole building. The light of the rest still counts where it reaches.
  std::string part;
};

/// The requirement a room was checked against: the table row and the room's overrides.
struct Requirement {
  std::string type;                ///< requirements-table key of the row
  std::string task;                ///< the row's task or activity
  std::string source;              ///< where the row comes from
  bool withinStandard = true;      ///< false: guidance outside EN 12464-1's scope
  bool fallback = false;           ///< the room's type was unknown; the fallback row was used
  double tableIlluminance = 0;     ///< the row's Em, lx
  double tableUniformity = 0;      ///< the row's U0
  std::optional<double> ugrLimit;  ///< the row's UGR_L (informative)
  std::optional<double> colourRendering;          ///< the row's minimum Ra
  std::optional<double> tableWallIlluminance;     ///< the row's wall Em, lx
  std::optional<double> tableCeilingIlluminance;  ///< the row's ceiling Em, lx
  std::optional<double> tableWallCeilingUniformity;
  std::string wallCeilingSource;
  double illuminance = 0;         ///< required Em after overrides, lx
  double uniformity = 0;          ///< required U0 after overrides
  double wallIlluminance = 0;     ///< required wall Em after overrides, lx (0: none)
  double ceilingIlluminance = 0;  ///< required ceiling Em after overrides, lx (0: none)
  double wallCeilingUniformity =
      0;  ///< the row's U0 on walls and ceiling (informative, not checked)
};

/// Illuminance statistics of a room's walls or ceiling, maintained lx.
struct SurfaceResult {
  bool computed = false;  ///< false: no faces of this kind, or not computed
  bool checked = false;   ///< part of the verdict
  bool pass = true;       ///< meets its requirement (true when not checked)
  double areaM2 = 0;      ///< sampled area, m²
  std::size_t pointCount = 0;
  double average = 0, minimum = 0, maximum = 0;  ///< lx
  double uniformity = 0;
};

/// One calculation point of the work-plane grid.
struct GridPoint {
  int iu = 0, iv = 0;            ///< cell indices along the grid axes
  Vec3 position = Vec3::Zero();  ///< m
  double illuminance = 0;        ///< maintained lx
};

/// A room's work-plane grid: a rectangle of countU × countV cells along axisU/axisV from
/// origin; points at cell centres (some missing: outside the room or inside furniture).
struct Grid {
  Vec2 origin{0, 0};                ///< corner of the calculation area, m
  Vec2 axisU{1, 0}, axisV{0, 1};    ///< unit vectors in plan
  double lengthU = 0, lengthV = 0;  ///< m
  int countU = 0, countV = 0;
  double spacingU = 0, spacingV = 0;  ///< m
  double workPlaneZ = 0;              ///< absolute height, m
  double workPlaneHeight = 0;         ///< above the room floor, m
  double borderZone = 0;              ///< m
  double dimension = 0;               ///< d of the grid rule, m
  double maxSpacing = 0;              ///< p of the grid rule, m
  std::size_t excludedInsideFurniture = 0;
  std::vector<GridPoint> points;
};

/// A room's result.
struct RoomResult {
  std::string name;   ///< the room's identifier (IfcSpace Name, plan room name)
  std::string label;  ///< what pages show: the name and the long name ("4 Schlafzimmer")
  std::string storey;
  std::string type;
  double areaM2 = 0;  ///< footprint area, m²
  Requirement requirement;
  std::size_t pointCount = 0;
  double average = 0;            ///< Em, maintained lx
  double minimum = 0;            ///< Emin, lx
  double maximum = 0;            ///< Emax, lx
  double uniformity = 0;         ///< U0 = Emin / Em
  bool passIlluminance = false;  ///< Em ≥ required Em
  bool passUniformity = false;   ///< U0 ≥ required U0
  SurfaceResult walls;
  SurfaceResult ceiling;
  double surfaceSpacing = 0;                      ///< sampling length on walls and ceiling, m
  std::optional<double> colourRenderingRequired;  ///< minimum Ra (row or room override)
  std::optional<double>
      colourRenderingLowest;           ///< lowest Ra of the room's luminaires that give one
  int colourRenderingUnknown = 0;      ///< the room's luminaires that give no Ra
  std::string colourRenderingVerdict;  ///< "pass", "fail", "unknown", "not required"
  std::optional<double> ugrLimit;      ///< UGR_L (row or room override)
  std::optional<double> ugrMaximum;    ///< the largest UGR over the room's observers (CIE 117)
  Vec3 ugrObserver = Vec3::Zero();     ///< the eye of the worst observer, m
  Vec3 ugrDirection = Vec3::Zero();    ///< its (horizontal) direction of view
  std::string ugrObserverName;         ///< the project's name of its position; empty on the lattice
  std::size_t ugrObservers = 0;        ///< observer positions × directions rated
  std::vector<Vec2> ugrEyes;  ///< the observers' positions in plan, m (each looks several ways)
  std::string ugrVerdict;     ///< "pass", "fail", "unknown", "not required"
  std::string ugrNote;        ///< why it is unknown
  std::size_t cylindricalPoints = 0;        ///< the observers' eyes Ez is computed at
  double cylindricalMean = 0;               ///< Ēz, maintained lx
  double cylindricalUniformity = 0;         ///< U0,z
  double eyeHorizontal = 0;                 ///< Ēh at the same eyes, lx
  double modelling = 0;                     ///< Ēz / Ēh
  std::optional<double> cylindricalTarget;  ///< required Ēz (target_Ez), lx
  std::string cylindricalVerdict;           ///< "pass", "fail", "unknown", "not required"
  bool pass = false;  ///< every checked requirement met (an unknown Ra is not a fail)
  Grid grid;
  Polygon2 outline;                            ///< footprint, m
  std::vector<std::array<Vec2, 3>> furniture;  ///< upward furniture faces in plan, m
  std::vector<std::string> luminaireIds;       ///< luminaires inside the room
  double installedPowerW = 0;                  ///< W (0 when unknown)
  double powerDensityWm2 = 0;                  ///< installed power / area, W/m²
};

/// One luminaire of the layout.
struct Luminaire {
  std::string id;
  std::string type;              ///< type label (see LuminaireType)
  std::string photometryFile;    ///< "isotropic", "lambertian" or the file
  Vec3 position = Vec3::Zero();  ///< photometric centre, m
  Vec3 aim = Vec3(0, 0, -1);
  double spinDeg = 0;
  std::string mounting;  ///< "ceiling", "pendant 0.32 m below ceiling", ...
  std::string room;      ///< room it hangs in ("" when none)
  double fluxLm = 0;     ///< lm
  double powerW = 0;     ///< W (0: unknown)
};

/// Luminaires of one photometry and flux.
struct LuminaireType {
  std::string type;  ///< "A", "B", ...
  std::string name;  ///< the photometry's luminaire name
  std::string photometryFile;
  double fluxLm = 0;
  double powerW = 0;
  int count = 0;
  /// The type's reference UGR from its CIE 190 table (4H × 8H, 70/50/20, spacing 0.25 H, at this
  /// flux), viewed crosswise and endwise; absent when the table does not apply (no luminous
  /// area, or an up-light), with the reason in ugrNote.
  std::optional<double> ugrCrosswise, ugrEndwise;
  std::string ugrNote;
};

/// A material and what it covers.
struct Material {
  std::string name;
  double reflectance = 0;
  std::string roles;  ///< "wall, ceiling", ...
};

/// Everything that determined the numbers.
struct CalculationSettings {
  std::string gridRule;               ///< "EN12464-1:2021"
  std::string gridPoints;             ///< how points are placed
  double borderZone = 0;              ///< project default, m
  double workPlaneHeight = 0;         ///< project default, m
  std::optional<double> gridSpacing;  ///< forced spacing, m
  double maintenanceFactor = 0;
  double glareEyeHeight = 0;    ///< glare observers' eyes above the floor, project default, m
  double glareSpacing = 0;      ///< between glare observers, m
  double glareViewStepDeg = 0;  ///< between an eye's view directions, degrees
  std::string transport;        ///< "direct only" / "direct + indirect (hierarchical radiosity)"
  bool interreflections = false;
  double patchSize = 0;  ///< m
  double epsilon = 0;    ///< m²
  double minArea = 0;    ///< m²
  int visibilityRays = 0;
  double tolerance = 0;
  std::string solver;
  int directSamplesPerPatch = 0;
  int iterations = 0;
  double residual = 0;
  bool converged = false;
  std::string visibility;
  std::string furniture;
  std::string surfaces;  ///< how wall and ceiling illuminance is computed
  std::string values;    ///< "maintained = computed × maintenance factor"
  std::vector<Material> materials;
};

/// The whole report.
struct Report {
  ProjectInfo project;
  std::vector<RoomResult> rooms;
  std::vector<Luminaire> luminaires;
  std::vector<LuminaireType> luminaireTypes;
  double installedPowerW = 0;  ///< W
  CalculationSettings settings;
  std::vector<std::string> warnings;
  bool allPass = false;  ///< every room meets its requirements
};

}  // namespace luxplan::report
