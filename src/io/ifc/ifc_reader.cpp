// SPDX-License-Identifier: MIT
// IFC semantics to a Scene: element classes to surface roles, openings cut from their hosts,
// storeys, and rooms from IfcSpace with their footprints.
#include "luxplan/io/ifc_reader.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <unordered_map>

#include "footprint.h"
#include "ifc_geometry.h"
#include "ifc_model.h"
#include "luxplan/compliance/requirements.h"
#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/photometry/photometry.h"
#include "step.h"
#include "wall_boundary.h"

namespace luxplan::io {
namespace {

using ifc::Mesh;
using ifc::Transform;
using step::Instance;

/// How the surfaces of an element class take part in the lighting calculation.
enum class Category { Wall, Slab, Roof, Covering, Furniture, Window, Door, Other, Space, Skip };

struct ElementClass {
  const char* type;  // upper case, as in the file
  const char* name;  // as the schema spells it
  Category category;
};

constexpr ElementClass kClasses[] = {
    {"IFCWALL", "IfcWall", Category::Wall},
    {"IFCWALLSTANDARDCASE", "IfcWallStandardCase", Category::Wall},
    {"IFCWALLELEMENTEDCASE", "IfcWallElementedCase", Category::Wall},
    {"IFCCOLUMN", "IfcColumn", Category::Wall},
    {"IFCCOLUMNSTANDARDCASE", "IfcColumnStandardCase", Category::Wall},
    {"IFCBEAM", "IfcBeam", Category::Wall},
    {"IFCBEAMSTANDARDCASE", "IfcBeamStandardCase", Category::Wall},
    {"IFCMEMBER", "IfcMember", Category::Wall},
    {"IFCMEMBERSTANDARDCASE", "IfcMemberStandardCase", Category::Wall},
    {"IFCPLATE", "IfcPlate", Category::Wall},
    {"IFCPLATESTANDARDCASE", "IfcPlateStandardCase", Category::Wall},
    {"IFCCURTAINWALL", "IfcCurtainWall", Category::Window},
    {"IFCSLAB", "IfcSlab", Category::Slab},
    {"IFCSLABSTANDARDCASE", "IfcSlabStandardCase", Category::Slab},
    {"IFCSLABELEMENTEDCASE", "IfcSlabElementedCase", Category::Slab},
    {"IFCROOF", "IfcRoof", Category::Roof},
    {"IFCCOVERING", "IfcCovering", Category::Covering},
    {"IFCFURNISHINGELEMENT", "IfcFurnishingElement", Category::Furniture},
    {"IFCFURNITURE", "IfcFurniture", Category::Furniture},
    {"IFCSYSTEMFURNITUREELEMENT", "IfcSystemFurnitureElement", Category::Furniture},
    {"IFCWINDOW", "IfcWindow", Category::Window},
    {"IFCWINDOWSTANDARDCASE", "IfcWindowStandardCase", Category::Window},
    {"IFCDOOR", "IfcDoor", Category::Door},
    {"IFCDOORSTANDARDCASE", "IfcDoorStandardCase", Category::Door},
    {"IFCSTAIR", "IfcStair", Category::Other},
    {"IFCSTAIRFLIGHT", "IfcStairFlight", Category::Other},
    {"IFCRAMP", "IfcRamp", Category::Other},
    {"IFCRAMPFLIGHT", "IfcRampFlight", Category::Other},
    {"IFCRAILING", "IfcRailing", Category::Other},
    {"IFCFOOTING", "IfcFooting", Category::Other},
    {"IFCBUILDINGELEMENTPROXY", "IfcBuildingElementProxy", Category::Other},
    {"IFCLIGHTFIXTURE", "IfcLightFixture", Category::Other},
    {"IFCFLOWTERMINAL", "IfcFlowTerminal", Category::Other},
    {"IFCSPACE", "IfcSpace", Category::Space},
    {"IFCOPENINGELEMENT", "IfcOpeningElement", Category::Skip},
    {"IFCOPENINGSTANDARDCASE", "IfcOpeningStandardCase", Category::Skip},
    {"IFCSITE", "IfcSite", Category::Skip},
    {"IFCBUILDING", "IfcBuilding", Category::Skip},
    {"IFCBUILDINGSTOREY", "IfcBuildingStorey", Category::Skip},
    {"IFCANNOTATION", "IfcAnnotation", Category::Skip},
    {"IFCVIRTUALELEMENT", "IfcVirtualElement", Category::Skip},
    {"IFCGRID", "IfcGrid", Category::Skip},
};

const ElementClass* classOf(const std::string& type) {
  for (const ElementClass& c : kClasses)
    if (type == c.type) return &c;
  return nullptr;
}

/// A face centroid is moved this far along its normal (m) before the room containing it is
/// looked up, so that a wall's face lands in the room it faces.
constexpr double kRoomNudge = 0.05;
/// Faces whose nudged centroid is this far (m) outside a room's floor-to-ceiling range still
/// belong to it.
constexpr double kRoomZTolerance = 0.05;
/// Points closer than this (m) to a room boundary's plane count as on it: a face is cut by
/// the plane only where it reaches further on both sides.
constexpr double kCutTolerance = 2e-6;

struct SpaceRoom {
  std::uint32_t id = 0;
  Room room;
  std::optional<double> declaredArea;
  std::string declaredAreaName;
  double footprintArea = 0;
  std::optional<double> wallCentreArea;  // m², the footprint grown to the walls' centre lines
  std::optional<double> ruleArea;        // m², by the rule of the stated quantity
  std::string ruleName;
};

// Quantities of an IfcElementQuantity that give a floor area, in order of preference: the
// gross floor area is what the space's own outline encloses.
constexpr const char* kAreaQuantities[] = {"GrossFloorArea", "NetFloorArea", "GSA BIM Area",
                                           "FloorArea", "Area"};

class IfcReader {
 public:
  IfcReader(const std::filesystem::path& path, const IfcOptions& options, Diagnostics& diagnostics)
      : m_path(path), m_name(path.string()), m_options(options), m_diagnostics(diagnostics) {}

  Scene read(IfcReport* report) {
    const auto start = std::chrono::steady_clock::now();
    m_file = step::File::read(m_path);
    m_units = ifc::readUnits(*m_file);
    m_scale = m_units.metresPerLength;
    m_placements = std::make_unique<ifc::Placements>(*m_file);
    m_geometry = std::make_unique<ifc::Geometry>(*m_file, *m_placements, m_units);

    readRelations();
    readStoreys();
    readSpaces();  // rooms first: element faces are split and assigned as they are added
    readProducts();
    measureRoomAreas();
    readLightFixtures();
    warnUnsupported();

    if (report) {
      report->schema = m_file->schemaName();
      report->lengthUnit = m_units.lengthName;
      report->metresPerUnit = m_scale;
      report->entityCount = m_file->size();
      report->elementCounts = m_counts;
      for (const auto& u : m_geometry->unsupported())
        report->unsupported.push_back("#" + std::to_string(u.id) + " " + u.type);
      for (const SpaceRoom& s : m_rooms) {
        report->declaredFloorArea.push_back(s.declaredArea);
        report->declaredFloorAreaName.push_back(s.declaredAreaName);
        report->footprintArea.push_back(s.footprintArea);
        report->wallCentreArea.push_back(s.wallCentreArea);
        report->ruleArea.push_back(s.ruleArea);
        report->ruleAreaName.push_back(s.ruleName);
      }
      report->loadSeconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return std::move(m_scene);
  }

 private:
  std::filesystem::path m_path;
  std::string m_name;
  IfcOptions m_options;
  Diagnostics& m_diagnostics;
  std::unique_ptr<step::File> m_file;
  ifc::Units m_units;
  double m_scale = 1.0;
  std::unique_ptr<ifc::Placements> m_placements;
  std::unique_ptr<ifc::Geometry> m_geometry;
  Scene m_scene;
  std::map<std::string, int> m_counts;
  std::vector<SpaceRoom> m_rooms;
  std::vector<Eigen::AlignedBox2d> m_roomBoxes;  // bounds of each room's footprint
  struct WallBody {
    Mesh mesh;                                      // world, file units, uncut
    std::optional<std::array<Vec2, 2>> centreLine;  // world point and direction, m
  };
  std::vector<WallBody> m_wallBodies;

  std::unordered_map<std::uint32_t, std::uint32_t>
      m_parent;  // spatial parent (aggregation, containment)
  std::unordered_map<std::uint32_t, std::uint32_t> m_whole;  // part -> whole (IfcRelAggregates)
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> m_openings;  // element -> openings
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>>
      m_quantities;                                              // object -> IfcElementQuantity
  std::unordered_map<std::uint32_t, std::string> m_storeyNames;  // storey id -> Scene name
  std::unordered_map<std::uint32_t, std::uint32_t>
      m_fixtureTypes;  // fixture id -> its IfcLightFixtureType
  std::unordered_map<std::uint32_t, std::uint32_t> m_materials;  // object -> its material

  void warn(const std::string& message) { m_diagnostics.warn(m_name + ": " + message); }

  static std::string describe(const Instance& product) {
    std::string text = "#" + std::to_string(product.id()) + " " + product.type();
    const std::string name = product.string(2);
    if (!name.empty()) text += " \"" + name + "\"";
    return text;
  }

  // ---- relations ----------------------------------------------------------------------------

  void readRelations() {
    const step::File& f = *m_file;
    for (auto id : f.ofType("IFCRELDEFINESBYTYPE")) {
      const Instance rel(f, id);
      rel.expectAtLeast(6);
      if (!rel.ref(5).is("IFCLIGHTFIXTURETYPE")) continue;
      for (const Instance& object : rel.refs(4)) m_fixtureTypes[object.id()] = rel.ref(5).id();
    }
    for (auto id : f.ofType("IFCRELAGGREGATES")) {
      const Instance rel(f, id);
      rel.expectAtLeast(6);
      const auto parent = rel.ref(4).id();
      for (const Instance& child : rel.refs(5)) {
        m_parent.emplace(child.id(), parent);
        m_whole.emplace(child.id(), parent);
      }
    }
    for (auto id : f.ofType("IFCRELCONTAINEDINSPATIALSTRUCTURE")) {
      const Instance rel(f, id);
      rel.expectAtLeast(6);
      const auto structure = rel.ref(5).id();
      for (const Instance& element : rel.refs(4)) m_parent.emplace(element.id(), structure);
    }
    for (auto id : f.ofType("IFCRELVOIDSELEMENT")) {
      const Instance rel(f, id);
      rel.expectAtLeast(6);
      m_openings[rel.ref(4).id()].push_back(rel.ref(5).id());
    }
    for (auto id : f.ofType("IFCRELASSOCIATESMATERIAL")) {
      const Instance rel(f, id);
      rel.expectAtLeast(6);
      if (rel.isUnset(5)) continue;
      const auto material = rel.ref(5).id();
      for (const Instance& object : rel.refs(4)) m_materials.emplace(object.id(), material);
    }
    for (auto id : f.ofType("IFCRELDEFINESBYPROPERTIES")) {
      const Instance rel(f, id);
      rel.expectAtLeast(6);
      const step::Value& definition = rel.at(5);
      std::vector<std::uint32_t> sets;
      if (definition.kind == step::Value::Kind::Reference) sets.push_back(definition.reference);
      for (const step::Value& v : definition.items)
        if (v.kind == step::Value::Kind::Reference) sets.push_back(v.reference);
      for (auto set : sets) {
        if (f.type(set) != "IFCELEMENTQUANTITY") continue;
        for (const Instance& object : rel.refs(4)) m_quantities[object.id()].push_back(set);
      }
    }
  }

  std::optional<std::uint32_t> storeyOf(std::uint32_t id) const {
    for (int depth = 0; depth < 16; ++depth) {
      const auto it = m_parent.find(id);
      if (it == m_parent.end()) return std::nullopt;
      id = it->second;
      if (m_file->type(id) == "IFCBUILDINGSTOREY") return id;
    }
    return std::nullopt;
  }

  // ---- storeys ------------------------------------------------------------------------------

  void readStoreys() {
    struct Found {
      std::uint32_t id;
      Storey storey;
    };
    std::vector<Found> found;
    std::set<std::string> names;
    for (auto id : m_file->ofType("IFCBUILDINGSTOREY")) {
      const Instance s(*m_file, id);
      s.expectAtLeast(10);
      Storey storey;
      storey.name = s.string(2);
      if (storey.name.empty()) storey.name = s.string(7);
      if (storey.name.empty() || names.count(storey.name)) storey.name += "#" + std::to_string(id);
      names.insert(storey.name);
      if (auto elevation = s.optionalNumber(9)) {
        storey.elevation = *elevation * m_scale;
      } else if (auto placement = s.optionalRef(5)) {
        storey.elevation = m_placements->world(*placement).translation().z() * m_scale;
      }
      found.push_back({id, storey});
    }
    std::stable_sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
      return a.storey.elevation < b.storey.elevation;
    });
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (i + 1 < found.size())
        found[i].storey.height = found[i + 1].storey.elevation - found[i].storey.elevation;
      m_storeyNames[found[i].id] = found[i].storey.name;
      m_scene.storeys.push_back(found[i].storey);
    }
  }

  // ---- products -------------------------------------------------------------------------------

  // World mesh (file units) of a product's body, one part per representation item; empty
  // when it has none.
  std::vector<Mesh> worldParts(const Instance& product) {
    std::vector<Mesh> parts;
    const auto shape = product.optionalRef(6);
    if (!shape || !shape->is("IFCPRODUCTDEFINITIONSHAPE")) return parts;
    const Transform placement =
        product.isUnset(5) ? Transform::Identity() : m_placements->world(product.ref(5));
    for (const Mesh& local : m_geometry->bodyParts(*shape)) {
      parts.emplace_back();
      parts.back().append(local, placement);
    }
    return parts;
  }

  static Mesh merged(const std::vector<Mesh>& parts) {
    Mesh mesh;
    for (const Mesh& part : parts) mesh.append(part);
    return mesh;
  }

  // Each opening's solids are subtracted from each solid of the element: an opening or a wall
  // is often several touching extrusions, which together are not one manifold solid.
  void cutOpenings(const Instance& element, std::vector<Mesh>& parts) {
    const auto it = m_openings.find(element.id());
    if (it == m_openings.end() || parts.empty()) return;
    for (auto openingId : it->second) {
      const Instance opening(*m_file, openingId);
      opening.expectAtLeast(7);
      // The opening's solids are united first where they touch (a door opening is often two
      // extrusions from the wall's mid-plane), so each host is cut once and no membrane is
      // left where the two met.
      std::vector<Mesh> cutters;
      for (Mesh& piece : worldParts(opening)) {
        bool merged = false;
        for (Mesh& cutter : cutters)
          if (cutter.bounds().intersects(piece.bounds()) &&
              ifc::unite(cutter, piece) == ifc::BooleanOutcome::Done) {
            merged = true;
            break;
          }
        if (!merged) cutters.push_back(std::move(piece));
      }
      ifc::BooleanOutcome worst = ifc::BooleanOutcome::Done;
      for (const Mesh& cutter : cutters)
        for (Mesh& part : parts) {
          const ifc::BooleanOutcome outcome = ifc::subtract(part, cutter);
          if (outcome != ifc::BooleanOutcome::Done) worst = outcome;
        }
      if (worst != ifc::BooleanOutcome::Done)
        warn(describe(element) + " (" + element.string(0) + "): opening #" +
             std::to_string(openingId) + " could not be cut (" +
             (worst == ifc::BooleanOutcome::NotClosed
                  ? "the element or the opening is not a closed, manifold solid"
                  : "the boolean difference failed") +
             "); the element is kept without it");
    }
  }

  void readProducts() {
    // Every product with a shape: the referrers of each IfcProductDefinitionShape whose
    // Representation attribute is that shape.
    std::vector<std::uint32_t> products;
    for (auto shapeId : m_file->ofType("IFCPRODUCTDEFINITIONSHAPE"))
      for (auto referrer : m_file->referrers(shapeId)) {
        const auto& args = m_file->arguments(referrer);
        if (args.size() >= 7 && args[6].kind == step::Value::Kind::Reference &&
            args[6].reference == shapeId)
          products.push_back(referrer);
      }
    std::sort(products.begin(), products.end());
    products.erase(std::unique(products.begin(), products.end()), products.end());
    // Counts by class include products without a shape of their own (a window made of members
    // and plates, a roof made of slabs).
    std::set<std::uint32_t> counted;
    for (const ElementClass& c : kClasses)
      for (auto id : m_file->ofType(c.type)) {
        ++m_counts[c.name];
        counted.insert(id);
      }
    for (auto id : products)
      if (!counted.count(id)) ++m_counts[m_file->type(id)];

    std::vector<std::string> empty;
    for (auto id : products) {
      const Instance product(*m_file, id);
      const Category category = categoryOf(product);
      if (category == Category::Skip || category == Category::Space) continue;
      if (category == Category::Door && m_options.openDoors) continue;
      // A light fixture's body is its light source: its photometry already holds what the
      // housing does to the light, and it must not shade it.
      if (product.is("IFCLIGHTFIXTURE") || m_fixtureTypes.count(id)) continue;
      product.expectAtLeast(7);
      std::vector<Mesh> parts = worldParts(product);
      // Walls as drawn, before their openings are cut: a room's area reaches into the wall
      // across a doorway too.
      if (category == Category::Wall && !parts.empty())
        m_wallBodies.push_back({merged(parts), layerCentreLine(product)});
      if (parts.empty() && m_geometry->hasBody(product.ref(6))) empty.push_back(describe(product));
      cutOpenings(product, parts);
      addElement(product, category, merged(parts));
    }
    if (!empty.empty()) {
      warn(fmt::format(
          "{} element(s) have a body representation that gave no surfaces (see the unsupported "
          "items) and are left out: {}",
          empty.size(), fmt::join(empty, ", ")));
    }
  }

  // An element's own class, or that of the window, door, roof or furniture it is a part of (the
  // glass plates and frame members of a window are glazing, a roof's slabs are roof).
  Category categoryOf(const Instance& product) const {
    const ElementClass* c = classOf(product.type());
    const Category own = c ? c->category : Category::Other;
    std::uint32_t id = product.id();
    for (int depth = 0; depth < 8; ++depth) {
      const auto it = m_whole.find(id);
      if (it == m_whole.end()) break;
      id = it->second;
      const ElementClass* whole = classOf(m_file->type(id));
      if (!whole) continue;
      switch (whole->category) {
        case Category::Window:
        case Category::Door:
        case Category::Roof:
        case Category::Furniture:
          return whole->category;
        default:
          break;
      }
    }
    return own;
  }

  SurfaceRole roleOf(Category category, const std::string& predefined, const Vec3& normal) const {
    auto byFacing = [&]() {
      if (normal.z() > 0.5) return SurfaceRole::Floor;
      if (normal.z() < -0.5) return SurfaceRole::Ceiling;
      return SurfaceRole::Wall;
    };
    switch (category) {
      case Category::Wall:
        return SurfaceRole::Wall;
      case Category::Slab:
        return predefined == "ROOF" ? SurfaceRole::Ceiling : byFacing();
      case Category::Roof:
        return SurfaceRole::Ceiling;
      case Category::Covering:
        if (predefined == "FLOORING") return SurfaceRole::Floor;
        if (predefined == "CEILING" || predefined == "ROOFING") return SurfaceRole::Ceiling;
        if (predefined == "CLADDING" || predefined == "SKIRTINGBOARD") return SurfaceRole::Wall;
        return byFacing();
      case Category::Furniture:
        return SurfaceRole::Furniture;
      case Category::Window:
        return SurfaceRole::Glazing;
      case Category::Door:
        return SurfaceRole::Door;
      default:
        return SurfaceRole::Other;
    }
  }

  std::uint32_t material(SurfaceRole role) {
    if (role == SurfaceRole::Glazing) return m_scene.materialIndex("glazing", 0.0);
    return m_scene.materialIndex(std::string("default_") + toString(role),
                                 defaultReflectance(role));
  }

  // Vertices of an element are snapped to a 1 µm grid and identified by their grid point, so
  // faces of one element share the vertices they meet at and near-duplicates (left by
  // corefinement or rounding in the file) become one.
  using GridPoint = std::array<long long, 3>;
  static constexpr double kGrid = 1e-6;  // m
  static GridPoint gridPoint(const Vec3& p) {
    return {std::llround(p.x() / kGrid), std::llround(p.y() / kGrid), std::llround(p.z() / kGrid)};
  }
  static Vec3 position(const GridPoint& g) {
    return Vec3(static_cast<double>(g[0]), static_cast<double>(g[1]), static_cast<double>(g[2])) *
           kGrid;
  }
  // A convex piece of an element's face, wholly in one room (or in none: -1).
  struct Piece {
    std::vector<GridPoint> corners;
    std::int32_t room;
    SurfaceRole role;
    std::uint32_t material;
  };
  struct ElementFaces {
    std::vector<Piece> pieces;
    std::set<GridPoint>
        cutPoints;  // corners made by the cuts, which may lie on other pieces' edges
  };
  struct CutPlane {
    Vec3 normal;
    double offset;
  };
  std::vector<CutPlane> m_planes;           // scratch of cutByRooms
  std::vector<std::vector<Vec3>> m_pieces;  // scratch of cutByRooms

  void addElement(const Instance& product, Category category, const Mesh& mesh) {
    if (mesh.empty()) return;
    std::string predefined;
    if ((category == Category::Slab || category == Category::Covering) && !product.isUnset(8) &&
        product.at(8).kind == step::Value::Kind::Enum)
      predefined = product.enumeration(8);
    const ElementClass* c = classOf(product.type());
    const std::uint32_t element =
        m_scene.addElement({product.string(0), c ? c->name : product.type()});
    ElementFaces out;
    for (const auto& t : mesh.triangles) {
      const std::array<GridPoint, 3> g{gridPoint(mesh.vertices[t[0]] * m_scale),
                                       gridPoint(mesh.vertices[t[1]] * m_scale),
                                       gridPoint(mesh.vertices[t[2]] * m_scale)};
      const Vec3 a = position(g[0]);
      const Vec3 n = (position(g[1]) - a).cross(position(g[2]) - a);
      if (n.norm() < 2e-8) continue;  // degenerate: below 0.01 mm² (corefinement slivers)
      const Vec3 normal = n.normalized();
      const SurfaceRole role = roleOf(category, predefined, normal);
      cutByRooms(g, normal, role, out);
    }
    emit(out, element);
  }

  // The room whose footprint and height range contain the point (m), or -1.
  std::int32_t roomAt(const Vec3& p) const {
    const Vec2 q(p.x(), p.y());
    for (std::size_t r = 0; r < m_scene.rooms.size(); ++r) {
      const Room& room = m_scene.rooms[r];
      if (p.z() < room.floorZ - kRoomZTolerance ||
          p.z() > room.floorZ + room.height + kRoomZTolerance)
        continue;
      if (!m_roomBoxes[r].contains(q) || !contains(room.footprint, q)) continue;
      return static_cast<std::int32_t>(r);
    }
    return -1;
  }

  // Cuts a triangle along the boundaries of the rooms it may span (the vertical planes of their
  // outline edges, the horizontal planes of their floors and ceilings) into convex pieces, and
  // gives each piece the room it faces (its centroid nudged along the normal). The pieces
  // follow the room outlines exactly, so a slab under several rooms is shared out among them
  // with straight borders, and a face inside one room stays whole.
  void cutByRooms(const std::array<GridPoint, 3>& g, const Vec3& normal, SurfaceRole role,
                  ElementFaces& out) {
    const Vec3 a = position(g[0]), b = position(g[1]), c = position(g[2]);
    Eigen::AlignedBox3d box;
    for (const Vec3& p : {a, b, c}) box.extend(p);
    // Rooms whose nudged test points could fall in: their box grown by the nudge.
    const double reach = kRoomNudge + kRoomZTolerance;
    const Eigen::AlignedBox2d flat(box.min().head<2>() - Vec2::Constant(reach),
                                   box.max().head<2>() + Vec2::Constant(reach));
    std::vector<CutPlane>& planes = m_planes;
    planes.clear();
    auto addPlane = [&](const Vec3& n, double offset) {
      if (std::abs(n.dot(normal)) > 0.999)
        return;  // parallel to the face: along it, or clear of it
      const double lo = std::min({n.dot(a), n.dot(b), n.dot(c)}) - offset;
      const double hi = std::max({n.dot(a), n.dot(b), n.dot(c)}) - offset;
      if (lo > -kCutTolerance || hi < kCutTolerance) return;  // the face is on one side
      for (const CutPlane& q : planes)
        if (std::abs(q.offset - offset) < kCutTolerance && q.normal.dot(n) > 1 - 1e-12) return;
      planes.push_back({n, offset});
    };
    for (std::size_t r = 0; r < m_scene.rooms.size(); ++r) {
      const Room& room = m_scene.rooms[r];
      if (box.max().z() < room.floorZ - reach || box.min().z() > room.floorZ + room.height + reach)
        continue;
      if (!m_roomBoxes[r].intersects(flat)) continue;
      const auto& outline = room.footprint;
      for (std::size_t k = 0; k < outline.size(); ++k) {
        const Vec2& p = outline[k];
        const Vec2& q = outline[(k + 1) % outline.size()];
        Eigen::AlignedBox2d edge(p.cwiseMin(q), p.cwiseMax(q));
        if (!edge.intersects(flat)) continue;
        const Vec2 d = q - p;
        if (d.norm() < kCutTolerance) continue;
        const Vec3 n = Vec3(-d.y(), d.x(), 0).normalized();
        addPlane(n, n.head<2>().dot(p));
      }
      addPlane(Vec3::UnitZ(), room.floorZ);
      addPlane(Vec3::UnitZ(), room.floorZ + room.height);
    }
    std::vector<std::vector<Vec3>>& pieces = m_pieces;
    pieces.assign(1, {a, b, c});
    std::vector<Vec3> front, back;
    for (const CutPlane& plane : planes) {
      const std::size_t count = pieces.size();
      for (std::size_t k = 0; k < count; ++k) {
        std::vector<Vec3>& piece = pieces[k];
        front.clear();
        back.clear();
        for (std::size_t v = 0; v < piece.size(); ++v) {
          const Vec3& p = piece[v];
          const Vec3& q = piece[(v + 1) % piece.size()];
          const double dp = plane.normal.dot(p) - plane.offset,
                       dq = plane.normal.dot(q) - plane.offset;
          if (dp >= -kCutTolerance) front.push_back(p);
          if (dp <= kCutTolerance) back.push_back(p);
          if ((dp > kCutTolerance && dq < -kCutTolerance) ||
              (dp < -kCutTolerance && dq > kCutTolerance)) {
            const Vec3 x = p + (dp / (dp - dq)) * (q - p);
            front.push_back(x);
            back.push_back(x);
          }
        }
        if (front.size() < 3 || back.size() < 3) continue;  // the plane only touches this piece
        piece = front;
        pieces.push_back(back);
      }
    }
    for (const std::vector<Vec3>& piece : pieces) {
      Vec3 centroid = Vec3::Zero();
      for (const Vec3& p : piece) centroid += p;
      centroid /= static_cast<double>(piece.size());
      Piece out_piece{{},
                      m_scene.rooms.empty() ? -1 : roomAt(centroid + kRoomNudge * normal),
                      role,
                      material(role)};
      for (const Vec3& p : piece) {
        const GridPoint q = gridPoint(p);
        if (!out_piece.corners.empty() && out_piece.corners.back() == q) continue;
        out_piece.corners.push_back(q);
        if (std::find(g.begin(), g.end(), q) == g.end()) out.cutPoints.insert(q);
      }
      while (out_piece.corners.size() > 1 && out_piece.corners.front() == out_piece.corners.back())
        out_piece.corners.pop_back();
      if (out_piece.corners.size() >= 3) out.pieces.push_back(std::move(out_piece));
    }
  }

  // Adds the element's pieces to the scene. A cut corner of one piece can lie on an edge of its
  // neighbour (cut by fewer planes); such points are put on that edge and the piece is fanned
  // from its centroid over them, so no vertex lies on another face's edge (T-junctions would
  // leave cracks in the surface the patch mesher sees).
  void emit(const ElementFaces& out, std::uint32_t element) {
    std::map<GridPoint, std::uint32_t> index;
    auto vertex = [&](const GridPoint& g) {
      auto [it, added] = index.emplace(g, 0);
      if (added) it->second = m_scene.addVertex(position(g));
      return it->second;
    };
    auto add = [&](const GridPoint& a, const GridPoint& b, const GridPoint& c, const Piece& piece) {
      if (a == b || b == c || c == a) return;
      const Vec3 pa = position(a);
      if ((position(b) - pa).cross(position(c) - pa).norm() < 2e-8) return;
      m_scene.addTriangle({vertex(a), vertex(b), vertex(c)}, piece.material, piece.role, piece.room,
                          element);
    };
    const std::vector<GridPoint> cutGrid(out.cutPoints.begin(), out.cutPoints.end());
    std::vector<Vec3> cuts;
    for (const GridPoint& g : cutGrid) cuts.push_back(position(g));
    std::vector<GridPoint> ring;
    std::vector<std::pair<double, GridPoint>> onEdge;
    for (const Piece& piece : out.pieces) {
      ring.clear();
      const std::size_t n = piece.corners.size();
      for (std::size_t k = 0; k < n; ++k) {
        const GridPoint& gp = piece.corners[k];
        const GridPoint& gq = piece.corners[(k + 1) % n];
        ring.push_back(gp);
        const Vec3 p = position(gp), q = position(gq);
        const Vec3 d = q - p;
        const double length2 = d.squaredNorm();
        onEdge.clear();
        for (std::size_t v = 0; v < cuts.size(); ++v) {
          const double t = (cuts[v] - p).dot(d) / length2;
          if (t <= 0 || t >= 1) continue;
          if ((p + t * d - cuts[v]).squaredNorm() > 4 * kGrid * kGrid) continue;
          const GridPoint& gv = cutGrid[v];
          if (gv != gp && gv != gq) onEdge.emplace_back(t, gv);
        }
        std::sort(onEdge.begin(), onEdge.end());
        for (const auto& [t, gv] : onEdge) ring.push_back(gv);
      }
      if (ring.size() == 3) {
        add(ring[0], ring[1], ring[2], piece);
        continue;
      }
      if (ring.size() == n) {  // a convex piece with no points on its edges: a fan from a corner
        for (std::size_t k = 1; k + 1 < n; ++k) add(ring[0], ring[k], ring[k + 1], piece);
        continue;
      }
      Vec3 centre = Vec3::Zero();
      for (const GridPoint& g : piece.corners) centre += position(g);
      const GridPoint middle = gridPoint(centre / static_cast<double>(n));
      for (std::size_t i = 0; i < ring.size(); ++i)
        add(middle, ring[i], ring[(i + 1) % ring.size()], piece);
    }
  }

  // The middle of a wall's material layers (IfcMaterialLayerSetUsage across its local y axis,
  // the axis running along local x) in world coordinates, m; nullopt when the file gives no
  // such layer set or the wall's axis is not horizontal.
  std::optional<std::array<Vec2, 2>> layerCentreLine(const Instance& wall) {
    const auto material = m_materials.find(wall.id());
    if (material == m_materials.end() || wall.isUnset(5)) return std::nullopt;
    const Instance usage(*m_file, material->second);
    if (!usage.is("IFCMATERIALLAYERSETUSAGE")) return std::nullopt;
    usage.expectAtLeast(4);
    if (usage.enumeration(1) != "AXIS2") return std::nullopt;
    double thickness = 0;
    for (const Instance& layer : usage.ref(0).refs(0)) thickness += layer.number(1);
    const double sense = usage.enumeration(2) == "NEGATIVE" ? -1.0 : 1.0;
    const double middle = usage.number(3) + sense * 0.5 * thickness;
    const Transform& placement = m_placements->world(wall.ref(5));
    const Vec3 point = placement * Vec3(0, middle, 0);
    const Vec3 along = placement.linear() * Vec3(1, 0, 0);
    if (along.head<2>().norm() < 1e-9 || std::abs(along.normalized().z()) > 1e-6)
      return std::nullopt;
    return std::array<Vec2, 2>{point.head<2>() * m_scale, along.head<2>().normalized()};
  }

  // ---- rooms ----------------------------------------------------------------------------------

  std::optional<double> declaredArea(std::uint32_t space, std::string& quantityName) const {
    const auto it = m_quantities.find(space);
    if (it == m_quantities.end()) return std::nullopt;
    std::map<std::string, double> areas;
    for (auto setId : it->second) {
      const Instance set(*m_file, setId);
      set.expectAtLeast(6);
      for (const Instance& q : set.refs(5)) {
        if (!q.is("IFCQUANTITYAREA")) continue;
        q.expectAtLeast(4);
        double factor = m_units.squareMetresPerArea;
        if (auto unit = q.optionalRef(2); unit && unit->is("IFCSIUNIT"))
          factor = std::pow(unit->enumeration(2) == "MILLI"   ? 1e-3
                            : unit->enumeration(2) == "CENTI" ? 1e-2
                                                              : 1.0,
                            2);
        areas.emplace(q.string(0), q.number(3) * factor);
      }
    }
    for (const char* name : kAreaQuantities)
      if (auto a = areas.find(name); a != areas.end() && a->second > 0) {
        quantityName = name;
        return a->second;
      }
    return std::nullopt;
  }

  void readSpaces() {
    const auto& spaces = m_file->ofType("IFCSPACE");
    if (spaces.empty()) {
      warn(
          "the model has no IfcSpace, so it defines no rooms; declare the rooms in a project file "
          "(*.luxplan.json with \"geometry\": {\"file\": \"" +
          m_path.filename().string() +
          "\"} and a \"rooms\" list of name, polygon, floor_z and height; see "
          "docs/project-format.md)");
      return;
    }
    std::set<std::string> names;
    std::vector<std::string> untyped;
    for (auto id : spaces) {
      const Instance space(*m_file, id);
      space.expect(11);  // IfcSpace has 11 attributes in IFC2X3 and IFC4
      SpaceRoom s;
      s.id = id;
      Room& room = s.room;
      room.guid = space.string(0);
      room.longName = space.string(7);
      room.name = space.string(2);
      if (room.name.empty()) room.name = room.longName;
      if (room.name.empty() || names.count(room.name)) room.name += "#" + std::to_string(id);
      names.insert(room.name);
      if (auto storey = storeyOf(id)) room.storey = m_storeyNames[*storey];

      const Mesh mesh = merged(worldParts(space));
      if (mesh.empty()) {
        warn(describe(space) + ": the space has no body geometry; it is left out of the rooms");
        continue;
      }
      const auto footprint = ifc::lowestOutline(mesh, m_scale);
      if (!footprint) {
        warn(describe(space) +
             ": no horizontal floor face found for its footprint; it is left out "
             "of the rooms");
        continue;
      }
      room.footprint = *footprint;
      const Eigen::AlignedBox3d box = mesh.bounds();
      room.floorZ = box.min().z() * m_scale;
      room.height = (box.max().z() - box.min().z()) * m_scale;
      s.footprintArea = signedArea(room.footprint);
      s.declaredArea = declaredArea(id, s.declaredAreaName);

      // A type key of the requirements table as ObjectType (as `luxplan convert` writes it),
      // else the type the names suggest.
      if (compliance::findRequirement(space.string(4))) room.type = space.string(4);
      for (const std::string& text : {room.longName, space.string(2), space.string(4)}) {
        if (!room.type.empty()) break;
        room.type = roomTypeFromName(text);
      }
      if (room.type.empty()) {
        room.type = "unspecified";
        untyped.push_back("\"" + room.name + (room.longName.empty() ? "" : " " + room.longName) +
                          "\" (#" + std::to_string(id) + ")");
      }
      m_rooms.push_back(s);
      m_scene.rooms.push_back(room);
      m_roomBoxes.emplace_back();
      for (const Vec2& p : room.footprint) m_roomBoxes.back().extend(p);
    }
    if (!untyped.empty()) {
      warn(fmt::format(
          "{} room(s) have a name that matches no room type of the requirements table and get the "
          "type \"unspecified\": {}; set \"type\" for them in a project file's \"rooms\"",
          untyped.size(), fmt::join(untyped, ", ")));
    }
  }

  // The height (m above the room's floor) at which the walls around a room are cut to find
  // them. Revit measures rooms at its levels' computation height, by default 0 above the level
  // in its help from 2014 on (4 ft in 2009); just above the floor finish the walls stand,
  // parapets included (duplex's roof room is bounded by parapets 0.61 m high).
  static double sectionHeight(const Room& room) { return std::min(0.1, 0.5 * room.height); }
  // Walls whose bounds come no closer to a room's footprint than this (m) are not looked at.
  static constexpr double kWallReach = 1.2;

  // The walls around each room, cut at its section height, and its footprint grown to their
  // centre lines; then the area by the rule of the quantity the file states.
  void measureRoomAreas() {
    std::vector<Eigen::AlignedBox3d> wallBoxes;
    for (const WallBody& wall : m_wallBodies) {
      const Eigen::AlignedBox3d box = wall.mesh.bounds();
      wallBoxes.emplace_back(box.min() * m_scale, box.max() * m_scale);
    }
    std::vector<std::string> notSimple;
    for (std::size_t r = 0; r < m_scene.rooms.size(); ++r) {
      const Room& room = m_scene.rooms[r];
      SpaceRoom& s = m_rooms[r];
      const double z = room.floorZ + sectionHeight(room);
      Eigen::AlignedBox2d reach = m_roomBoxes[r];
      reach.extend(reach.min() - Vec2(kWallReach, kWallReach));
      reach.extend(reach.max() + Vec2(kWallReach, kWallReach));
      std::vector<ifc::WallSection> sections;
      for (std::size_t w = 0; w < m_wallBodies.size(); ++w) {
        const Eigen::AlignedBox3d& box = wallBoxes[w];
        if (box.min().z() > z || box.max().z() < z ||
            !reach.intersects(Eigen::AlignedBox2d(box.min().head<2>(), box.max().head<2>())))
          continue;
        sections.push_back(ifc::horizontalSection(m_wallBodies[w].mesh, z, m_scale));
        sections.back().centreLine = m_wallBodies[w].centreLine;
      }
      std::vector<const ifc::WallSection*> walls;
      for (const ifc::WallSection& section : sections) walls.push_back(&section);
      auto inRoom = [&](const Vec2& p) {
        for (std::size_t o = 0; o < m_scene.rooms.size(); ++o) {
          const Room& other = m_scene.rooms[o];
          if (z < other.floorZ - kRoomZTolerance || z > other.floorZ + other.height) continue;
          if (m_roomBoxes[o].contains(p) && contains(other.footprint, p)) return true;
        }
        return false;
      };
      std::vector<double> offsets;
      for (const ifc::EdgeWall& e : ifc::edgeWalls(room.footprint, walls, inRoom))
        offsets.push_back(e.walled ? e.centre : 0.0);
      if (const auto grown = ifc::offsetEdges(room.footprint, offsets))
        s.wallCentreArea = signedArea(*grown);
      else
        notSimple.push_back(describe(Instance(*m_file, s.id)));

      if (!s.declaredArea) continue;
      if (s.declaredAreaName == "GSA BIM Area") {
        s.ruleArea = s.wallCentreArea;
        s.ruleName = "wall centre";
      } else {
        s.ruleArea = s.footprintArea;
        s.ruleName = "space outline";
      }
    }
    if (!notSimple.empty()) {
      warn(fmt::format(
          "{} room(s) have no area to the wall centre lines (their outline, grown to the walls' "
          "centres, crosses itself): {}",
          notSimple.size(), fmt::join(notSimple, ", ")));
    }
  }

  // ---- luminaires ------------------------------------------------------------------------------

  // The IfcLightSourceGoniometric of a fixture: in its own representations, else in its type's
  // representation maps (taken at the fixture's placement).
  std::optional<Instance> lightSourceOf(const Instance& fixture) const {
    auto inRepresentations =
        [](const std::vector<Instance>& representations) -> std::optional<Instance> {
      for (const Instance& rep : representations)
        for (const Instance& item : rep.refs(3))
          if (item.is("IFCLIGHTSOURCEGONIOMETRIC")) return item.expectAtLeast(10);
      return std::nullopt;
    };
    if (const auto shape = fixture.optionalRef(6); shape && shape->is("IFCPRODUCTDEFINITIONSHAPE"))
      if (auto found = inRepresentations(shape->refs(2))) return found;
    if (const auto type = m_fixtureTypes.find(fixture.id()); type != m_fixtureTypes.end()) {
      std::vector<Instance> mapped;
      for (const Instance& map : Instance(*m_file, type->second).refs(6))
        mapped.push_back(map.ref(1));
      return inRepresentations(mapped);
    }
    return std::nullopt;
  }

  // The photometry a light source names: its LightDistributionDataSource as a document
  // (IfcDocumentReference or another IfcExternalReference) whose Location is an IES or LDT file,
  // found next to the IFC; scaled to the source's LuminousFlux. nullopt (with `why`) otherwise.
  std::optional<photometry::Photometry> photometryOf(const Instance& light, double flux,
                                                     std::string& source, std::string& why) const {
    const auto data = light.optionalRef(9);
    if (!data) return why = "no light distribution", std::nullopt;
    if (data->is("IFCLIGHTINTENSITYDISTRIBUTION")) {
      source = "inline IfcLightIntensityDistribution (" + describe(*data) + ")";
      return inlineDistribution(*data, flux, light.string(0), why);
    }
    if (!data->is("IFCDOCUMENTREFERENCE") && !data->is("IFCLIBRARYREFERENCE") &&
        !data->is("IFCEXTERNALREFERENCE"))
      return why = "an " + data->type() + " light distribution", std::nullopt;
    std::string location = data->string(0);
    if (location.empty()) location = data->string(2);
    if (location.empty()) return why = "a document reference without a location", std::nullopt;
    std::filesystem::path file(location);
    if (file.is_relative()) file = m_path.parent_path() / file;
    try {
      photometry::Photometry p = photometry::readFile(file);
      source = file.string();
      if (flux > 0 && p.flux() > 0) p = p.scaled(flux / p.flux());
      return p;
    } catch (const Error& e) {
      why = e.what();
      return std::nullopt;
    }
  }

  // An IfcLightIntensityDistribution given in the file: TYPE_C planes (main plane angle C, the
  // secondary angles γ from the nadir) of IfcLuminousIntensityDistributionMeasure, scaled to the
  // source's flux. Planes over 0–90° or 0–180° are mirrored as their symmetry asks, one
  // plane is rotationally symmetric; without data up to γ 180° the rest is dark.
  std::optional<photometry::Photometry> inlineDistribution(const Instance& distribution,
                                                           double flux, const std::string& name,
                                                           std::string& why) const {
    distribution.expectAtLeast(2);
    if (distribution.enumeration(0) != "TYPE_C")
      return why = "a " + distribution.enumeration(0) +
                   " intensity distribution (luxplan reads TYPE_C)",
             std::nullopt;
    if (!(flux > 0))
      return why = "an intensity distribution in cd/lm but no luminous flux", std::nullopt;
    const double toDeg = m_units.radiansPerAngle * 180.0 / std::numbers::pi;
    std::map<double, std::vector<double>> planes;
    std::vector<double> gamma;
    for (const Instance& plane : distribution.refs(1)) {
      plane.expectAtLeast(3);
      std::vector<double> g = plane.numbers(1), values = plane.numbers(2);
      // In degrees; π rad is 180.00000000000003°, so the ends are snapped.
      for (double& a : g) {
        a *= toDeg;
        if (std::abs(a) < 1e-9) a = 0;
        if (std::abs(a - 180) < 1e-9) a = 180;
      }
      if (g.size() != values.size() || g.size() < 2 || g.front() != 0.0 ||
          !std::is_sorted(g.begin(), g.end()) ||
          std::adjacent_find(g.begin(), g.end()) != g.end() || g.back() > 180.0 + 1e-9)
        plane.fail(
            "secondary plane angles from 0° ascending to at most 180°, one intensity each, are "
            "expected");
      if (gamma.empty()) gamma = g;
      if (g != gamma)
        plane.fail("every plane of a distribution must have the same secondary plane angles");
      for (double& v : values) {
        if (!std::isfinite(v) || v < 0 || v > limits::kIntensityCd)
          plane.fail("an intensity is negative, not a number or more than any luminaire gives");
      }  // relative: the table is scaled to the source's flux below, so cd/lm and cd/klm read alike
      double c = plane.number(0) * toDeg;
      for (double end : {0.0, 90.0, 180.0, 360.0})
        if (std::abs(c - end) < 1e-9) c = end;
      if (!(c >= 0 && c <= 360)) plane.fail("the main plane angle must lie in 0–360°");
      planes[c] = std::move(values);
    }
    if (planes.empty()) return why = "an intensity distribution without planes", std::nullopt;
    if (gamma.back() < 180.0) {  // dark above the last angle measured
      const double last = gamma.back();
      gamma.push_back(last + std::min(1.0, (180.0 - last) / 2));
      if (gamma.back() < 180.0) gamma.push_back(180.0);
      for (auto& [c, values] : planes) values.resize(gamma.size(), 0.0);
    }
    photometry::Symmetry symmetry = photometry::Symmetry::None;
    const double widest = planes.rbegin()->first;
    std::map<double, std::vector<double>> full = planes;
    if (planes.size() == 1) {
      symmetry = photometry::Symmetry::Axial;
      full = {{0.0, planes.begin()->second}, {360.0, planes.begin()->second}};
    } else if (widest <= 90.0) {
      symmetry = photometry::Symmetry::Quadrant;
      for (const auto& [c, values] : planes)
        for (double m : {180.0 - c, 180.0 + c, 360.0 - c}) full.emplace(m, values);
    } else if (widest <= 180.0) {
      symmetry = photometry::Symmetry::C0C180;
      for (const auto& [c, values] : planes) full.emplace(360.0 - c, values);
    } else if (!full.count(360.0) && full.count(0.0)) {
      full.emplace(360.0, full.at(0.0));
    }
    if (!full.count(0.0) || !full.count(360.0))
      return why = "an intensity distribution without the C0 plane", std::nullopt;
    std::vector<double> c;
    std::vector<std::vector<double>> candela;
    for (auto& [angle, values] : full) {
      c.push_back(angle);
      candela.push_back(values);
    }
    photometry::Metadata metadata;
    metadata.name = name.empty() ? "IfcLightIntensityDistribution" : name;
    metadata.sourceFormat = "IFC IfcLightIntensityDistribution";
    metadata.declaredFluxLm = flux;
    photometry::Photometry p(std::move(c), std::move(gamma), std::move(candela), symmetry,
                             std::move(metadata));
    if (!(p.flux() > 0)) return why = "an intensity distribution that gives no light", std::nullopt;
    return p.scaled(flux / p.flux());
  }

  // IfcLightFixture (IFC4) and IfcFlowTerminal typed by an IfcLightFixtureType (IFC2X3). One with
  // an IfcLightSourceGoniometric is placed, aimed and given the photometry it names (as luxplan's
  // export writes them); others become isotropic point luminaires just below their body.
  void readLightFixtures() {
    std::vector<std::uint32_t> fixtures = m_file->ofType("IFCLIGHTFIXTURE");
    for (const auto& [object, type] : m_fixtureTypes)
      if (m_file->type(object) == "IFCFLOWTERMINAL") fixtures.push_back(object);
    std::sort(fixtures.begin(), fixtures.end());
    constexpr double kDefaultFlux = 1000;  // lm, when the file states none
    std::vector<std::string> guessed, unread;
    for (auto id : fixtures) {
      const Instance fixture(*m_file, id);
      fixture.expectAtLeast(8);
      Luminaire luminaire;
      luminaire.id = !fixture.string(7).empty()  ? fixture.string(7)
                     : fixture.string(0).empty() ? "#" + std::to_string(id)
                                                 : fixture.string(0);
      const std::optional<Instance> light = lightSourceOf(fixture);
      std::optional<double> flux;
      if (light)
        if (auto f = light->optionalNumber(7); f && *f > 0) {
          if (*f > limits::kFluxLm)
            light->fail(
                fmt::format("a luminous flux of {:g} lm is more than any luminaire gives ({:g} lm)",
                            *f, limits::kFluxLm));
          flux = f;
        }
      if (light && !fixture.isUnset(5)) {
        // The photometric centre and frame: the fixture's placement, then the source's position.
        ifc::Transform frame = m_placements->world(fixture.ref(5));
        if (auto position = light->optionalRef(4))
          frame = frame * m_placements->axisPlacement(*position);
        luminaire.position = frame.translation() * m_scale;
        const Mat3 axes = frame.linear();
        const Vec3 z = axes.col(2).normalized(), x = axes.col(0).normalized();
        luminaire.aim = -z;
        const Mat3 tilt =
            Eigen::Quaterniond::FromTwoVectors(Vec3(0, 0, -1), luminaire.aim).toRotationMatrix();
        const Vec3 spun = tilt.transpose() * x;
        luminaire.spinDeg = std::atan2(spun.y(), spun.x()) * 180.0 / std::numbers::pi;
      } else {
        const Mesh body = merged(worldParts(fixture));
        if (!body.empty()) {
          const Eigen::AlignedBox3d box = body.bounds();
          const Vec3 centre = box.center();
          luminaire.position =
              Vec3(centre.x(), centre.y(), box.min().z()) * m_scale - Vec3(0, 0, 0.01);
        } else if (!fixture.isUnset(5)) {
          luminaire.position = m_placements->world(fixture.ref(5)).translation() * m_scale;
        }
      }
      std::string source, why;
      std::optional<photometry::Photometry> measured;
      if (light) measured = photometryOf(*light, flux.value_or(0), source, why);
      if (measured) {
        luminaire.photometry = std::make_shared<const photometry::Photometry>(std::move(*measured));
        luminaire.photometrySource = source;
        luminaire.powerW = luminaire.photometry->metadata().inputPowerW;
      } else {
        if (light) unread.push_back(describe(fixture) + ": " + why);
        if (!flux) guessed.push_back(describe(fixture));
        luminaire.photometry = std::make_shared<const photometry::Photometry>(
            photometry::Photometry::isotropic(flux.value_or(kDefaultFlux)));
        luminaire.photometrySource = "isotropic";
      }
      m_scene.luminaires.push_back(std::move(luminaire));
    }
    if (!unread.empty())
      warn(
          fmt::format("{} light fixture(s) name no photometry file luxplan can read; they are "
                      "isotropic sources of their "
                      "stated flux: {}",
                      unread.size(), fmt::join(unread, "; ")));
    if (!guessed.empty()) {
      warn(fmt::format(
          "{} light fixture(s) state no luminous flux; they are isotropic 1000 lm sources below "
          "their bodies (give a luminaire file to replace them): {}",
          guessed.size(), fmt::join(guessed, ", ")));
    }
  }

  void warnUnsupported() {
    const auto& items = m_geometry->unsupported();
    if (!items.empty()) {
      std::map<std::string, int> byType;
      for (const auto& u : items) ++byType[u.type];
      std::string summary, list;
      for (const auto& [type, count] : byType)
        summary += (summary.empty() ? "" : ", ") + std::to_string(count) + " " + type;
      constexpr std::size_t kListed = 50;
      for (std::size_t i = 0; i < items.size() && i < kListed; ++i)
        list += (i ? ", " : "") + ("#" + std::to_string(items[i].id)) + " " + items[i].type + " (" +
                items[i].reason + ")";
      if (items.size() > kListed)
        list += ", and " + std::to_string(items.size() - kListed) + " more";
      warn(std::to_string(items.size()) +
           " representation item(s) are not supported and were left "
           "out (" +
           summary + "): " + list);
    }
    for (const auto& problem : m_geometry->booleanProblems()) warn(problem);
  }
};

}  // namespace

Scene readIfc(const std::filesystem::path& file, const IfcOptions& options,
              Diagnostics& diagnostics, IfcReport* report) {
  return IfcReader(file, options, diagnostics).read(report);
}

}  // namespace luxplan::io
