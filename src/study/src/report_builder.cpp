// SPDX-License-Identifier: MIT
#include "luxplan/study/report_builder.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>

#include "luxplan/core/error.h"
#include "luxplan/core/version.h"
#include "luxplan/photometry/ugr.h"

namespace luxplan::study {
namespace {

std::string mounting(const Scene& scene, const Luminaire& l, int room) {
  if (room < 0) return "outside every room";
  const Room& r = scene.rooms[static_cast<std::size_t>(room)];
  const double below = r.floorZ + r.height - l.position.z();
  std::string text = below <= 0.05 ? "ceiling" : fmt::format("pendant, {:.2f} m below", below);
  if (l.aim.z() > -0.999)
    text += fmt::format(", aimed ({:.2f}, {:.2f}, {:.2f})", l.aim.x(), l.aim.y(), l.aim.z());
  return text;
}

std::string luminaireName(const Luminaire& l) {
  const std::string& name = l.photometry->metadata().name;
  if (!name.empty()) return name;
  if (photometry::isBuiltIn(l.photometrySource)) return l.photometrySource;
  return std::filesystem::path(l.photometrySource).stem().string();
}

std::string typeLabel(std::size_t index) {
  std::string label;
  for (std::size_t k = index + 1; k > 0; k = (k - 1) / 26)
    label.insert(label.begin(), static_cast<char>('A' + (k - 1) % 26));
  return label;
}

std::string edition(compliance::GridRule rule) {
  return rule == compliance::GridRule::En12464_2011 ? "EN 12464-1:2011" : "EN 12464-1:2021";
}

report::SurfaceResult surface(const compliance::SurfaceResult& s, bool checked, bool pass) {
  report::SurfaceResult out;
  out.computed = s.computed;
  out.checked = checked;
  out.pass = pass;
  out.areaM2 = s.areaM2;
  out.pointCount = s.pointCount;
  out.average = s.average;
  out.minimum = s.minimum;
  out.maximum = s.maximum;
  out.uniformity = s.uniformity;
  return out;
}

}  // namespace

std::string reportDate() {
  std::time_t t = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) {
    char* end = nullptr;
    const long long seconds = std::strtoll(epoch, &end, 10);
    if (end && *end == '\0' && end != epoch) t = static_cast<std::time_t>(seconds);
  }
  std::tm utc{};
  gmtime_r(&t, &utc);
  return fmt::format("{:04}-{:02}-{:02}", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday);
}

report::Report buildReport(const io::Project& project, const AnalysisResult& result,
                           const ReportContext& context, const Diagnostics& diagnostics) {
  const Scene& scene = project.scene;
  const compliance::Settings& settings = project.settings;
  report::Report out;

  report::ProjectInfo& info = out.project;
  info.name = project.name;
  info.modelFile = project.file.string();
  info.date = reportDate();
  info.edition = edition(settings.gridRule);
  info.maintenanceFactor = settings.maintenanceFactor;
  info.softwareVersion = luxplan::version();
  info.command = context.command;
  info.part = context.part;

  // Luminaires: their room, mounting and type (one per photometry and flux).
  std::map<std::tuple<std::string, std::string, long long>, std::size_t> typeIndex;
  std::vector<int> luminaireRoom;
  for (const Luminaire& l : scene.luminaires) {
    const int room = scene.roomHolding(l.position);
    luminaireRoom.push_back(room);
    const auto key =
        std::make_tuple(luminaireName(l), l.photometrySource, std::llround(l.photometry->flux()));
    auto [it, added] = typeIndex.try_emplace(key, out.luminaireTypes.size());
    if (added) {
      report::LuminaireType t;
      t.type = typeLabel(out.luminaireTypes.size());
      t.name = std::get<0>(key);
      t.photometryFile = l.photometrySource;
      t.fluxLm = l.photometry->flux();
      t.powerW = l.powerW;
      try {
        const photometry::UgrTable ugr = photometry::ugrTable(*l.photometry, l.photometrySource);
        t.ugrCrosswise = ugr.referenceCrosswise();
        t.ugrEndwise = ugr.referenceEndwise();
      } catch (const Error& e) {
        t.ugrNote = e.message();
      }
      out.luminaireTypes.push_back(t);
    }
    ++out.luminaireTypes[it->second].count;
    report::Luminaire entry;
    entry.id = l.id;
    entry.type = out.luminaireTypes[it->second].type;
    entry.photometryFile = l.photometrySource;
    entry.position = l.position;
    entry.aim = l.aim;
    entry.spinDeg = l.spinDeg;
    entry.mounting = mounting(scene, l, room);
    entry.room = room >= 0 ? scene.rooms[static_cast<std::size_t>(room)].name : "";
    entry.fluxLm = l.photometry->flux();
    entry.powerW = l.powerW;
    out.installedPowerW += l.powerW;
    out.luminaires.push_back(entry);
  }

  out.allPass = true;
  for (std::size_t i = 0; i < result.rooms.size(); ++i) {
    const compliance::RoomResult& r = result.rooms[i];
    const compliance::CalcGrid& g = result.grids[i];
    const Room& room = scene.rooms[static_cast<std::size_t>(r.room)];
    report::RoomResult rr;
    rr.name = room.name;
    rr.label = room.label();
    rr.storey = room.storey;
    rr.type = room.type;
    rr.areaM2 = r.areaM2;
    report::Requirement& q = rr.requirement;
    q.type = r.requirement.type;
    q.task = r.requirement.task;
    q.source = r.requirement.reference;
    q.withinStandard = r.requirement.withinStandard;
    q.fallback = r.requirementFromFallback;
    q.tableIlluminance = r.requirement.maintainedIlluminance;
    q.tableUniformity = r.requirement.uniformity;
    q.ugrLimit = r.requirement.ugrLimit;
    q.colourRendering = r.requirement.colourRendering;
    q.tableWallIlluminance = r.requirement.wallIlluminance;
    q.tableCeilingIlluminance = r.requirement.ceilingIlluminance;
    q.tableWallCeilingUniformity = r.requirement.wallCeilingUniformity;
    q.wallCeilingSource = r.requirement.wallCeilingReference;
    q.illuminance = r.targetIlluminance;
    q.uniformity = r.targetUniformity;
    q.wallIlluminance = r.targetWallIlluminance;
    q.ceilingIlluminance = r.targetCeilingIlluminance;
    q.wallCeilingUniformity = r.targetWallCeilingUniformity;
    rr.pointCount = r.pointCount;
    rr.average = r.average;
    rr.minimum = r.minimum;
    rr.maximum = r.maximum;
    rr.uniformity = r.uniformity;
    rr.passIlluminance = r.pointCount > 0 && r.average >= r.targetIlluminance;
    rr.passUniformity = r.pointCount > 0 && r.uniformity >= r.targetUniformity;
    rr.walls = surface(r.walls, r.wallsChecked, r.passWalls);
    rr.ceiling = surface(r.ceiling, r.ceilingChecked, r.passCeiling);
    rr.surfaceSpacing = i < result.surfaces.size() ? result.surfaces[i].spacing : 0;
    rr.colourRenderingRequired = r.colourRendering.required;
    rr.colourRenderingLowest = r.colourRendering.lowest;
    rr.colourRenderingUnknown = r.colourRendering.unknown;
    rr.colourRenderingVerdict = compliance::toString(r.colourRendering.verdict);
    rr.ugrLimit = r.glare.limit;
    rr.ugrMaximum = r.glare.maximum;
    rr.ugrObserver = r.glare.worst.eye;
    rr.ugrDirection = r.glare.worst.direction;
    rr.ugrObservers = r.glare.views.size();
    for (const Vec3& eye : compliance::eyesOf(r.glare.views)) rr.ugrEyes.push_back(eye.head<2>());
    rr.ugrObserverName = r.glare.worst.name;
    rr.ugrVerdict = compliance::toString(r.glare.verdict);
    rr.ugrNote = r.glare.note;
    rr.cylindricalPoints = r.cylindrical.points;
    rr.cylindricalMean = r.cylindrical.mean;
    rr.cylindricalUniformity = r.cylindrical.uniformity;
    rr.eyeHorizontal = r.cylindrical.horizontal;
    rr.modelling = r.cylindrical.modelling;
    rr.cylindricalTarget = r.cylindrical.target;
    rr.cylindricalVerdict = compliance::toString(r.cylindrical.verdict);
    rr.pass = r.pass;
    out.allPass = out.allPass && r.pass;

    report::Grid& grid = rr.grid;
    grid.origin = g.origin;
    grid.axisU = g.axisU;
    grid.axisV = g.axisV;
    grid.lengthU = g.lengthU;
    grid.lengthV = g.lengthV;
    grid.countU = g.countU;
    grid.countV = g.countV;
    grid.spacingU = g.spacingU;
    grid.spacingV = g.spacingV;
    grid.workPlaneZ = g.workPlaneZ;
    grid.workPlaneHeight = g.workPlaneZ - room.floorZ;
    grid.borderZone = g.borderZone;
    grid.dimension = g.dimension;
    grid.maxSpacing = g.maxSpacing;
    grid.excludedInsideFurniture = g.excludedInsideFurniture;
    for (std::size_t k = 0; k < g.points.size(); ++k)
      grid.points.push_back(
          {g.cells[k][0], g.cells[k][1], g.points[k], result.gridIlluminance[i][k]});

    rr.outline = room.footprint;
    for (std::size_t j = 0; j < scene.luminaires.size(); ++j)
      if (luminaireRoom[j] == r.room) {
        rr.luminaireIds.push_back(scene.luminaires[j].id);
        rr.installedPowerW += scene.luminaires[j].powerW;
      }
    rr.powerDensityWm2 = r.areaM2 > 0 ? rr.installedPowerW / r.areaM2 : 0;
    out.rooms.push_back(std::move(rr));
  }

  // Furniture seen from above: upward faces inside a room's footprint and height.
  for (std::size_t t = 0; t < scene.triangleCount(); ++t) {
    if (scene.faceRoles()[t] != SurfaceRole::Furniture || scene.faceNormal(t).z() < 0.5) continue;
    const auto& tri = scene.triangles()[t];
    const Vec3 a = scene.vertices()[tri[0]], b = scene.vertices()[tri[1]],
               c = scene.vertices()[tri[2]];
    const int room = scene.roomHolding((a + b + c) / 3);
    if (room < 0) continue;
    for (std::size_t i = 0; i < result.rooms.size(); ++i)
      if (result.rooms[i].room == room)
        out.rooms[i].furniture.push_back({a.head<2>(), b.head<2>(), c.head<2>()});
  }

  report::CalculationSettings& s = out.settings;
  s.gridRule = compliance::toString(settings.gridRule);
  s.gridPoints =
      "cell centres of the calculation area (room less the border zone); points per side = d/p "
      "rounded to the nearest whole number (2021) or up (2011), p = 0.2 × 5^log10(d) ≤ 10 m, d the "
      "longer side (the shorter when the longer is at least twice as long)";
  s.borderZone = settings.borderZone;
  s.workPlaneHeight = settings.workPlaneHeight;
  s.gridSpacing = settings.gridSpacing;
  s.maintenanceFactor = settings.maintenanceFactor;
  s.glareEyeHeight = settings.glare.eyeHeight;
  s.glareSpacing = settings.glare.spacing;
  s.glareViewStepDeg = settings.glare.viewStepDeg;
  s.transport = result.transport;
  s.interreflections = context.interreflections;
  s.patchSize = context.radiosity.patchSize;
  s.epsilon = context.radiosity.epsilon;
  s.minArea = context.radiosity.minArea;
  s.visibilityRays = context.radiosity.visibilityRays;
  s.tolerance = context.radiosity.tolerance;
  s.solver = context.radiosity.gaussSeidel
                 ? fmt::format("Gauss-Seidel, over-relaxed (ω = {}), with push-pull",
                               transport::kOverRelaxation)
                 : std::string("Jacobi with push-pull");
  s.directSamplesPerPatch = context.radiosity.directSamples;
  s.iterations = result.solveIterations;
  s.residual = result.solveResidual;
  s.converged = result.solveConverged;
  s.visibility = "one Embree occlusion ray per luminaire and point";
  s.furniture = "grid points (and wall points) inside closed furniture are left out";
  s.surfaces =
      context.interreflections
          ? "area-weighted mean irradiance of the room's wall and ceiling patches of the radiosity "
            "solution (E = B / ρ per patch: direct + interreflected), patches inside furniture "
            "left out"
          : "area-weighted mean direct illuminance on the room's wall and ceiling faces, each face "
            "cut into "
            "equal triangles of side at most the room's grid spacing p (within 0.25-1 m), one "
            "point at "
            "each centroid, points inside furniture left out";
  s.values = "maintained illuminance = computed × maintenance factor";
  std::map<std::uint32_t, std::set<std::string>> roles;
  for (std::size_t t = 0; t < scene.triangleCount(); ++t)
    roles[scene.faceMaterials()[t]].insert(toString(scene.faceRoles()[t]));
  for (const auto& [material, used] : roles) {
    report::Material m;
    m.name = scene.materials()[material].name;
    m.reflectance = scene.materials()[material].reflectance;
    for (const std::string& role : used) m.roles += (m.roles.empty() ? "" : ", ") + role;
    s.materials.push_back(m);
  }
  out.warnings = diagnostics.warnings;
  return out;
}

}  // namespace luxplan::study
