// SPDX-License-Identifier: MIT
// IFC semantics to a Scene: element classes to surface roles, openings cut from their hosts,
// storeys, and rooms from IfcSpace with their footprints.
#include "luxplan/io/ifc_reader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "footprint.h"
#include "ifc_geometry.h"
#include "ifc_model.h"
#include "luxplan/core/error.h"
#include "step.h"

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
/// Triangles that span rooms are split until their longest edge is below this (m).
constexpr double kRoomSplitEdge = 0.3;

struct SpaceRoom {
  std::uint32_t id = 0;
  Room room;
  std::optional<double> declaredArea;
  std::string declaredAreaName;
  double footprintArea = 0;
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

  std::unordered_map<std::uint32_t, std::uint32_t>
      m_parent;  // spatial parent (aggregation, containment)
  std::unordered_map<std::uint32_t, std::uint32_t> m_whole;  // part -> whole (IfcRelAggregates)
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> m_openings;  // element -> openings
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>>
      m_quantities;                                              // object -> IfcElementQuantity
  std::unordered_map<std::uint32_t, std::string> m_storeyNames;  // storey id -> Scene name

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
      product.expectAtLeast(7);
      std::vector<Mesh> parts = worldParts(product);
      if (parts.empty() && m_geometry->hasBody(product.ref(6))) empty.push_back(describe(product));
      cutOpenings(product, parts);
      addElement(product, category, merged(parts));
    }
    if (!empty.empty()) {
      std::string list;
      for (const auto& e : empty) list += (list.empty() ? "" : ", ") + e;
      warn(std::to_string(empty.size()) +
           " element(s) have a body representation that gave no "
           "surfaces (see the unsupported items) and are left out: " +
           list);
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
  struct Face {
    std::array<GridPoint, 3> corners;
    std::int32_t room;
    SurfaceRole role;
    std::uint32_t material;
  };
  struct ElementFaces {
    std::vector<Face> faces;
    std::map<std::pair<GridPoint, GridPoint>, GridPoint> midpoints;  // of split edges
  };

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
      split(g, normal, Face{g, -1, role, material(role)}, out);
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

  // Adds a triangle in the room its points face (each nudged along the normal into the room it
  // faces); a triangle whose corners, edge midpoints and centroid do not all face one room is
  // split in four, down to kRoomSplitEdge, so a slab under several rooms is shared out among
  // them instead of going whole to one.
  void split(const std::array<GridPoint, 3>& g, const Vec3& normal, Face face, ElementFaces& out) {
    const Vec3 a = position(g[0]), b = position(g[1]), c = position(g[2]);
    const Vec3 centroid = (a + b + c) / 3;
    const Vec3 nudge = kRoomNudge * normal;
    face.corners = g;
    face.room = m_scene.rooms.empty() ? -1 : roomAt(centroid + nudge);
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    bool uniform = true;
    if (!m_scene.rooms.empty() && longest > kRoomSplitEdge) {
      // Samples pulled 1 % towards the centroid, so that corners on a room's outline count.
      for (const Vec3& p : {a, b, c, Vec3((a + b) / 2), Vec3((b + c) / 2), Vec3((c + a) / 2)})
        if (roomAt(p + 0.01 * (centroid - p) + nudge) != face.room) {
          uniform = false;
          break;
        }
    }
    if (uniform) {
      out.faces.push_back(face);
      return;
    }
    auto midpoint = [&](const GridPoint& p, const GridPoint& q) {
      const auto key = std::minmax(p, q);
      if (auto it = out.midpoints.find(key); it != out.midpoints.end()) return it->second;
      const GridPoint m = gridPoint((position(p) + position(q)) / 2);
      out.midpoints.emplace(key, m);
      return m;
    };
    const GridPoint ab = midpoint(g[0], g[1]), bc = midpoint(g[1], g[2]), ca = midpoint(g[2], g[0]);
    split({g[0], ab, ca}, normal, face, out);
    split({ab, g[1], bc}, normal, face, out);
    split({ca, bc, g[2]}, normal, face, out);
    split({ab, bc, ca}, normal, face, out);
  }

  // The midpoints inserted along the edge p -> q, in order from p.
  static void pointsOnEdge(const ElementFaces& out, const GridPoint& p, const GridPoint& q,
                           std::vector<GridPoint>& points) {
    const auto it = out.midpoints.find(std::minmax(p, q));
    if (it == out.midpoints.end()) return;
    pointsOnEdge(out, p, it->second, points);
    points.push_back(it->second);
    pointsOnEdge(out, it->second, q, points);
  }

  // Adds the element's faces to the scene. A face next to a split one has the split's midpoints
  // on its edges; it is fanned from its centroid over them, so no vertex lies on another face's
  // edge (T-junctions would leave cracks in the surface the patch mesher sees).
  void emit(const ElementFaces& out, std::uint32_t element) {
    std::map<GridPoint, std::uint32_t> index;
    auto vertex = [&](const GridPoint& g) {
      auto [it, added] = index.emplace(g, 0);
      if (added) it->second = m_scene.addVertex(position(g));
      return it->second;
    };
    auto add = [&](const GridPoint& a, const GridPoint& b, const GridPoint& c, const Face& face) {
      if (a == b || b == c || c == a) return;
      const Vec3 pa = position(a);
      if ((position(b) - pa).cross(position(c) - pa).norm() < 2e-8) return;
      m_scene.addTriangle({vertex(a), vertex(b), vertex(c)}, face.material, face.role, face.room,
                          element);
    };
    std::vector<GridPoint> ring;
    for (const Face& face : out.faces) {
      ring.clear();
      for (int k = 0; k < 3; ++k) {
        ring.push_back(face.corners[static_cast<std::size_t>(k)]);
        pointsOnEdge(out, face.corners[static_cast<std::size_t>(k)],
                     face.corners[static_cast<std::size_t>((k + 1) % 3)], ring);
      }
      if (ring.size() == 3) {
        add(ring[0], ring[1], ring[2], face);
        continue;
      }
      const GridPoint centre = gridPoint(
          (position(face.corners[0]) + position(face.corners[1]) + position(face.corners[2])) / 3);
      for (std::size_t i = 0; i < ring.size(); ++i)
        add(centre, ring[i], ring[(i + 1) % ring.size()], face);
    }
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

      for (const std::string& text : {room.longName, space.string(2), space.string(4)}) {
        room.type = roomTypeFromName(text);
        if (!room.type.empty()) break;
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
      std::string list;
      for (const auto& u : untyped) list += (list.empty() ? "" : ", ") + u;
      warn(std::to_string(untyped.size()) +
           " room(s) have a name that matches no room type of the "
           "requirements table and get the type \"unspecified\": " +
           list + "; set \"type\" for them in a project file's \"rooms\"");
    }
  }

  // ---- luminaires ------------------------------------------------------------------------------

  // LuminousFlux of an IfcLightSourceGoniometric in the fixture's representations, lm.
  std::optional<double> declaredFlux(const Instance& fixture) const {
    const auto shape = fixture.optionalRef(6);
    if (!shape || !shape->is("IFCPRODUCTDEFINITIONSHAPE")) return std::nullopt;
    for (const Instance& rep : shape->refs(2))
      for (const Instance& item : rep.refs(3))
        if (item.is("IFCLIGHTSOURCEGONIOMETRIC")) {
          item.expectAtLeast(8);
          if (auto flux = item.optionalNumber(7); flux && *flux > 0) return flux;
        }
    return std::nullopt;
  }

  // IfcLightFixture (IFC4) and IfcFlowTerminal typed by an IfcLightFixtureType (IFC2X3) become
  // isotropic point luminaires just below their body (or at their placement).
  void readLightFixtures() {
    std::vector<std::uint32_t> fixtures = m_file->ofType("IFCLIGHTFIXTURE");
    for (auto id : m_file->ofType("IFCRELDEFINESBYTYPE")) {
      const Instance rel(*m_file, id);
      rel.expectAtLeast(6);
      if (!rel.ref(5).is("IFCLIGHTFIXTURETYPE")) continue;
      for (const Instance& object : rel.refs(4))
        if (object.is("IFCFLOWTERMINAL")) fixtures.push_back(object.id());
    }
    constexpr double kDefaultFlux = 1000;  // lm, when the file states none
    std::vector<std::string> guessed;
    for (auto id : fixtures) {
      const Instance fixture(*m_file, id);
      fixture.expectAtLeast(7);
      Luminaire luminaire;
      luminaire.id = fixture.string(0).empty() ? "#" + std::to_string(id) : fixture.string(0);
      const Mesh body = merged(worldParts(fixture));
      if (!body.empty()) {
        const Eigen::AlignedBox3d box = body.bounds();
        const Vec3 centre = box.center();
        luminaire.position =
            Vec3(centre.x(), centre.y(), box.min().z()) * m_scale - Vec3(0, 0, 0.01);
      } else if (!fixture.isUnset(5)) {
        luminaire.position = m_placements->world(fixture.ref(5)).translation() * m_scale;
      }
      const auto flux = declaredFlux(fixture);
      if (!flux) guessed.push_back(describe(fixture));
      luminaire.photometry = std::make_shared<const photometry::Photometry>(
          photometry::Photometry::isotropic(flux.value_or(kDefaultFlux)));
      luminaire.photometrySource = "isotropic";
      m_scene.luminaires.push_back(std::move(luminaire));
    }
    if (!guessed.empty()) {
      std::string list;
      for (const auto& g : guessed) list += (list.empty() ? "" : ", ") + g;
      warn(
          std::to_string(guessed.size()) +
          " light fixture(s) state no luminous flux; they are "
          "isotropic 1000 lm sources below their bodies (give a luminaire file to replace them): " +
          list);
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
