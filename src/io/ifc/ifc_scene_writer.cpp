// SPDX-License-Identifier: MIT
// A Scene (a floor plan, an OBJ) as an IFC4 file: project, site, building, storeys, rooms as
// IfcSpace (footprint extruded to the room's height), and each source element of the scene as the
// IFC class of its surfaces' role with its triangles (docs/ifc-export.md).
#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "luxplan/core/error.h"
#include "luxplan/core/version.h"
#include "luxplan/io/ifc_writer.h"
#include "step_writer.h"

namespace luxplan::io {
namespace {

using namespace step::writing;

// The IFC4 class of an element whose faces have mostly `role`, with its attributes after the
// eighth (Tag): PredefinedType and the rest.
struct ElementClass {
  const char* type;
  const char* tail;
};
ElementClass classOf(SurfaceRole role) {
  switch (role) {
    case SurfaceRole::Wall:
      return {"IFCWALL", ".NOTDEFINED."};
    case SurfaceRole::Floor:
      return {"IFCSLAB", ".FLOOR."};
    case SurfaceRole::Ceiling:
      return {"IFCCOVERING", ".CEILING."};
    case SurfaceRole::Furniture:
      return {"IFCFURNITURE", ".NOTDEFINED."};
    case SurfaceRole::Door:
      return {"IFCDOOR", "$,$,.DOOR.,.NOTDEFINED.,$"};
    case SurfaceRole::Glazing:
      return {"IFCWINDOW", "$,$,.WINDOW.,.NOTDEFINED.,$"};
    case SurfaceRole::Other:
      break;
  }
  return {"IFCBUILDINGELEMENTPROXY", ".NOTDEFINED."};
}

}  // namespace

std::string sceneIfc(const Scene& scene, const std::string& name, const std::string& fileName,
                     const std::string& date) {
  if (scene.triangleCount() == 0 && scene.rooms.empty())
    throw Error(fileName, "the model has nothing to write");
  const std::string seed = "luxplan/scene/" + name + "/";
  auto guid = [&](const std::string& role) { return text(ifcGlobalId(seed + role)); };
  Writer w(1);

  // Units (SI: m, m², rad), the 3D context, the spatial structure.
  const std::uint32_t length = w.add("IFCSIUNIT", "*,.LENGTHUNIT.,$,.METRE.");
  const std::uint32_t area = w.add("IFCSIUNIT", "*,.AREAUNIT.,$,.SQUARE_METRE.");
  const std::uint32_t volume = w.add("IFCSIUNIT", "*,.VOLUMEUNIT.,$,.CUBIC_METRE.");
  const std::uint32_t angle = w.add("IFCSIUNIT", "*,.PLANEANGLEUNIT.,$,.RADIAN.");
  const std::uint32_t units = w.add("IFCUNITASSIGNMENT", refs({length, area, volume, angle}));
  const std::uint32_t origin = w.point(Vec3::Zero());
  const std::uint32_t up = w.direction(Vec3::UnitZ()), east = w.direction(Vec3::UnitX());
  const std::uint32_t identity =
      w.add("IFCAXIS2PLACEMENT3D", fmt::format("{},{},{}", ref(origin), ref(up), ref(east)));
  const std::uint32_t context = w.add("IFCGEOMETRICREPRESENTATIONCONTEXT",
                                      fmt::format("$,'Model',3,1.E-05,{},$", ref(identity)));
  const std::uint32_t project =
      w.add("IFCPROJECT", fmt::format("{},$,{},$,$,$,$,({}),{}", guid("project"), text(name),
                                      ref(context), ref(units)));
  auto placement = [&](std::uint32_t relativeTo, const Vec3& at) {
    const std::uint32_t axis = at.isZero() ? identity : w.axis(at, Vec3::UnitZ(), Vec3::UnitX());
    return w.add("IFCLOCALPLACEMENT",
                 fmt::format("{},{}", relativeTo ? ref(relativeTo) : "$", ref(axis)));
  };
  const std::uint32_t sitePlacement = placement(0, Vec3::Zero());
  const std::uint32_t site = w.add(
      "IFCSITE",
      fmt::format("{},$,'Site',$,$,{},$,$,.ELEMENT.,$,$,$,$,$", guid("site"), ref(sitePlacement)));
  const std::uint32_t buildingPlacement = placement(sitePlacement, Vec3::Zero());
  const std::uint32_t building =
      w.add("IFCBUILDING", fmt::format("{},$,{},$,$,{},$,$,.ELEMENT.,$,$,$", guid("building"),
                                       text(name), ref(buildingPlacement)));
  w.add("IFCRELAGGREGATES",
        fmt::format("{},$,$,$,{},({})", guid("project-site"), ref(project), ref(site)));
  w.add("IFCRELAGGREGATES",
        fmt::format("{},$,$,$,{},({})", guid("site-building"), ref(site), ref(building)));

  // Storeys: the scene's, or one at the lowest floor. Their placements are at the origin and
  // their Elevation says where they are, so coordinates stay the scene's.
  std::vector<Storey> storeys = scene.storeys;
  if (storeys.empty())
    storeys.push_back({"Storey", scene.rooms.empty() ? 0.0 : scene.rooms.front().floorZ, 0});
  std::sort(storeys.begin(), storeys.end(),
            [](const Storey& a, const Storey& b) { return a.elevation < b.elevation; });
  std::vector<std::uint32_t> storeyIds, storeyPlacements;
  for (std::size_t s = 0; s < storeys.size(); ++s) {
    storeyPlacements.push_back(placement(buildingPlacement, Vec3::Zero()));
    storeyIds.push_back(w.add(
        "IFCBUILDINGSTOREY",
        fmt::format("{},$,{},$,$,{},$,$,.ELEMENT.,{}", guid("storey/" + storeys[s].name),
                    text(storeys[s].name), ref(storeyPlacements[s]), real(storeys[s].elevation))));
  }
  w.add("IFCRELAGGREGATES",
        fmt::format("{},$,$,$,{},{}", guid("building-storeys"), ref(building), refs(storeyIds)));
  auto storeyAt = [&](double z) {
    std::size_t best = 0;
    for (std::size_t s = 0; s < storeys.size(); ++s)
      if (storeys[s].elevation <= z + 1e-3) best = s;
    return best;
  };

  // Rooms: the footprint extruded from the floor to the ceiling; ObjectType the room type key.
  std::map<std::size_t, std::vector<std::uint32_t>> spacesOf, elementsOf;
  for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
    const Room& room = scene.rooms[r];
    std::size_t storey = storeyAt(room.floorZ);
    for (std::size_t s = 0; s < storeys.size(); ++s)
      if (storeys[s].name == room.storey) storey = s;
    std::vector<std::uint32_t> points;
    for (const Vec2& p : room.footprint)
      points.push_back(
          w.add("IFCCARTESIANPOINT", fmt::format("({},{})", real(p.x()), real(p.y()))));
    points.push_back(points.front());
    const std::uint32_t outline = w.add("IFCPOLYLINE", refs(points));
    const std::uint32_t profile =
        w.add("IFCARBITRARYCLOSEDPROFILEDEF", fmt::format(".AREA.,$,{}", ref(outline)));
    const std::uint32_t solid =
        w.add("IFCEXTRUDEDAREASOLID",
              fmt::format("{},{},{},{}", ref(profile), ref(identity), ref(up), real(room.height)));
    const std::uint32_t body =
        w.add("IFCSHAPEREPRESENTATION",
              fmt::format("{},'Body','SweptSolid',({})", ref(context), ref(solid)));
    const std::uint32_t shape =
        w.add("IFCPRODUCTDEFINITIONSHAPE", fmt::format("$,$,({})", ref(body)));
    const std::uint32_t at = placement(storeyPlacements[storey], Vec3(0, 0, room.floorZ));
    spacesOf[storey].push_back(
        w.add("IFCSPACE",
              fmt::format("{},$,{},$,{},{},{},{},.ELEMENT.,.SPACE.,$",
                          guid("space/" + std::to_string(r) + "/" + room.name), text(room.name),
                          room.type.empty() || room.type == "unspecified" ? "$" : text(room.type),
                          ref(at), ref(shape), room.longName.empty() ? "$" : text(room.longName))));
  }
  for (const auto& [storey, spaces] : spacesOf)
    w.add("IFCRELAGGREGATES",
          fmt::format("{},$,$,$,{},{}", guid("storey-spaces/" + std::to_string(storey)),
                      ref(storeyIds[storey]), refs(spaces)));

  // Elements: the triangles of each source element, as the class of their commonest role.
  std::map<std::uint32_t, std::vector<std::size_t>> faces;
  for (std::size_t t = 0; t < scene.triangleCount(); ++t)
    faces[scene.faceElements()[t]].push_back(t);
  std::map<std::uint32_t, std::vector<std::uint32_t>> byMaterial;
  for (const auto& [element, list] : faces) {
    std::map<SurfaceRole, std::size_t> roles;
    std::map<std::uint32_t, std::size_t> materials;
    for (std::size_t t : list) ++roles[scene.faceRoles()[t]], ++materials[scene.faceMaterials()[t]];
    const SurfaceRole role = std::max_element(roles.begin(), roles.end(), [](auto& a, auto& b) {
                               return a.second < b.second;
                             })->first;
    std::map<std::uint32_t, std::uint32_t> index;  // scene vertex -> 1-based point
    std::string coordinates, triangles;
    double lowest = 1e300;
    for (std::size_t t : list) {
      std::string triangle;
      for (std::uint32_t v : scene.triangles()[t]) {
        auto [it, added] = index.emplace(v, static_cast<std::uint32_t>(index.size() + 1));
        if (added) {
          const Vec3& p = scene.vertices()[v];
          coordinates += fmt::format("{}({},{},{})", coordinates.empty() ? "" : ",", real(p.x()),
                                     real(p.y()), real(p.z()));
          lowest = std::min(lowest, p.z());
        }
        triangle += (triangle.empty() ? "" : ",") + std::to_string(it->second);
      }
      triangles += (triangles.empty() ? "(" : ",(") + triangle + ")";
    }
    const std::uint32_t pointList = w.add("IFCCARTESIANPOINTLIST3D", "(" + coordinates + ")");
    const std::uint32_t set =
        w.add("IFCTRIANGULATEDFACESET", fmt::format("{},$,$,({}),$", ref(pointList), triangles));
    const std::uint32_t body =
        w.add("IFCSHAPEREPRESENTATION",
              fmt::format("{},'Body','Tessellation',({})", ref(context), ref(set)));
    const std::uint32_t shape =
        w.add("IFCPRODUCTDEFINITIONSHAPE", fmt::format("$,$,({})", ref(body)));
    const std::size_t storey = storeyAt(lowest);
    const std::uint32_t at = placement(storeyPlacements[storey], Vec3::Zero());
    const SourceElement& source = scene.elements()[element];
    const ElementClass c = classOf(role);
    const std::uint32_t product =
        w.add(c.type, fmt::format("{},$,{},{},$,{},{},$,{}",
                                  guid("element/" + std::to_string(element) + "/" + source.id),
                                  text(source.id), text(source.kind), ref(at), ref(shape), c.tail));
    elementsOf[storey].push_back(product);
    const std::uint32_t material =
        std::max_element(materials.begin(), materials.end(), [](auto& a, auto& b) {
          return a.second < b.second;
        })->first;
    byMaterial[material].push_back(product);
  }
  for (const auto& [storey, elements] : elementsOf)
    w.add("IFCRELCONTAINEDINSPATIALSTRUCTURE",
          fmt::format("{},$,$,$,{},{}", guid("storey-elements/" + std::to_string(storey)),
                      refs(elements), ref(storeyIds[storey])));
  for (const auto& [m, products] : byMaterial) {
    const Material& material = scene.materials()[m];
    const std::uint32_t id =
        w.add("IFCMATERIAL",
              fmt::format("{},{},$", text(material.name),
                          text(fmt::format("diffuse reflectance {:.3f}", material.reflectance))));
    w.add(
        "IFCRELASSOCIATESMATERIAL",
        fmt::format("{},$,$,$,{},{}", guid("material/" + material.name), refs(products), ref(id)));
  }

  const std::string header = fmt::format(
      "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [ReferenceView]'),'2;1');\n"
      "FILE_NAME({},{},('luxplan'),(''),'luxplan "
      "{}','luxplan','');\nFILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\n",
      text(fileName), text(date), luxplan::version());
  return header + w.text() + "ENDSEC;\nEND-ISO-10303-21;\n";
}

}  // namespace luxplan::io
