// SPDX-License-Identifier: MIT
#include "luxplan/io/project.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/io/ifc_reader.h"
#include "luxplan/io/json_file.h"
#include "luxplan/io/luminaire_file.h"
#include "luxplan/io/plan_reader.h"
#include "room_observers.h"

namespace luxplan::io {
namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == b; });
}

compliance::Settings readSettings(const JsonObject& object, Diagnostics& diagnostics) {
  compliance::Settings settings;
  if (auto rule = object.optionalString("grid_rule")) {
    auto parsed = compliance::parseGridRule(*rule);
    if (!parsed)
      object.fail("unknown grid rule \"" + *rule + "\" (use EN12464-1:2021 or EN12464-1:2011)",
                  "grid_rule");
    settings.gridRule = *parsed;
  }
  if (object.has("border")) settings.borderZone = object.numberIn("border", 0, 10);
  if (object.has("workplane_height"))
    settings.workPlaneHeight = object.numberIn("workplane_height", 0, 10);
  if (object.has("glare")) {
    const JsonObject glare = object.object("glare");
    if (glare.has("eye_height")) settings.glare.eyeHeight = glare.numberIn("eye_height", 0.1, 10);
    if (glare.has("spacing")) settings.glare.spacing = glare.numberIn("spacing", 0.1, 100);
    if (glare.has("view_step_deg")) {
      const double step = glare.numberIn("view_step_deg", 1, 90);
      if (std::abs(90 / step - std::round(90 / step)) > 1e-9)
        glare.fail(
            "the view step must divide 90° (90, 45, 30, 15, 10, 5, ...), so the room's main axes "
            "are among the views",
            "view_step_deg");
      settings.glare.viewStepDeg = step;
    }
    glare.finish(diagnostics);
  }
  if (object.has("grid_spacing")) settings.gridSpacing = object.numberIn("grid_spacing", 0.01, 10);
  if (object.has("maintenance_factor")) {
    settings.maintenanceFactor = object.numberIn("maintenance_factor", 0, 1);
    if (settings.maintenanceFactor <= 0)
      object.fail("maintenance factor must be positive", "maintenance_factor");
  }
  object.finish(diagnostics);
  return settings;
}

void applyRoomOverrides(const JsonObject& entry, Room& room, Diagnostics& diagnostics) {
  if (auto type = entry.optionalString("type")) room.type = *type;
  RoomCalculation& calc = room.calculation;
  if (entry.has("workplane_height"))
    calc.workPlaneHeight = entry.numberIn("workplane_height", 0, 10);
  if (entry.has("border")) calc.borderZone = entry.numberIn("border", 0, 10);
  if (entry.has("grid_spacing")) calc.gridSpacing = entry.numberIn("grid_spacing", 0.01, 10);
  if (entry.has("target_Em")) calc.targetIlluminance = entry.numberIn("target_Em", 0, 1e5);
  if (entry.has("target_U0")) calc.targetUniformity = entry.numberIn("target_U0", 0, 1);
  if (entry.has("target_E_wall"))
    calc.targetWallIlluminance = entry.numberIn("target_E_wall", 0, 1e5);
  if (entry.has("target_E_ceiling"))
    calc.targetCeilingIlluminance = entry.numberIn("target_E_ceiling", 0, 1e5);
  if (entry.has("target_Ra")) calc.targetColourRendering = entry.numberIn("target_Ra", 0, 100);
  if (entry.has("target_UGR")) calc.targetUgrLimit = entry.numberIn("target_UGR", 0, 40);
  if (entry.has("target_Ez")) calc.targetCylindrical = entry.numberIn("target_Ez", 0, 1e5);
  detail::readObserverFields(entry, room, 1.0, diagnostics);
}

// Faces the importer left without a room go to the declared room that contains them.
void assignFacesToRooms(Scene& scene) {
  const double tolerance = 0.05;  // m: faces on the room's floor, ceiling and walls
  for (std::size_t t = 0; t < scene.triangleCount(); ++t) {
    if (scene.faceRooms()[t] >= 0) continue;
    const auto& tri = scene.triangles()[t];
    const Vec3 c =
        (scene.vertices()[tri[0]] + scene.vertices()[tri[1]] + scene.vertices()[tri[2]]) / 3;
    for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
      const Room& room = scene.rooms[r];
      if (c.z() < room.floorZ - tolerance || c.z() > room.floorZ + room.height + tolerance)
        continue;
      const Vec2 p(c.x(), c.y());
      if (contains(room.footprint, p) || distanceToBoundary(room.footprint, p) < tolerance) {
        scene.faceRooms()[t] = static_cast<std::int32_t>(r);
        break;
      }
    }
  }
}

Project readProjectFile(const std::filesystem::path& file, const LoadOptions& options,
                        Diagnostics& diagnostics) {
  const nlohmann::json root = readJsonFile(file);
  JsonObject object(root, file.string(), "");
  if (auto format = object.optionalString("format"); format && *format != "luxplan-project")
    object.fail("format must be \"luxplan-project\"", "format");
  if (auto version = object.optionalNumber("version"); version && *version != 1)
    object.fail("unsupported project version", "version");

  Project project;
  project.file = file;
  project.name = object.optionalString("name").value_or(file.stem().stem().string());
  const JsonObject geometry = object.object("geometry");
  project.geometry = geometry.path("file", file.parent_path());
  LoadOptions geometryOptions = options;
  if (!geometryOptions.unit)
    if (auto unit = geometry.optionalString("unit"))
      geometryOptions.unit =
          parseLengthUnit(*unit, file.string() + ": " + geometry.pointer("unit"));
  if (!geometryOptions.yUp)
    if (auto up = geometry.optionalString("up")) {
      if (*up != "y" && *up != "z") geometry.fail("up must be \"y\" or \"z\"", "up");
      geometryOptions.yUp = *up == "y";
    }
  geometry.finish(diagnostics);

  const InputKind kind = geometry.loading("file", [&] { return inputKind(project.geometry); });
  if (kind == InputKind::Project)
    geometry.fail("a project cannot use another project as geometry", "file");
  project.scene = geometry.loading("file", [&] {
    if (kind == InputKind::Plan) return readPlan(project.geometry, diagnostics);
    if (kind == InputKind::Ifc) {
      IfcOptions ifc;
      ifc.openDoors = options.openDoors;
      return readIfc(project.geometry, ifc, diagnostics);
    }
    ObjOptions obj;
    if (geometryOptions.unit) obj.unit = *geometryOptions.unit;
    if (geometryOptions.yUp) obj.yUp = *geometryOptions.yUp;
    return readObj(project.geometry, obj, diagnostics);
  });

  // Rooms: overrides of imported rooms by name, or new rooms with a footprint.
  Scene& scene = project.scene;
  object.forEachObject("rooms", [&](const JsonObject& entry) {
    const std::string name = entry.string("name");
    std::int32_t index = scene.findRoom(name);
    if (index < 0) {
      if (!entry.has("polygon"))
        entry.fail("room \"" + name +
                   "\" is not in the model; give its \"polygon\", \"floor_z\" and \"height\" to "
                   "declare it");
      Room room;
      room.name = name;
      room.footprint = entry.polygon("polygon");
      if (room.footprint.size() > 1 &&
          (room.footprint.front() - room.footprint.back()).norm() < 1e-9)
        room.footprint.pop_back();
      if (!isSimple(room.footprint))
        entry.fail("room polygon does not close into a simple ring", "polygon");
      if (signedArea(room.footprint) < 0)
        std::reverse(room.footprint.begin(), room.footprint.end());
      room.floorZ = entry.number("floor_z");
      room.height = entry.numberIn("height", 0.1, 100);
      room.storey = entry.optionalString("storey").value_or("");
      room.type = "unspecified";
      scene.rooms.push_back(room);
      index = static_cast<std::int32_t>(scene.rooms.size() - 1);
    } else {
      for (const char* geometric : {"polygon", "floor_z", "height", "storey"})
        if (entry.has(geometric))
          entry.fail(std::string("room \"") + name + "\" comes from the model; \"" + geometric +
                         "\" cannot be overridden",
                     geometric);
    }
    applyRoomOverrides(entry, scene.rooms[static_cast<std::size_t>(index)], diagnostics);
    entry.finish(diagnostics);
  });
  assignFacesToRooms(scene);
  if (scene.rooms.empty()) {
    addDefaultRoom(scene, project.name);
    diagnostics.warn(file.string() + ": the model has no rooms; one room \"" + project.name +
                     "\" over its floor was made. Declare rooms in the project's \"rooms\" list "
                     "(name, polygon, floor_z, height)");
  }

  if (object.has("luminaires")) {
    const auto& value = object.raw("luminaires");
    if (value.is_string()) {
      const std::filesystem::path layout = object.path("luminaires", file.parent_path());
      scene.luminaires =
          object.loading("luminaires", [&] { return readLuminaireFile(layout, diagnostics); });
    } else {
      scene.luminaires = parseLuminaires(object, "luminaires", file.parent_path(), diagnostics);
    }
  }
  if (object.has("settings"))
    project.settings = readSettings(object.object("settings"), diagnostics);
  object.finish(diagnostics);
  return project;
}

}  // namespace

InputKind inputKind(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  if (endsWith(name, ".luxplan.json")) return InputKind::Project;
  if (endsWith(name, ".plan.json")) return InputKind::Plan;
  if (endsWith(name, ".obj")) return InputKind::Obj;
  if (endsWith(name, ".ifc")) return InputKind::Ifc;
  throw Error(file.string(),
              "unknown model format (expected .obj, .ifc, .plan.json or .luxplan.json)");
}

void addDefaultRoom(Scene& scene, const std::string& name) {
  Eigen::AlignedBox3d floor;
  for (std::size_t t = 0; t < scene.triangleCount(); ++t) {
    if (scene.faceRoles()[t] != SurfaceRole::Floor) continue;
    for (auto v : scene.triangles()[t]) floor.extend(scene.vertices()[v]);
  }
  const Eigen::AlignedBox3d all = scene.bounds();
  if (floor.isEmpty()) floor = all;
  Room room;
  room.name = name;
  room.type = "unspecified";
  room.floorZ = floor.min().z();
  room.height = all.max().z() - room.floorZ;
  room.footprint = {{floor.min().x(), floor.min().y()},
                    {floor.max().x(), floor.min().y()},
                    {floor.max().x(), floor.max().y()},
                    {floor.min().x(), floor.max().y()}};
  scene.rooms.push_back(room);
  const auto index = static_cast<std::int32_t>(scene.rooms.size() - 1);
  for (auto& r : scene.faceRooms())
    if (r < 0) r = index;
}

void checkModelSize(const Scene& scene, const std::filesystem::path& model) {
  const std::string file = model.string();
  const Eigen::AlignedBox3d box = scene.bounds();
  if (box.isEmpty()) return;
  const double farthest =
      std::max(box.min().cwiseAbs().maxCoeff(), box.max().cwiseAbs().maxCoeff());
  if (!std::isfinite(farthest) || farthest > limits::kCoordinateM)
    throw Error(file, fmt::format("the model reaches {:.4g} m from the origin (at most {:g} m): is "
                                  "its length unit right?",
                                  farthest, limits::kCoordinateM));
  const Vec3 size = box.sizes();
  if (size.maxCoeff() > limits::kModelExtentM)
    throw Error(file, fmt::format("the model is {:.0f} × {:.0f} × {:.0f} m (at most {:g} m along "
                                  "any axis): is its length "
                                  "unit right?",
                                  size.x(), size.y(), size.z(), limits::kModelExtentM));
  double area = 0;
  for (std::size_t t = 0; t < scene.triangleCount(); ++t) area += scene.faceArea(t);
  if (area > limits::kSurfaceAreaM2)
    throw Error(
        file,
        fmt::format(
            "the model's surfaces measure {:.3g} m² (at most {:g} m²): is its length unit right?",
            area, limits::kSurfaceAreaM2));
  if (scene.rooms.size() > limits::kRooms)
    throw Error(file, fmt::format("the model has {} rooms (at most {})", scene.rooms.size(),
                                  limits::kRooms));
  for (const Room& room : scene.rooms)
    if (!(std::abs(room.floorZ) <= limits::kCoordinateM && room.height >= 0 &&
          room.height <= limits::kModelExtentM))
      throw Error(
          file,
          fmt::format("room \"{}\": floor at {:.4g} m, {:.4g} m high: is the length unit right?",
                      room.name, room.floorZ, room.height));
  for (const Luminaire& l : scene.luminaires)
    if (!(l.position.cwiseAbs().maxCoeff() <= limits::kCoordinateM))
      throw Error(file, fmt::format("luminaire \"{}\" is more than {:g} m from the origin", l.id,
                                    limits::kCoordinateM));
}

namespace {

Project readModel(const std::filesystem::path& file, const LoadOptions& options,
                  Diagnostics& diagnostics) {
  switch (inputKind(file)) {
    case InputKind::Project:
      return readProjectFile(file, options, diagnostics);
    case InputKind::Plan: {
      Project project;
      project.file = project.geometry = file;
      project.name = file.stem().stem().string();
      project.scene = readPlan(file, diagnostics);
      return project;
    }
    case InputKind::Obj: {
      Project project;
      project.file = project.geometry = file;
      project.name = file.stem().string();
      ObjOptions obj;
      if (options.unit) obj.unit = *options.unit;
      if (options.yUp) obj.yUp = *options.yUp;
      project.scene = readObj(file, obj, diagnostics);
      addDefaultRoom(project.scene, project.name);
      diagnostics.warn(file.string() + ": OBJ files carry no rooms; one room \"" + project.name +
                       "\" over the floor faces was made. To declare rooms, write a project file "
                       "(*.luxplan.json) with \"geometry\": {\"file\": \"" +
                       file.filename().string() +
                       "\"} and a \"rooms\" list (see docs/project-format.md)");
      return project;
    }
    case InputKind::Ifc: {
      Project project;
      project.file = project.geometry = file;
      project.name = file.stem().string();
      IfcOptions ifc;
      ifc.openDoors = options.openDoors;
      project.scene = readIfc(file, ifc, diagnostics);
      if (project.scene.rooms.empty()) {
        addDefaultRoom(project.scene, project.name);
        diagnostics.warn(
            file.string() + ": one room \"" + project.name +
            "\" over the floor faces was made for the calculation, since the model has no rooms");
      }
      return project;
    }
  }
  throw Error(file.string(), "unknown model format");
}

}  // namespace

Project loadProject(const std::filesystem::path& file, const LoadOptions& options,
                    Diagnostics& diagnostics) {
  Project project = readModel(file, options, diagnostics);
  checkModelSize(project.scene, project.geometry);
  return project;
}

}  // namespace luxplan::io
