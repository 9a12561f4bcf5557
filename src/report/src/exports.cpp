// SPDX-License-Identifier: MIT
#include "luxplan/report/exports.h"

#include <fmt/format.h>

namespace luxplan::report {
namespace {

nlohmann::json optionalNumber(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
}

nlohmann::json surfaceJson(const SurfaceResult& s, double target) {
  if (!s.computed) return {{"computed", false}, {"target_E_lx", target}};
  return {{"computed", true},     {"checked", s.checked},   {"pass", s.pass},
          {"area_m2", s.areaM2},  {"points", s.pointCount}, {"E_lx", s.average},
          {"Emin_lx", s.minimum}, {"Emax_lx", s.maximum},   {"U0", s.uniformity},
          {"target_E_lx", target}};
}

std::string quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Shortest text that reads back as the same double, as the JSON writer does.
std::string number(double v) { return fmt::format("{}", v); }

}  // namespace

nlohmann::json roomJson(const RoomResult& r, bool withPoints) {
  const Requirement& q = r.requirement;
  nlohmann::json room = {{"name", r.name},
                         {"storey", r.storey},
                         {"type", r.type},
                         {"area_m2", r.areaM2},
                         {"points", r.pointCount},
                         {"Em_lx", r.average},
                         {"Emin_lx", r.minimum},
                         {"Emax_lx", r.maximum},
                         {"U0", r.uniformity},
                         {"target_Em_lx", q.illuminance},
                         {"target_U0", q.uniformity},
                         {"target_E_wall_lx", q.wallIlluminance},
                         {"target_E_ceiling_lx", q.ceilingIlluminance},
                         {"pass", r.pass},
                         {"pass_Em", r.passIlluminance},
                         {"pass_U0", r.passUniformity},
                         {"walls", surfaceJson(r.walls, q.wallIlluminance)},
                         {"ceiling", surfaceJson(r.ceiling, q.ceilingIlluminance)},
                         {"surface_spacing_m", r.surfaceSpacing},
                         {"installed_power_w", r.installedPowerW},
                         {"power_density_w_m2", r.powerDensityWm2},
                         {"luminaires", r.luminaireIds},
                         {"requirement",
                          {{"type", q.type},
                           {"task", q.task},
                           {"Em_lx", q.tableIlluminance},
                           {"U0", q.tableUniformity},
                           {"UGR_L", optionalNumber(q.ugrLimit)},
                           {"Ra", optionalNumber(q.colourRendering)},
                           {"E_wall_lx", optionalNumber(q.tableWallIlluminance)},
                           {"E_ceiling_lx", optionalNumber(q.tableCeilingIlluminance)},
                           {"U0_wall_ceiling", optionalNumber(q.tableWallCeilingUniformity)},
                           {"within_standard", q.withinStandard},
                           {"fallback", q.fallback},
                           {"source", q.source},
                           {"source_wall_ceiling", q.wallCeilingSource}}},
                         {"grid",
                          {{"workplane_z_m", r.grid.workPlaneZ},
                           {"workplane_height_m", r.grid.workPlaneHeight},
                           {"border_m", r.grid.borderZone},
                           {"dimension_m", r.grid.dimension},
                           {"max_spacing_m", r.grid.maxSpacing},
                           {"spacing_m", {r.grid.spacingU, r.grid.spacingV}},
                           {"count", {r.grid.countU, r.grid.countV}},
                           {"excluded_inside_furniture", r.grid.excludedInsideFurniture}}}};
  // Ra: the verdict always, the numbers where they are known (never a null).
  room["Ra_verdict"] = r.colourRenderingVerdict;
  if (r.colourRenderingRequired) room["Ra_required"] = *r.colourRenderingRequired;
  if (r.colourRenderingLowest) room["Ra_min"] = *r.colourRenderingLowest;
  room["Ra_unknown_luminaires"] = r.colourRenderingUnknown;
  // UGR by the observer method: the verdict always, the numbers where they are known.
  room["UGR_verdict"] = r.ugrVerdict;
  if (r.ugrLimit) room["UGR_limit"] = *r.ugrLimit;
  if (r.ugrMaximum) {
    room["UGR_max"] = *r.ugrMaximum;
    room["UGR_observer"] = {
        {"eye_m", {r.ugrObserver.x(), r.ugrObserver.y(), r.ugrObserver.z()}},
        {"direction", {r.ugrDirection.x(), r.ugrDirection.y(), r.ugrDirection.z()}}};
    if (!r.ugrObserverName.empty()) room["UGR_observer"]["name"] = r.ugrObserverName;
  }
  room["UGR_observers"] = r.ugrObservers;
  if (!r.ugrNote.empty()) room["UGR_note"] = r.ugrNote;
  // Cylindrical illuminance and modelling at the observers' eyes (EN 12464-1:2021).
  room["Ez_lx"] = r.cylindricalMean;
  room["Ez_U0"] = r.cylindricalUniformity;
  room["Eh_eye_lx"] = r.eyeHorizontal;
  room["modelling"] = r.modelling;
  room["Ez_points"] = r.cylindricalPoints;
  room["Ez_verdict"] = r.cylindricalVerdict;
  if (r.cylindricalTarget) room["target_Ez_lx"] = *r.cylindricalTarget;
  if (withPoints) {
    nlohmann::json points = nlohmann::json::array();
    for (const GridPoint& p : r.grid.points)
      points.push_back({p.position.x(), p.position.y(), p.position.z(), p.illuminance});
    room["grid"]["points_xyz_E"] = std::move(points);
  }
  return room;
}

nlohmann::json reportJson(const Report& report) {
  const ProjectInfo& p = report.project;
  const CalculationSettings& s = report.settings;
  nlohmann::json doc;
  doc["format"] = "luxplan-compliance-report";
  doc["luxplan_version"] = p.softwareVersion;
  doc["project"] = {{"name", p.name},       {"model", p.modelFile},
                    {"date", p.date},       {"standard", p.standard},
                    {"edition", p.edition}, {"maintenance_factor", p.maintenanceFactor},
                    {"command", p.command}};
  doc["project"]["part"] = p.part.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.part);
  doc["all_pass"] = report.allPass;
  nlohmann::json materials = nlohmann::json::array();
  for (const Material& m : s.materials)
    materials.push_back({{"name", m.name}, {"reflectance", m.reflectance}, {"surfaces", m.roles}});
  doc["settings"] = {
      {"grid_rule", s.gridRule},
      {"grid_points", s.gridPoints},
      {"border_m", s.borderZone},
      {"workplane_height_m", s.workPlaneHeight},
      {"grid_spacing_m",
       s.gridSpacing ? nlohmann::json(*s.gridSpacing) : nlohmann::json("EN 12464-1 rule")},
      {"maintenance_factor", s.maintenanceFactor},
      {"glare_observers",
       {{"eye_height_m", s.glareEyeHeight},
        {"spacing_m", s.glareSpacing},
        {"view_step_deg", s.glareViewStepDeg}}},
      {"transport", s.transport},
      {"visibility", s.visibility},
      {"furniture", s.furniture},
      {"surfaces", s.surfaces},
      {"values", s.values},
      {"materials", materials},
      {"radiosity", s.interreflections
                        ? nlohmann::json{{"patch_size_m", s.patchSize},
                                         {"epsilon_m2", s.epsilon},
                                         {"min_area_m2", s.minArea},
                                         {"visibility_rays", s.visibilityRays},
                                         {"tolerance", s.tolerance},
                                         {"solver", s.solver},
                                         {"direct_samples_per_patch", s.directSamplesPerPatch},
                                         {"iterations", s.iterations},
                                         {"residual", s.residual},
                                         {"converged", s.converged}}
                        : nlohmann::json()}};
  doc["rooms"] = nlohmann::json::array();
  for (const RoomResult& r : report.rooms) doc["rooms"].push_back(roomJson(r, true));
  doc["luminaires"] = nlohmann::json::array();
  for (const Luminaire& l : report.luminaires)
    doc["luminaires"].push_back({{"id", l.id},
                                 {"type", l.type},
                                 {"photometry", l.photometryFile},
                                 {"position", {l.position.x(), l.position.y(), l.position.z()}},
                                 {"aim", {l.aim.x(), l.aim.y(), l.aim.z()}},
                                 {"spin_deg", l.spinDeg},
                                 {"mounting", l.mounting},
                                 {"room", l.room},
                                 {"flux_lm", l.fluxLm},
                                 {"power_w", l.powerW}});
  doc["luminaire_types"] = nlohmann::json::array();
  for (const LuminaireType& t : report.luminaireTypes) {
    nlohmann::json type = {
        {"type", t.type},      {"name", t.name},      {"photometry", t.photometryFile},
        {"flux_lm", t.fluxLm}, {"power_w", t.powerW}, {"count", t.count}};
    // The CIE 190 reference UGR (4H × 8H, 70/50/20, S = 0.25 H); absent where it does not apply.
    if (t.ugrCrosswise && t.ugrEndwise)
      type["ugr_4Hx8H"] = {{"crosswise", *t.ugrCrosswise}, {"endwise", *t.ugrEndwise}};
    else
      type["ugr_note"] = t.ugrNote;
    doc["luminaire_types"].push_back(type);
  }
  doc["installed_power_w"] = report.installedPowerW;
  doc["warnings"] = report.warnings;
  return doc;
}

std::string roomsCsv(const Report& report) {
  std::string out =
      "room,storey,type,area_m2,points,target_Em_lx,target_U0,Em_lx,Emin_lx,Emax_lx,U0,target_E_"
      "wall_lx,"
      "E_wall_lx,U0_wall,target_E_ceiling_lx,E_ceiling_lx,U0_ceiling,installed_power_w,power_"
      "density_w_m2,target_Ra,Ra_min,Ra_verdict,UGR_limit,UGR_max,UGR_verdict,Ez_lx,Ez_U0,"
      "modelling,pass,"
      "requirement,requirement_source\n";
  auto surface = [](const SurfaceResult& s, double v) {
    return s.computed ? number(v) : std::string();
  };
  for (const RoomResult& r : report.rooms) {
    const Requirement& q = r.requirement;
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},"
        "{}\n",
        quote(r.name), quote(r.storey), quote(r.type), number(r.areaM2), r.pointCount,
        number(q.illuminance), number(q.uniformity), number(r.average), number(r.minimum),
        number(r.maximum), number(r.uniformity), number(q.wallIlluminance),
        surface(r.walls, r.walls.average), surface(r.walls, r.walls.uniformity),
        number(q.ceilingIlluminance), surface(r.ceiling, r.ceiling.average),
        surface(r.ceiling, r.ceiling.uniformity), number(r.installedPowerW),
        number(r.powerDensityWm2),
        r.colourRenderingRequired ? number(*r.colourRenderingRequired) : std::string(),
        r.colourRenderingLowest ? number(*r.colourRenderingLowest) : std::string(),
        r.colourRenderingVerdict, r.ugrLimit ? number(*r.ugrLimit) : std::string(),
        r.ugrMaximum ? number(*r.ugrMaximum) : std::string(), r.ugrVerdict,
        number(r.cylindricalMean), number(r.cylindricalUniformity), number(r.modelling),
        r.pass ? "true" : "false", quote(q.type), quote(q.source));
  }
  return out;
}

std::string pointsCsv(const Report& report) {
  std::string out = "room,iu,iv,x_m,y_m,z_m,E_lx\n";
  for (const RoomResult& r : report.rooms)
    for (const GridPoint& p : r.grid.points)
      out +=
          fmt::format("{},{},{},{},{},{},{}\n", quote(r.name), p.iu, p.iv, number(p.position.x()),
                      number(p.position.y()), number(p.position.z()), number(p.illuminance));
  return out;
}

}  // namespace luxplan::report
