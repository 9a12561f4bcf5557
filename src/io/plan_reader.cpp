// SPDX-License-Identifier: MIT
#include "luxplan/io/plan_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/io/json_file.h"
#include "luxplan/io/obj_reader.h"
#include "plan_geometry.h"
#include "room_observers.h"

namespace luxplan::io {
namespace {

using plan::OpeningKind;
using plan::PlanOpening;
using plan::PlanRoom;
using plan::PlanStorey;

constexpr const char* kFormat = "luxplan-plan";
constexpr int kVersion = 1;
/// A last polygon point within this distance (m) of the first closes the ring and is dropped.
constexpr double kClosingTolerance = 1e-9;

// JSON pointer escaping (RFC 6901) of an object key.
std::string escapePointer(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string inQuotes(const std::string& text) { return "\"" + text + "\""; }

/// Lengths and choices that apply where the plan does not say otherwise, in m.
struct Defaults {
  double wallThickness = 0.12;
  double exteriorWallThickness = 0.30;
  double roomHeight = 2.6;
  double slabThickness = 0.25;
  double doorWidth = 0.9;
  double doorHeight = 2.1;
  bool doorClosed = false;
  double windowWidth = 1.2;
  double windowSill = 0.9;
  double windowHeight = 1.3;
  /// Material names per role from "defaults/materials"; empty: the built-in default.
  std::map<SurfaceRole, std::string> materials;
};

struct UnitName {
  const char* name;
  LengthUnit unit;
  double metres;
};
constexpr UnitName kUnits[] = {{"m", LengthUnit::Metre, 1.0},
                               {"cm", LengthUnit::Centimetre, 0.01},
                               {"mm", LengthUnit::Millimetre, 0.001},
                               {"ft", LengthUnit::Foot, 0.3048}};

const UnitName& unitNamed(const JsonObject& o, const std::string& key) {
  const std::string text = o.string(key);
  for (const UnitName& u : kUnits)
    if (text == u.name) return u;
  o.fail("unknown length unit " + inQuotes(text) + " (use \"m\", \"cm\", \"mm\" or \"ft\")", key);
}

class PlanReader {
 public:
  PlanReader(const std::filesystem::path& path, Diagnostics& diagnostics)
      : m_path(path), m_file(path.string()), m_diagnostics(diagnostics) {}

  Scene read() {
    const nlohmann::json json = readJsonFile(m_path);
    const JsonObject root(json, m_file, "");
    const std::string format = root.string("format");
    if (format != kFormat)
      root.fail("not a luxplan floor plan (format is " + inQuotes(format) + ", expected " +
                    inQuotes(kFormat) + ")",
                "format");
    const double version = root.number("version");
    if (version != kVersion)
      root.fail("unsupported version " + std::to_string(version) + " (this reader reads version " +
                    std::to_string(kVersion) + ")",
                "version");
    root.optionalString("name");
    root.optionalString("description");
    if (root.has("unit")) m_scale = unitNamed(root, "unit").metres;
    if (root.has("materials")) readMaterials(root);
    if (root.has("defaults")) readDefaults(root.object("defaults"));
    if (!root.has("storeys") || !root.raw("storeys").is_array() || root.raw("storeys").empty())
      root.fail("a plan needs at least one storey", "storeys");
    double nextElevation = 0;
    root.forEachObject("storeys",
                       [&](const JsonObject& o) { nextElevation = readStorey(o, nextElevation); });
    for (const auto& [name, pointer] : m_materialPointers)
      if (!m_usedMaterials.count(name))
        m_diagnostics.warn(m_file + ": " + pointer + ": material " + inQuotes(name) +
                           " is never used");
    root.finish(m_diagnostics);
    return std::move(m_scene);
  }

 private:
  std::filesystem::path m_path;
  std::string m_file;
  Diagnostics& m_diagnostics;
  Scene m_scene;
  double m_scale = 1.0;  // metres per plan unit
  Defaults m_defaults;
  std::map<std::string, double> m_materialReflectance;
  std::map<std::string, std::string> m_materialPointers;
  std::set<std::string> m_usedMaterials;
  std::map<std::string, std::string> m_roomPointers;    // every room of the plan, by name
  std::map<std::string, std::string> m_storeyPointers;  // by name
  std::size_t m_roomCount = 0;                          // over all storeys, against limits::kRooms
  std::map<std::string, Scene> m_objCache;              // OBJ furniture by file, unit, axes

  void warn(const std::string& pointer, const std::string& message) {
    m_diagnostics.warn(m_file + ": " + pointer + ": " + message);
  }

  // ---- numbers ----------------------------------------------------------------------------

  double length(const JsonObject& o, const std::string& key, double fallback) const {
    const auto value = o.optionalNumber(key);
    return value ? *value * m_scale : fallback;
  }
  double positiveLength(const JsonObject& o, const std::string& key, double fallback) const {
    const double x = length(o, key, fallback);
    if (!(x > 0)) o.fail("must be a positive length", key);
    return x;
  }
  double nonNegativeLength(const JsonObject& o, const std::string& key, double fallback) const {
    const double x = length(o, key, fallback);
    if (x < 0) o.fail("must not be negative", key);
    return x;
  }
  Vec2 point(const JsonObject& o, const std::string& key) const {
    const auto& v = o.raw(key);
    if (!v.is_array() || v.size() != 2) o.fail("expected a point [x, y]", key);
    Vec2 p;
    for (std::size_t i = 0; i < 2; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        o.fail("expected a finite number", key + "/" + std::to_string(i));
      p[static_cast<int>(i)] = v[i].get<double>() * m_scale;
    }
    return p;
  }
  static double rotation(const JsonObject& o) {
    return o.optionalNumber("rotation_deg").value_or(0.0);
  }

  // ---- materials --------------------------------------------------------------------------

  void readMaterials(const JsonObject& root) {
    const nlohmann::json& node = root.raw("materials");
    if (!node.is_object()) root.fail("expected an object of named materials", "materials");
    for (const auto& [name, value] : node.items()) {
      const std::string pointer = root.pointer("materials") + "/" + escapePointer(name);
      const JsonObject m(value, m_file, pointer);
      if (name.empty()) m.fail("a material needs a name");
      if (name == "glazing" || name.rfind("default_", 0) == 0)
        m.fail("the material name " + inQuotes(name) +
               " is reserved (glazing and the built-in default_* materials)");
      double reflectance = 0;
      if (m.has("reflectance") == m.has("rgb"))
        m.fail("give exactly one of \"reflectance\" and \"rgb\"");
      if (m.has("reflectance")) {
        reflectance = m.number("reflectance");
        if (reflectance < 0 || reflectance >= 1)
          m.fail("reflectance " + std::to_string(reflectance) + " is outside [0, 1)",
                 "reflectance");
      } else {
        const Vec3 rgb = m.vec3("rgb");
        if (rgb.minCoeff() < 0 || rgb.maxCoeff() > 1)
          m.fail("rgb components must lie in [0, 1]", "rgb");
        reflectance = 0.2126 * rgb.x() + 0.7152 * rgb.y() + 0.0722 * rgb.z();
        if (reflectance >= 1) m.fail("reflectance from rgb is 1; it must be below 1", "rgb");
      }
      m.finish(m_diagnostics);
      m_materialReflectance[name] = reflectance;
      m_materialPointers[name] = pointer;
    }
  }

  // The material named at o[key], or the default for `role` when the key is absent.
  std::uint32_t material(const JsonObject& o, const std::string& key, SurfaceRole role) {
    if (const auto name = o.optionalString(key)) return namedMaterial(o, key, *name);
    return defaultMaterial(role);
  }

  std::uint32_t namedMaterial(const JsonObject& o, const std::string& key,
                              const std::string& name) {
    const auto it = m_materialReflectance.find(name);
    if (it == m_materialReflectance.end())
      o.fail("unknown material " + inQuotes(name) + " (not defined in /materials)", key);
    m_usedMaterials.insert(name);
    return m_scene.materialIndex(name, it->second);
  }

  std::uint32_t defaultMaterial(SurfaceRole role) {
    if (const auto it = m_defaults.materials.find(role); it != m_defaults.materials.end()) {
      m_usedMaterials.insert(it->second);
      return m_scene.materialIndex(it->second, m_materialReflectance.at(it->second));
    }
    if (role == SurfaceRole::Glazing) return m_scene.materialIndex("glazing", 0.0);
    return m_scene.materialIndex(std::string("default_") + toString(role),
                                 defaultReflectance(role));
  }

  // ---- defaults ---------------------------------------------------------------------------

  void readDefaults(const JsonObject& o) {
    Defaults& d = m_defaults;
    d.wallThickness = positiveLength(o, "wall_thickness", d.wallThickness);
    d.exteriorWallThickness = positiveLength(o, "exterior_wall_thickness", d.exteriorWallThickness);
    d.roomHeight = positiveLength(o, "room_height", d.roomHeight);
    d.slabThickness = nonNegativeLength(o, "slab_thickness", d.slabThickness);
    if (o.has("door")) {
      const JsonObject door = o.object("door");
      d.doorWidth = positiveLength(door, "width", d.doorWidth);
      d.doorHeight = positiveLength(door, "height", d.doorHeight);
      d.doorClosed = leafClosed(door, d.doorClosed);
      door.finish(m_diagnostics);
    }
    if (o.has("window")) {
      const JsonObject window = o.object("window");
      d.windowWidth = positiveLength(window, "width", d.windowWidth);
      d.windowSill = nonNegativeLength(window, "sill", d.windowSill);
      d.windowHeight = positiveLength(window, "height", d.windowHeight);
      window.finish(m_diagnostics);
    }
    if (o.has("materials")) {
      const JsonObject m = o.object("materials");
      const std::pair<const char*, SurfaceRole> keys[] = {{"floor", SurfaceRole::Floor},
                                                          {"walls", SurfaceRole::Wall},
                                                          {"ceiling", SurfaceRole::Ceiling},
                                                          {"furniture", SurfaceRole::Furniture},
                                                          {"door", SurfaceRole::Door}};
      for (const auto& [key, role] : keys)
        if (const auto name = m.optionalString(key)) {
          if (!m_materialReflectance.count(*name))
            m.fail("unknown material " + inQuotes(*name) + " (not defined in /materials)", key);
          d.materials[role] = *name;
        }
      m.finish(m_diagnostics);
    }
    o.finish(m_diagnostics);
  }

  static bool leafClosed(const JsonObject& o, bool fallback) {
    const auto leaf = o.optionalString("leaf");
    if (!leaf) return fallback;
    if (*leaf != "open" && *leaf != "closed") o.fail("leaf must be \"open\" or \"closed\"", "leaf");
    return *leaf == "closed";
  }

  // ---- storeys and rooms ------------------------------------------------------------------

  // Returns the elevation where the next storey starts by default.
  double readStorey(const JsonObject& o, double defaultElevation) {
    PlanStorey storey;
    storey.name =
        o.optionalString("name").value_or("Storey " + std::to_string(m_scene.storeys.size()));
    if (storey.name.empty()) o.fail("a storey name must not be empty", "name");
    if (const auto [it, inserted] = m_storeyPointers.emplace(storey.name, o.pointer()); !inserted)
      o.fail("duplicate storey name " + inQuotes(storey.name) + " (also " + it->second + ")",
             "name");
    storey.elevation = length(o, "elevation", defaultElevation);

    std::map<std::string, std::size_t> roomIndex;
    // Counted before any room is read, so a plan of 10⁷ rooms is refused at once.
    if (o.has("rooms") && o.raw("rooms").is_array() &&
        (m_roomCount += o.raw("rooms").size()) > limits::kRooms)
      o.fail(fmt::format("the plan has more than {} rooms, more than any building luxplan models",
                         limits::kRooms),
             "rooms");
    o.forEachObject("rooms", [&](const JsonObject& r) {
      storey.rooms.push_back(readRoom(r, storey));
      roomIndex[storey.rooms.back().name] = storey.rooms.size() - 1;
    });
    if (storey.rooms.empty()) o.fail("a storey needs at least one room", "rooms");

    double tallest = 0;
    for (const PlanRoom& r : storey.rooms) tallest = std::max(tallest, r.height);
    const bool heightGiven = o.has("height");
    const double height = positiveLength(o, "height", tallest + m_defaults.slabThickness);
    if (heightGiven)
      for (const PlanRoom& r : storey.rooms)
        if (r.height > height + plan::kLengthEpsilon)
          warn(r.pointer,
               "room height exceeds the storey height (" + std::to_string(height) + " m)");

    o.forEachObject("openings", [&](const JsonObject& op) {
      storey.openings.push_back(readOpening(op, storey, roomIndex));
      storey.openings.back().index = storey.openings.size() - 1;
    });
    warnUnconnected(storey);

    m_scene.storeys.push_back({storey.name, storey.elevation, height});
    plan::GeometrySettings settings;
    settings.file = m_file;
    settings.wallThickness = m_defaults.wallThickness;
    settings.exteriorWallThickness = m_defaults.exteriorWallThickness;
    plan::buildStorey(storey, settings, m_scene);

    std::set<std::string> furnitureNames;
    std::size_t index = 0;
    o.forEachObject("furniture", [&](const JsonObject& f) {
      readFurniture(f, storey, roomIndex, furnitureNames, index++);
    });
    o.finish(m_diagnostics);
    return storey.elevation + height;
  }

  PlanRoom readRoom(const JsonObject& o, const PlanStorey& storey) {
    PlanRoom room;
    room.pointer = o.pointer();
    room.name = o.string("name");
    if (room.name.empty()) o.fail("a room name must not be empty", "name");
    if (const auto [it, inserted] = m_roomPointers.emplace(room.name, o.pointer()); !inserted)
      o.fail("duplicate room name " + inQuotes(room.name) + " (also " + it->second + ")", "name");
    Room sceneRoom;
    sceneRoom.name = room.name;
    sceneRoom.storey = storey.name;
    if (const auto type = o.optionalString("type")) {
      if (type->empty()) o.fail("a room type must not be empty", "type");
      sceneRoom.type = *type;
    } else {
      sceneRoom.type = "unspecified";
      warn(o.pointer(), "room " + inQuotes(room.name) +
                            " has no \"type\"; it is \"unspecified\" and gets no requirements");
    }

    readOutline(o, room);
    for (std::size_t i = 0; i < storey.rooms.size(); ++i)
      if (plan::interiorsOverlap(room.polygon, storey.rooms[i].polygon))
        o.fail("room " + inQuotes(room.name) + " overlaps room " + inQuotes(storey.rooms[i].name) +
                   " (" + storey.rooms[i].pointer + ")",
               "polygon");

    room.floorZ = storey.elevation;
    room.height = positiveLength(o, "height", m_defaults.roomHeight);
    if (o.has("materials")) {
      const JsonObject m = o.object("materials");
      room.materials = {material(m, "floor", SurfaceRole::Floor),
                        material(m, "walls", SurfaceRole::Wall),
                        material(m, "ceiling", SurfaceRole::Ceiling)};
      m.finish(m_diagnostics);
    } else {
      room.materials = {defaultMaterial(SurfaceRole::Floor), defaultMaterial(SurfaceRole::Wall),
                        defaultMaterial(SurfaceRole::Ceiling)};
    }

    RoomCalculation& c = sceneRoom.calculation;
    if (o.has("workplane_height")) {
      c.workPlaneHeight = nonNegativeLength(o, "workplane_height", 0);
      if (*c.workPlaneHeight >= room.height)
        o.fail("the work plane must lie below the ceiling", "workplane_height");
    }
    if (o.has("border")) c.borderZone = nonNegativeLength(o, "border", 0);
    if (o.has("grid_spacing")) c.gridSpacing = positiveLength(o, "grid_spacing", 0);
    if (o.has("target_Em")) {
      c.targetIlluminance = o.number("target_Em");
      if (!(*c.targetIlluminance > 0))
        o.fail("the target illuminance must be positive (lx)", "target_Em");
    }
    if (o.has("target_U0")) c.targetUniformity = o.numberIn("target_U0", 0, 1);
    if (o.has("target_E_wall")) c.targetWallIlluminance = o.numberIn("target_E_wall", 0, 1e5);
    if (o.has("target_E_ceiling"))
      c.targetCeilingIlluminance = o.numberIn("target_E_ceiling", 0, 1e5);
    if (o.has("target_Ra")) c.targetColourRendering = o.numberIn("target_Ra", 0, 100);
    if (o.has("target_UGR")) c.targetUgrLimit = o.numberIn("target_UGR", 0, 40);
    if (o.has("target_Ez")) c.targetCylindrical = o.numberIn("target_Ez", 0, 1e5);

    sceneRoom.footprint = room.polygon;
    sceneRoom.floorZ = room.floorZ;
    sceneRoom.height = room.height;
    detail::readObserverFields(o, sceneRoom, m_scale, m_diagnostics);
    room.sceneRoom = static_cast<std::int32_t>(m_scene.rooms.size());
    m_scene.rooms.push_back(std::move(sceneRoom));
    o.finish(m_diagnostics);
    return room;
  }

  // Reads, checks and orients the room polygon (counter-clockwise, closing point dropped).
  void readOutline(const JsonObject& o, PlanRoom& room) const {
    Polygon2 points = o.polygon("polygon");
    for (Vec2& p : points) p *= m_scale;
    if (points.size() >= 2 && (points.back() - points.front()).norm() <= kClosingTolerance)
      points.pop_back();
    if (points.size() < 3)
      o.fail("a room polygon needs at least 3 distinct points, it has " +
                 std::to_string(points.size()),
             "polygon");
    for (std::size_t i = 0; i < points.size(); ++i)
      if ((points[(i + 1) % points.size()] - points[i]).norm() < 1e-9)
        o.fail("point " + std::to_string((i + 1) % points.size()) + " repeats point " +
                   std::to_string(i) + "; the polygon does not close into a simple ring",
               "polygon");
    if (!isSimple(points)) {
      bool collinear = true;
      for (const Vec2& p : points) {
        const Vec2 a = points[1] - points[0], b = p - points[0];
        collinear = collinear && std::abs(a.x() * b.y() - a.y() * b.x()) <
                                     1e-12 * (1 + a.squaredNorm() + b.squaredNorm());
      }
      o.fail(collinear
                 ? "the polygon has zero area (its points are collinear); it does not close into a "
                   "simple ring"
                 : "the polygon is not a simple ring: its edges cross or touch (self-intersecting)",
             "polygon");
    }
    const std::size_t n = points.size();
    room.inputEdge.resize(n);
    if (signedArea(points) < 0) {
      std::reverse(points.begin(), points.end());
      // Counter-clockwise edge k runs along input edge n-2-k backwards (mod n).
      for (std::size_t k = 0; k < n; ++k) room.inputEdge[k] = (2 * n - 2 - k) % n;
    } else {
      for (std::size_t k = 0; k < n; ++k) room.inputEdge[k] = k;
    }
    room.polygon = std::move(points);
  }

  // ---- openings ---------------------------------------------------------------------------

  std::size_t roomNamed(const JsonObject& o, const std::string& key, const std::string& name,
                        const PlanStorey& storey,
                        const std::map<std::string, std::size_t>& rooms) const {
    const auto it = rooms.find(name);
    if (it == rooms.end())
      o.fail("unknown room " + inQuotes(name) + " (no room of that name in storey " +
                 inQuotes(storey.name) + ")",
             key);
    return it->second;
  }

  PlanOpening readOpening(const JsonObject& o, const PlanStorey& storey,
                          const std::map<std::string, std::size_t>& rooms) {
    PlanOpening op;
    op.pointer = o.pointer();
    const std::string type = o.string("type");
    if (type == "door")
      op.kind = OpeningKind::Door;
    else if (type == "doorway")
      op.kind = OpeningKind::Doorway;
    else if (type == "window")
      op.kind = OpeningKind::Window;
    else
      o.fail(
          "unknown opening type " + inQuotes(type) + " (use \"door\", \"doorway\" or \"window\")",
          "type");
    const bool window = op.kind == OpeningKind::Window;

    if (!window && o.has("rooms")) {
      if (o.has("room")) o.fail("give either \"room\" or \"rooms\", not both", "room");
      const auto& names = o.raw("rooms");
      if (!names.is_array() || names.size() != 2 || !names[0].is_string() || !names[1].is_string())
        o.fail("expected the names of the two rooms the opening connects", "rooms");
      for (std::size_t i = 0; i < 2; ++i)
        op.rooms.push_back(
            roomNamed(o, "rooms/" + std::to_string(i), names[i].get<std::string>(), storey, rooms));
      if (op.rooms[0] == op.rooms[1]) o.fail("a door connects two different rooms", "rooms");
    } else {
      op.rooms.push_back(roomNamed(o, "room", o.string("room"), storey, rooms));
    }
    op.at = point(o, "at");
    op.width = positiveLength(o, "width", window ? m_defaults.windowWidth : m_defaults.doorWidth);
    op.height =
        positiveLength(o, "height", window ? m_defaults.windowHeight : m_defaults.doorHeight);
    if (window) {
      op.sill = nonNegativeLength(o, "sill", m_defaults.windowSill);
      op.leafMaterial = defaultMaterial(SurfaceRole::Glazing);
    }
    if (op.kind == OpeningKind::Door) {
      op.closedLeaf = leafClosed(o, m_defaults.doorClosed);
      op.leafMaterial = material(o, "material", SurfaceRole::Door);
    }
    if (op.rooms.size() == 2) {
      if (o.has("wall_thickness")) op.thickness = positiveLength(o, "wall_thickness", 0);
    } else if (o.has("depth")) {
      op.thickness = positiveLength(o, "depth", 0);
    }
    o.finish(m_diagnostics);
    return op;
  }

  void warnUnconnected(const PlanStorey& storey) {
    if (storey.rooms.size() < 2) return;
    std::vector<bool> connected(storey.rooms.size(), false);
    for (const PlanOpening& op : storey.openings)
      if (op.rooms.size() == 2) connected[op.rooms[0]] = connected[op.rooms[1]] = true;
    for (std::size_t i = 0; i < storey.rooms.size(); ++i)
      if (!connected[i])
        warn(storey.rooms[i].pointer,
             "room " + inQuotes(storey.rooms[i].name) + " has no door or doorway to another room");
  }

  // ---- furniture --------------------------------------------------------------------------

  std::size_t furnitureRoom(const JsonObject& o, const Vec2& where, const PlanStorey& storey,
                            const std::map<std::string, std::size_t>& rooms) const {
    if (const auto name = o.optionalString("room"))
      return roomNamed(o, "room", *name, storey, rooms);
    for (std::size_t i = 0; i < storey.rooms.size(); ++i)
      if (contains(storey.rooms[i].polygon, where)) return i;
    o.fail("the furniture stands in no room of storey " + inQuotes(storey.name) +
           "; give \"room\"");
  }

  void readFurniture(const JsonObject& o, const PlanStorey& storey,
                     const std::map<std::string, std::size_t>& rooms, std::set<std::string>& names,
                     std::size_t index) {
    const std::string type = o.string("type");
    if (type != "box" && type != "obj")
      o.fail("unknown furniture type " + inQuotes(type) + " (use \"box\" or \"obj\")", "type");
    const auto name = o.optionalString("name");
    if (name && !names.insert(*name).second)
      o.fail("duplicate furniture name " + inQuotes(*name) + " in storey " + inQuotes(storey.name),
             "name");
    const std::string id = storey.name + "/furniture/" + (name ? *name : std::to_string(index));
    const std::uint32_t element = m_scene.addElement({id, "plan-furniture"});
    const double angle = rotation(o);
    if (type == "box") {
      const Vec2 center = point(o, "center");
      const Vec3 size = o.vec3("size") * m_scale;
      if (size.minCoeff() <= 0) o.fail("box sizes must be positive lengths", "size");
      const double elevation = nonNegativeLength(o, "elevation", 0);
      const std::size_t r = furnitureRoom(o, center, storey, rooms);
      const PlanRoom& room = storey.rooms[r];
      const std::uint32_t mat = material(o, "material", SurfaceRole::Furniture);
      for (const Vec2& corner : plan::boxFootprint(center, size, angle))
        if (!contains(room.polygon, corner) && distanceToBoundary(room.polygon, corner) > 1e-6) {
          warn(o.pointer(), "the box reaches outside room " + inQuotes(room.name));
          break;
        }
      if (elevation + size.z() > room.height + plan::kLengthEpsilon)
        warn(o.pointer(), "the box reaches above the ceiling of room " + inQuotes(room.name));
      plan::addBox(m_scene, center, size, angle, room.floorZ + elevation, mat, room.sceneRoom,
                   element);
    } else {
      readObjFurniture(o, storey, rooms, angle, element);
    }
    o.finish(m_diagnostics);
  }

  void readObjFurniture(const JsonObject& o, const PlanStorey& storey,
                        const std::map<std::string, std::size_t>& rooms, double angle,
                        std::uint32_t element) {
    const std::filesystem::path file = o.path("file", m_path.parent_path());
    ObjOptions options;
    const UnitName& unit = o.has("unit") ? unitNamed(o, "unit") : kUnits[0];
    options.unit = unit.unit;
    options.yUp = o.optionalBool("y_up").value_or(false);
    const Vec3 position = o.vec3("position") * m_scale;
    const std::size_t r = furnitureRoom(o, position.head<2>(), storey, rooms);
    const PlanRoom& room = storey.rooms[r];
    std::optional<std::uint32_t> override;
    if (o.has("material")) override = material(o, "material", SurfaceRole::Furniture);

    // A model placed several times is read once per unit and axis convention.
    const std::string key = file.string() + "|" + unit.name + (options.yUp ? "|y-up" : "|z-up");
    auto it = m_objCache.find(key);
    if (it == m_objCache.end())
      it = m_objCache
               .emplace(key,
                        o.loading("file", [&] { return readObj(file, options, m_diagnostics); }))
               .first;
    const Scene* obj = &it->second;
    std::vector<std::uint32_t> materialMap;
    for (const Material& m : obj->materials()) {
      if (override) {
        materialMap.push_back(*override);
        continue;
      }
      const std::uint32_t index = m_scene.materialIndex(m.name, m.reflectance);
      if (m_scene.materials()[index].reflectance != m.reflectance)
        warn(o.pointer(), "OBJ material " + inQuotes(m.name) +
                              " has the name of a plan material; the plan's is used");
      materialMap.push_back(index);
    }
    const Eigen::AngleAxisd rotationZ(angle * std::numbers::pi / 180.0, Vec3::UnitZ());
    const Vec3 offset = position + Vec3(0, 0, room.floorZ);
    const auto first = static_cast<std::uint32_t>(m_scene.vertices().size());
    for (const Vec3& v : obj->vertices()) m_scene.addVertex(rotationZ * v + offset);
    for (std::size_t t = 0; t < obj->triangleCount(); ++t) {
      auto tri = obj->triangles()[t];
      for (auto& v : tri) v += first;
      m_scene.addTriangle(tri, materialMap[obj->faceMaterials()[t]], SurfaceRole::Furniture,
                          room.sceneRoom, element);
    }
    if (obj->triangleCount() == 0) warn(o.pointer(), "the OBJ file has no faces");
  }
};

}  // namespace

Scene readPlan(const std::filesystem::path& file, Diagnostics& diagnostics) {
  return PlanReader(file, diagnostics).read();
}

}  // namespace luxplan::io
