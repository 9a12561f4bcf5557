// SPDX-License-Identifier: MIT
// The layout back into the IFC model: the input's text kept as it is (header, ids, every
// entity), an earlier luxplan export's entities taken out, and the fixtures appended before the
// DATA section's ENDSEC. Attribute orders are those of the IFC4 and IFC2X3 schemas
// (docs/ifc-export.md).
#include "luxplan/io/ifc_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "ifc_model.h"
#include "luxplan/core/error.h"
#include "luxplan/photometry/photometry.h"
#include "step.h"
#include "step_writer.h"

namespace luxplan::io {
namespace {

using step::Instance;
using namespace step::writing;

constexpr char kAlphabet[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
// The property sets that mark what luxplan wrote, so that exporting again replaces it.
constexpr const char* kFixtureSet = "luxplan_Luminaire";
constexpr const char* kTypeSet = "luxplan_LuminaireType";

std::uint64_t fnv1a(const std::string& s, std::uint64_t h) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The file's entities that an earlier luxplan export wrote: its property sets, the fixtures and
// types they are on, the relations of those, and everything only they refer to. What any other
// entity refers to stays, so the file stays whole: a fixture someone put in a relation of their
// own is kept, as theirs now.
std::vector<std::uint32_t> earlierExport(const step::File& f) {
  std::unordered_set<std::uint32_t> roots;
  auto named = [&](std::uint32_t set) {
    const Instance s(f, set);
    const std::string name = s.string(2);
    return name == kFixtureSet || name == kTypeSet;
  };
  for (auto set : f.ofType("IFCPROPERTYSET")) {
    if (!named(set)) continue;
    roots.insert(set);
    for (auto user : f.referrers(set)) {
      roots.insert(user);  // the type holding it, or the relation to the fixture
      if (f.type(user) == "IFCRELDEFINESBYPROPERTIES")
        for (const Instance& object : Instance(f, user).refs(4)) roots.insert(object.id());
    }
  }
  if (roots.empty()) return {};
  // Relations whose objects are all luxplan's.
  for (const char* type : {"IFCRELDEFINESBYTYPE", "IFCRELCONTAINEDINSPATIALSTRUCTURE",
                           "IFCRELREFERENCEDINSPATIALSTRUCTURE"})
    for (auto rel : f.ofType(type)) {
      const Instance r(f, rel);
      const std::vector<Instance> objects = r.refs(4);
      const bool ours = !objects.empty() &&
                        std::all_of(objects.begin(), objects.end(),
                                    [&](const Instance& o) { return roots.count(o.id()) != 0; });
      if (ours) roots.insert(rel);
    }
  // Everything the roots reach, less what anything else reaches.
  std::unordered_set<std::uint32_t> reached;
  std::vector<std::uint32_t> stack(roots.begin(), roots.end());
  auto visit = [&](auto&& self, const step::Value& v, std::vector<std::uint32_t>& into) -> void {
    if (v.kind == step::Value::Kind::Reference) into.push_back(v.reference);
    for (const step::Value& item : v.items) self(self, item, into);
  };
  while (!stack.empty()) {
    const std::uint32_t id = stack.back();
    stack.pop_back();
    if (!reached.insert(id).second) continue;
    std::vector<std::uint32_t> next;
    for (const step::Value& v : f.arguments(id)) visit(visit, v, next);
    for (auto n : next) stack.push_back(n);
  }
  // Kept: referred to by an entity that is not removed (the storey, the owner history, the
  // representation context, a relation of someone else's).
  std::unordered_set<std::uint32_t> kept;
  bool changed = true;
  while (changed) {
    changed = false;
    for (auto id : reached) {
      if (kept.count(id)) continue;
      for (auto user : f.referrers(id))
        if (!reached.count(user) || kept.count(user)) {
          kept.insert(id);
          changed = true;
          break;
        }
    }
  }
  std::vector<std::uint32_t> removed;
  for (auto id : reached)
    if (!kept.count(id)) removed.push_back(id);
  std::sort(removed.begin(), removed.end());
  return removed;
}

std::string readWhole(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw Error(file.string(), "cannot open the photometry file to copy it next to the IFC file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string ifcGlobalId(const std::string& seed) {
  const std::uint64_t hi = fnv1a(seed, 14695981039346656037ull);
  const std::uint64_t lo = fnv1a(seed + "/", hi ^ 0x9e3779b97f4a7c15ull);
  // 128 bits, most significant first: 2 in the first character, 6 in each of the other 21.
  auto bit = [&](int n) { return static_cast<int>(((n >= 64 ? hi >> (n - 64) : lo >> n)) & 1u); };
  std::string id;
  for (int c = 0, top = 127; c < 22; ++c) {
    const int bits = c == 0 ? 2 : 6;
    int value = 0;
    for (int k = 0; k < bits; ++k, --top) value = value * 2 + bit(top);
    id += kAlphabet[value];
  }
  return id;
}

IfcExportResult exportIfc(const std::filesystem::path& model, const Scene& scene,
                          std::span<const Luminaire> luminaires, const IfcExportSettings& settings,
                          const std::filesystem::path& out, AtomicOutputs& outputs) {
  const std::unique_ptr<step::File> file = step::File::read(model);
  const step::File& f = *file;
  const bool ifc4 = f.schema() == step::Schema::Ifc4;
  IfcExportResult result;
  result.schema = f.schemaName();
  if (std::filesystem::exists(out) && std::filesystem::equivalent(out, model))
    throw Error(out.string(), "the output would overwrite the input model: give another file");

  const ifc::Units units = ifc::readUnits(f);
  const double perMetre = 1.0 / units.metresPerLength;
  ifc::Placements placements(f);

  // What the fixtures hang on: the project (seed of the GlobalIds), the owner history IFC2X3
  // requires, the 3D model context and its body subcontext.
  const auto& projects = f.ofType("IFCPROJECT");
  if (projects.empty()) throw Error(model.string(), "the file has no IfcProject");
  const std::string seed = Instance(f, projects.front()).string(0) + "/luxplan/";
  std::string owner = "$";
  if (!f.ofType("IFCOWNERHISTORY").empty())
    owner = ref(f.ofType("IFCOWNERHISTORY").front());
  else if (!ifc4)
    throw Error(model.string(),
                "an IFC2X3 file needs an IfcOwnerHistory for new entities, and this one has none");
  std::uint32_t modelContext = 0, bodyContext = 0;
  for (auto id : f.ofType("IFCGEOMETRICREPRESENTATIONCONTEXT"))
    if (modelContext == 0 ||
        (Instance(f, id).string(1) == "Model" && Instance(f, modelContext).string(1) != "Model"))
      modelContext = id;
  for (auto id : f.ofType("IFCGEOMETRICREPRESENTATIONSUBCONTEXT"))
    if (Instance(f, id).string(0) == "Body" && bodyContext == 0) bodyContext = id;
  if (modelContext == 0)
    throw Error(model.string(), "the file has no IfcGeometricRepresentationContext");
  if (bodyContext == 0) bodyContext = modelContext;

  // Storeys (placement, elevation) and each space's storey (IfcRelAggregates).
  struct StoreyInfo {
    std::uint32_t id = 0, placement = 0;
    double elevation = 0;  // m
  };
  std::vector<StoreyInfo> storeys;
  for (auto id : f.ofType("IFCBUILDINGSTOREY")) {
    const Instance s(f, id);
    s.expectAtLeast(10);
    const auto placement = s.optionalRef(5);
    if (!placement) continue;
    const double z = placements.world(*placement).translation().z() * units.metresPerLength;
    storeys.push_back(
        {id, placement->id(),
         s.optionalNumber(9).value_or(z / units.metresPerLength) * units.metresPerLength});
  }
  std::sort(storeys.begin(), storeys.end(),
            [](const StoreyInfo& a, const StoreyInfo& b) { return a.elevation < b.elevation; });
  if (storeys.empty())
    throw Error(model.string(),
                "the file has no IfcBuildingStorey with a placement to put fixtures in");
  std::unordered_map<std::uint32_t, std::uint32_t> parent;
  for (auto rel : f.ofType("IFCRELAGGREGATES")) {
    const Instance r(f, rel);
    r.expectAtLeast(6);
    for (const Instance& child : r.refs(5)) parent[child.id()] = r.ref(4).id();
  }
  std::unordered_map<std::string, std::uint32_t> spaceByGuid;
  for (auto id : f.ofType("IFCSPACE")) spaceByGuid[Instance(f, id).string(0)] = id;
  auto storeyOfSpace = [&](std::uint32_t id) -> std::optional<std::uint32_t> {
    for (int depth = 0; depth < 16; ++depth) {
      const auto it = parent.find(id);
      if (it == parent.end()) return std::nullopt;
      id = it->second;
      if (f.type(id) == "IFCBUILDINGSTOREY") return id;
    }
    return std::nullopt;
  };

  const std::vector<std::uint32_t> removed = earlierExport(f);
  for (auto id : removed)
    if (f.type(id) == "IFCLIGHTFIXTURE" || f.type(id) == "IFCFLOWTERMINAL") ++result.replaced;
  // New ids follow the last id kept, so exporting the same layout again gives the same file.
  std::uint32_t last = 0;
  {
    std::size_t r = 0;
    for (auto id : f.ids()) {
      while (r < removed.size() && removed[r] < id) ++r;
      if (r < removed.size() && removed[r] == id) continue;
      last = std::max(last, id);
    }
  }
  Writer w(last + 1);

  // Shared by every type: the identity placements and the white light colour.
  const std::uint32_t origin = w.point(Vec3::Zero());
  const std::uint32_t up = w.direction(Vec3::UnitZ()), xAxis = w.direction(Vec3::UnitX());
  const std::uint32_t identity =
      w.add("IFCAXIS2PLACEMENT3D", fmt::format("{},{},{}", ref(origin), ref(up), ref(xAxis)));
  const std::uint32_t origin2d = w.add("IFCCARTESIANPOINT", "(0.,0.)");
  const std::uint32_t identity2d = w.add("IFCAXIS2PLACEMENT2D", fmt::format("{},$", ref(origin2d)));
  const std::uint32_t mapping =
      w.add("IFCCARTESIANTRANSFORMATIONOPERATOR3D", fmt::format("$,$,{},$,$", ref(origin)));
  const std::uint32_t white = w.add("IFCCOLOURRGB", "$,1.,1.,1.");

  // ColourTemperature is required: the photometry file's, else 4000 K (the type's luxplan set
  // says whether the file stated it).
  auto goniometric = [&](const std::string& name, double flux, double kelvin,
                         std::uint32_t document) {
    return w.add("IFCLIGHTSOURCEGONIOMETRIC",
                 fmt::format("{},{},$,$,{},$,{},{},.NOTDEFINED.,{}", text(name), ref(white),
                             ref(identity), real(kelvin), real(flux), ref(document)));
  };
  auto property = [&](const std::string& name, const std::string& value) {
    return w.add("IFCPROPERTYSINGLEVALUE", fmt::format("{},$,{},$", text(name), value));
  };

  // One type per photometry file.
  struct TypeInfo {
    std::uint32_t id = 0, bodyMap = 0, document = 0;
    double flux = 0;    // lm of the file
    double kelvin = 0;  // its colour temperature, or 4000 K
    std::vector<std::uint32_t> occurrences;
  };
  std::map<std::string, TypeInfo> types;
  std::map<std::string, std::string> copiedAs;  // photometry path -> file name next to the output
  std::set<std::string> namesTaken;
  auto typeOf = [&](const Luminaire& l) -> TypeInfo& {
    auto found = types.find(l.photometrySource);
    if (found != types.end()) return found->second;
    if (photometry::isBuiltIn(l.photometrySource))
      throw Error(l.id, "luminaire " + l.id + " has a built-in " + l.photometrySource +
                            " photometry, which no IFC tool can read: give it an IES or LDT file");
    const std::filesystem::path source(l.photometrySource);
    const photometry::Photometry nominal = photometry::readFile(source);
    std::string name = source.filename().string();
    for (int k = 2; namesTaken.count(name); ++k)
      name = fmt::format("{}-{}{}", source.stem().string(), k, source.extension().string());
    namesTaken.insert(name);
    copiedAs[l.photometrySource] = name;
    outputs.stage(out.parent_path() / name, readWhole(source));
    result.photometry.push_back(out.parent_path() / name);

    TypeInfo t;
    t.flux = nominal.flux();
    t.kelvin = nominal.metadata().colourTemperatureK.value_or(4000.0);
    t.document =
        ifc4 ? w.add("IFCDOCUMENTREFERENCE",
                     fmt::format("{},$,{},{},$", text(name), text(name),
                                 text("photometry (" + nominal.metadata().sourceFormat + ")")))
             : w.add("IFCDOCUMENTREFERENCE", fmt::format("{},$,{}", text(name), text(name)));
    // The body: the luminous opening (C0 along the fixture's x) as a slab above it.
    const photometry::LuminousArea& area = nominal.metadata().luminousArea;
    const double sx = area.sizeX > 0 ? area.sizeX : 0.1, sy = area.sizeY > 0 ? area.sizeY : sx;
    const double depth = std::max({area.heightC0, area.heightC90, 0.03});
    const bool round = area.shape == photometry::LuminousArea::Shape::Disc ||
                       area.shape == photometry::LuminousArea::Shape::Sphere;
    const std::uint32_t profile =
        round ? w.add("IFCCIRCLEPROFILEDEF",
                      fmt::format(".AREA.,$,{},{}", ref(identity2d), real(sx / 2 * perMetre)))
              : w.add("IFCRECTANGLEPROFILEDEF",
                      fmt::format(".AREA.,$,{},{},{}", ref(identity2d), real(sx * perMetre),
                                  real(sy * perMetre)));
    const std::uint32_t solid = w.add(
        "IFCEXTRUDEDAREASOLID",
        fmt::format("{},{},{},{}", ref(profile), ref(identity), ref(up), real(depth * perMetre)));
    const std::uint32_t bodyRep =
        w.add("IFCSHAPEREPRESENTATION",
              fmt::format("{},'Body','SweptSolid',({})", ref(bodyContext), ref(solid)));
    t.bodyMap = w.add("IFCREPRESENTATIONMAP", fmt::format("{},{}", ref(identity), ref(bodyRep)));
    const std::uint32_t light =
        goniometric(nominal.metadata().name.empty() ? name : nominal.metadata().name, t.flux,
                    t.kelvin, t.document);
    const std::uint32_t lightRep =
        w.add("IFCSHAPEREPRESENTATION",
              fmt::format("{},'Lighting','LightSource',({})", ref(modelContext), ref(light)));
    const std::uint32_t lightMap =
        w.add("IFCREPRESENTATIONMAP", fmt::format("{},{}", ref(identity), ref(lightRep)));

    const std::string typeName =
        nominal.metadata().name.empty() ? source.stem().string() : nominal.metadata().name;
    std::vector<std::uint32_t> common = {
        property("NumberOfSources", "IFCCOUNTMEASURE(1)"),
        property("TotalWattage",
                 fmt::format("IFCPOWERMEASURE({})", real(nominal.metadata().inputPowerW))),
        property("MaintenanceFactor", fmt::format("IFCREAL({})", real(settings.maintenanceFactor))),
        w.add(
            "IFCPROPERTYENUMERATEDVALUE",
            fmt::format("'LightFixtureMountingType',$,(IFCLABEL({})),$", text(settings.mounting)))};
    const std::uint32_t commonSet =
        w.add("IFCPROPERTYSET",
              fmt::format("{},{},'Pset_LightFixtureTypeCommon',$,{}",
                          text(ifcGlobalId(seed + "type-common/" + name)), owner, refs(common)));
    const std::uint32_t ownSet = w.add(
        "IFCPROPERTYSET",
        fmt::format(
            "{},{},{},{},{}", text(ifcGlobalId(seed + "type-luxplan/" + name)), owner,
            text(kTypeSet), text("written by luxplan: exporting a layout again replaces this type"),
            refs({property("Photometry", fmt::format("IFCLABEL({})", text(name))),
                  property("LuminousFlux", fmt::format("IFCLUMINOUSFLUXMEASURE({})", real(t.flux))),
                  property("ColourTemperatureStated", nominal.metadata().colourTemperatureK
                                                          ? "IFCBOOLEAN(.T.)"
                                                          : "IFCBOOLEAN(.F.)")})));
    t.id = w.add("IFCLIGHTFIXTURETYPE",
                 fmt::format("{},{},{},$,$,{},{},$,$,.DIRECTIONSOURCE.",
                             text(ifcGlobalId(seed + "type/" + name)), owner, text(typeName),
                             refs({commonSet, ownSet}), refs({t.bodyMap, lightMap})));
    return types.emplace(l.photometrySource, t).first->second;
  };

  std::map<std::uint32_t, std::vector<std::uint32_t>> byStorey, bySpace;
  for (const Luminaire& l : luminaires) {
    TypeInfo& type = typeOf(l);
    // The storey: the room's, else the highest at or below the luminaire's floor.
    std::optional<std::uint32_t> storey, space;
    const std::int32_t room = scene.roomHolding(l.position);
    if (room >= 0) {
      const auto it = spaceByGuid.find(scene.rooms[static_cast<std::size_t>(room)].guid);
      if (it != spaceByGuid.end()) {
        space = it->second;
        storey = storeyOfSpace(it->second);
      }
    }
    if (!storey) {
      const double floorZ =
          room >= 0 ? scene.rooms[static_cast<std::size_t>(room)].floorZ : l.position.z();
      for (const StoreyInfo& s : storeys)
        if (s.elevation <= floorZ + 1e-3) storey = s.id;
      if (!storey)
        throw Error(
            l.id,
            fmt::format("luminaire {} at ({:.3f}, {:.3f}, {:.3f}) m lies below every storey of {}",
                        l.id, l.position.x(), l.position.y(), l.position.z(), model.string()));
    }
    const auto storeyInfo = std::find_if(storeys.begin(), storeys.end(),
                                         [&](const StoreyInfo& s) { return s.id == *storey; });
    // The fixture's frame is the photometry's (aim = −z, C0 = +x), placed relative to the storey.
    const ifc::Transform& storeyWorld = placements.world(Instance(f, storeyInfo->placement));
    const Mat3 rotation = l.localToWorld();
    const ifc::Transform inverse = storeyWorld.inverse();
    const Vec3 at = inverse * (l.position * perMetre);
    const Vec3 z = (inverse.linear() * rotation.col(2)).normalized(),
               x = (inverse.linear() * rotation.col(0)).normalized();
    const std::uint32_t placement =
        w.add("IFCLOCALPLACEMENT",
              fmt::format("{},{}", ref(storeyInfo->placement), ref(w.axis(at, z, x))));
    const std::uint32_t mapped =
        w.add("IFCMAPPEDITEM", fmt::format("{},{}", ref(type.bodyMap), ref(mapping)));
    const std::uint32_t body =
        w.add("IFCSHAPEREPRESENTATION",
              fmt::format("{},'Body','MappedRepresentation',({})", ref(bodyContext), ref(mapped)));
    const double flux = l.photometry->flux();
    const std::uint32_t light = goniometric(l.id, flux, type.kelvin, type.document);
    const std::uint32_t lighting =
        w.add("IFCSHAPEREPRESENTATION",
              fmt::format("{},'Lighting','LightSource',({})", ref(modelContext), ref(light)));
    const std::uint32_t shape =
        w.add("IFCPRODUCTDEFINITIONSHAPE", fmt::format("$,$,{}", refs({body, lighting})));
    const std::string guid = text(ifcGlobalId(seed + "fixture/" + l.id));
    const std::string name = text(l.id);
    const std::uint32_t fixture =
        ifc4 ? w.add("IFCLIGHTFIXTURE", fmt::format("{},{},{},$,$,{},{},{},.DIRECTIONSOURCE.", guid,
                                                    owner, name, ref(placement), ref(shape), name))
             : w.add("IFCFLOWTERMINAL", fmt::format("{},{},{},$,$,{},{},{}", guid, owner, name,
                                                    ref(placement), ref(shape), name));
    const std::uint32_t set = w.add(
        "IFCPROPERTYSET",
        fmt::format(
            "{},{},{},{},{}", text(ifcGlobalId(seed + "fixture-luxplan/" + l.id)), owner,
            text(kFixtureSet),
            text("written by luxplan: exporting a layout again replaces this fixture"),
            refs({property("LayoutId", fmt::format("IFCIDENTIFIER({})", text(l.id))),
                  property("LuminousFlux", fmt::format("IFCLUMINOUSFLUXMEASURE({})", real(flux))),
                  property("Output",
                           fmt::format("IFCREAL({})", real(type.flux > 0 ? flux / type.flux : 1))),
                  property("InputPower", fmt::format("IFCPOWERMEASURE({})", real(l.powerW))),
                  property("Photometry",
                           fmt::format("IFCLABEL({})", text(copiedAs[l.photometrySource])))})));
    w.add("IFCRELDEFINESBYPROPERTIES",
          fmt::format("{},{},$,$,({}),{}", text(ifcGlobalId(seed + "fixture-set/" + l.id)), owner,
                      ref(fixture), ref(set)));
    type.occurrences.push_back(fixture);
    byStorey[*storey].push_back(fixture);
    if (space) bySpace[*space].push_back(fixture);
  }
  for (const auto& [source, t] : types)
    w.add("IFCRELDEFINESBYTYPE",
          fmt::format("{},{},$,$,{},{}", text(ifcGlobalId(seed + "defines/" + copiedAs[source])),
                      owner, refs(t.occurrences), ref(t.id)));
  // Contained in the storey (an element has one container; BIM tools list fixtures by storey),
  // referenced by the room it lights.
  for (const auto& [storey, fixtures] : byStorey)
    w.add("IFCRELCONTAINEDINSPATIALSTRUCTURE",
          fmt::format("{},{},'luxplan luminaires',$,{},{}",
                      text(ifcGlobalId(seed + "storey/" + std::to_string(storey))), owner,
                      refs(fixtures), ref(storey)));
  for (const auto& [space, fixtures] : bySpace)
    w.add("IFCRELREFERENCEDINSPATIALSTRUCTURE",
          fmt::format("{},{},'luxplan luminaires',$,{},{}",
                      text(ifcGlobalId(seed + "space/" + std::to_string(space))), owner,
                      refs(fixtures), ref(space)));

  // The input's text less what an earlier export wrote, the new entities before ENDSEC.
  const std::string& input = f.text();
  std::string output;
  output.reserve(input.size() + w.text().size());
  std::vector<std::pair<std::size_t, std::size_t>> cuts;
  for (auto id : removed) cuts.push_back(f.span(id));
  std::sort(cuts.begin(), cuts.end());
  std::size_t at = 0;
  for (auto [begin, end] : cuts) {
    output.append(input, at, begin - at);
    at = end;
    if (at < input.size() && input[at] == '\r') ++at;
    if (at < input.size() && input[at] == '\n') ++at;
  }
  output.append(input, at, f.dataEnd() - at);
  if (!output.empty() && output.back() != '\n') output += '\n';
  output += w.text();
  output.append(input, f.dataEnd(), std::string::npos);
  outputs.stage(out, output);
  result.fixtures = luminaires.size();
  result.types = types.size();
  result.entities = w.count();
  return result;
}

}  // namespace luxplan::io
