// SPDX-License-Identifier: MIT
// `luxplan info`: what a model file holds (schema, units, storeys, rooms, elements), and
// `luxplan convert`: a model to OBJ + MTL with rooms as groups.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "commands.h"
#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/ifc_reader.h"
#include "luxplan/io/ifc_writer.h"
#include "luxplan/io/project.h"
#include "luxplan/study/report_builder.h"
#include "model_options.h"

namespace luxplan::cli {
namespace {

struct InfoOptions {
  std::string file;
  std::string json;
  ModelOptions model;
};

const char* formatName(io::InputKind kind) {
  switch (kind) {
    case io::InputKind::Obj:
      return "obj";
    case io::InputKind::Plan:
      return "plan";
    case io::InputKind::Project:
      return "project";
    case io::InputKind::Ifc:
      return "ifc";
  }
  return "?";
}

// The model and, for IFC, what the reader reports; an IFC is read directly, so its own rooms
// are shown (no default room is made).
struct LoadedModel {
  Scene scene;
  io::IfcReport ifc;
  bool isIfc = false;
  Diagnostics diagnostics;
};

std::unique_ptr<LoadedModel> loadModel(const std::string& file, const ModelOptions& modelOptions) {
  auto model = std::make_unique<LoadedModel>();
  const io::LoadOptions options = loadOptionsOf(modelOptions);
  if (io::inputKind(file) == io::InputKind::Ifc) {
    io::IfcOptions ifc;
    ifc.openDoors = options.openDoors;
    model->scene = io::readIfc(file, ifc, model->diagnostics, &model->ifc);
    io::checkModelSize(model->scene, file);
    model->isIfc = true;
  } else {
    model->scene = io::loadProject(file, options, model->diagnostics).scene;
  }
  return model;
}

int runInfo(const InfoOptions& options) {
  const io::InputKind kind = io::inputKind(options.file);
  const auto model = loadModel(options.file, options.model);
  const Scene& scene = model->scene;
  for (const std::string& w : model->diagnostics.warnings) spdlog::warn("{}", w);

  std::map<std::string, int> counts = model->ifc.elementCounts;
  if (!model->isIfc) {
    std::set<std::string> seen;
    for (const SourceElement& e : scene.elements())
      if (seen.insert(e.kind + "\n" + e.id).second) ++counts[e.kind];
  }
  nlohmann::json rooms = nlohmann::json::array();
  for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
    const Room& room = scene.rooms[r];
    nlohmann::json footprint = nlohmann::json::array();
    for (const Vec2& p : room.footprint) footprint.push_back({p.x(), p.y()});
    nlohmann::json entry = {
        {"name", room.name},        {"long_name", room.longName},
        {"guid", room.guid},        {"storey", room.storey},
        {"type", room.type},        {"floor_area_m2", std::abs(signedArea(room.footprint))},
        {"floor_z_m", room.floorZ}, {"height_m", room.height},
        {"footprint", footprint}};
    if (model->isIfc && model->ifc.wallCentreArea[r])
      entry["wall_centre_floor_area_m2"] = *model->ifc.wallCentreArea[r];
    if (model->isIfc && model->ifc.declaredFloorArea[r]) {
      entry["declared_floor_area_m2"] = *model->ifc.declaredFloorArea[r];
      entry["declared_quantity"] = model->ifc.declaredFloorAreaName[r];
      // The declared quantity's measuring rule applied to the geometry, to compare like with like.
      entry["declared_rule"] = model->ifc.ruleAreaName[r];
      if (model->ifc.ruleArea[r]) entry["declared_rule_floor_area_m2"] = *model->ifc.ruleArea[r];
    }
    rooms.push_back(entry);
  }
  nlohmann::json storeys = nlohmann::json::array();
  for (const Storey& s : scene.storeys)
    storeys.push_back({{"name", s.name}, {"elevation_m", s.elevation}, {"height_m", s.height}});
  const nlohmann::json doc = {
      {"file", options.file},
      {"format", formatName(kind)},
      {"schema", model->isIfc ? nlohmann::json(model->ifc.schema) : nlohmann::json(nullptr)},
      {"units",
       {{"length", model->isIfc ? model->ifc.lengthUnit : std::string("m")},
        {"metres_per_unit", model->isIfc ? model->ifc.metresPerUnit : 1.0}}},
      {"entities", model->isIfc ? model->ifc.entityCount : 0},
      {"triangles", scene.triangleCount()},
      {"storeys", storeys},
      {"rooms", rooms},
      {"element_counts", counts},
      {"unsupported", model->ifc.unsupported},
      {"load_seconds", model->ifc.loadSeconds},
      {"warnings", model->diagnostics.warnings}};
  if (options.json == "-") {
    std::cout << doc.dump(2) << "\n";
    return kExitOk;
  }
  if (!options.json.empty()) io::writeFileAtomically(options.json, doc.dump(2) + "\n");

  std::cout << fmt::format("{}\n", options.file);
  std::cout << fmt::format("  format      {}{}\n", formatName(kind),
                           model->isIfc ? " (" + model->ifc.schema + ")" : std::string());
  if (model->isIfc)
    std::cout << fmt::format("  units       {} ({} m), {} entities, read in {:.2f} s\n",
                             model->ifc.lengthUnit, model->ifc.metresPerUnit,
                             model->ifc.entityCount, model->ifc.loadSeconds);
  std::cout << fmt::format("  triangles   {}\n", scene.triangleCount());
  std::cout << fmt::format("  storeys     {}\n", scene.storeys.size());
  for (const Storey& s : scene.storeys)
    std::cout << fmt::format("    {:<24} elevation {:.3f} m, height {:.3f} m\n", s.name,
                             s.elevation, s.height);
  std::cout << fmt::format("  rooms       {}\n", scene.rooms.size());
  for (const auto& r : rooms) {
    // The footprint's area, then the file's quantity and the same rule measured on the geometry.
    std::string declared;
    if (r.contains("declared_floor_area_m2")) {
      declared = fmt::format("  {} {:.2f} m²", r["declared_quantity"].get<std::string>(),
                             r["declared_floor_area_m2"].get<double>());
      if (r.contains("declared_rule_floor_area_m2"))
        declared +=
            fmt::format(", by its rule ({}) {:.2f} m²", r["declared_rule"].get<std::string>(),
                        r["declared_rule_floor_area_m2"].get<double>());
    }
    std::cout << fmt::format("    {:<10} {:<22} {:<14} {:<22} {:8.2f} m²  h {:.2f} m{}\n",
                             r["name"].get<std::string>(), r["long_name"].get<std::string>(),
                             r["storey"].get<std::string>(), r["type"].get<std::string>(),
                             r["floor_area_m2"].get<double>(), r["height_m"].get<double>(),
                             declared);
  }
  std::cout << "  elements\n";
  for (const auto& [name, count] : counts) std::cout << fmt::format("    {:<28} {}\n", name, count);
  if (!model->ifc.unsupported.empty())
    std::cout << fmt::format("  unsupported {} representation items (see the warning)\n",
                             model->ifc.unsupported.size());
  return kExitOk;
}

struct ConvertOptions {
  std::string input;
  std::string output;
  ModelOptions model;
};

// OBJ names may not contain white space.
std::string objName(const std::string& text) {
  std::string out;
  for (char c : text) out += std::isspace(static_cast<unsigned char>(c)) ? '_' : c;
  return out.empty() ? "_" : out;
}

int runConvert(const ConvertOptions& options) {
  const std::filesystem::path output(options.output);
  const bool ifc = output.extension() == ".ifc";
  if (output.extension() != ".obj" && !ifc)
    throw Error(options.output,
                "the output must be an .obj file (its materials go beside it as .mtl) or an .ifc "
                "file (IFC4)");
  const auto model = loadModel(options.input, options.model);
  const Scene& scene = model->scene;
  for (const std::string& w : model->diagnostics.warnings) spdlog::warn("{}", w);
  if (ifc) {
    if (model->isIfc)
      throw Error(options.input, "the model is an IFC already: export-ifc writes a layout into it");
    io::writeFileAtomically(
        output, io::sceneIfc(scene, std::filesystem::path(options.input).stem().string(),
                             output.filename().string(), study::reportDate()));
    std::cout << fmt::format("{}: IFC4, {} rooms, {} storeys, {} elements, {} triangles\n",
                             options.output, scene.rooms.size(),
                             std::max<std::size_t>(scene.storeys.size(), 1),
                             scene.elements().size(), scene.triangleCount());
    return kExitOk;
  }

  std::filesystem::path mtlPath = output;
  mtlPath.replace_extension(".mtl");
  std::ostringstream mtl;
  mtl << "# luxplan convert " << options.input << ": diffuse reflectance as grey Kd\n";
  for (const Material& m : scene.materials())
    mtl << fmt::format("newmtl {}\nKd {:.4f} {:.4f} {:.4f}\n", objName(m.name), m.reflectance,
                       m.reflectance, m.reflectance);

  std::ostringstream obj;
  obj << "# luxplan convert " << options.input << "\n# metres, z up (read back with --up z)\n";
  obj << "mtllib " << mtlPath.filename().string() << "\n";
  for (const Vec3& v : scene.vertices())
    obj << fmt::format("v {:.6f} {:.6f} {:.6f}\n", v.x(), v.y(), v.z());
  // Faces grouped by room (faces outside every room last), then by material.
  std::vector<std::size_t> order(scene.triangleCount());
  for (std::size_t t = 0; t < order.size(); ++t) order[t] = t;
  auto roomKey = [&](std::size_t t) {
    const auto r = scene.faceRooms()[t];
    return r < 0 ? static_cast<long>(scene.rooms.size()) : static_cast<long>(r);
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (roomKey(a) != roomKey(b)) return roomKey(a) < roomKey(b);
    return scene.faceMaterials()[a] < scene.faceMaterials()[b];
  });
  long group = -1;
  std::uint32_t current = UINT32_MAX;
  for (std::size_t t : order) {
    if (roomKey(t) != group) {
      group = roomKey(t);
      obj << "g "
          << (group < static_cast<long>(scene.rooms.size())
                  ? objName(scene.rooms[static_cast<std::size_t>(group)].name)
                  : std::string("outside_rooms"))
          << "\n";
      current = UINT32_MAX;
    }
    if (scene.faceMaterials()[t] != current) {
      current = scene.faceMaterials()[t];
      obj << "usemtl " << objName(scene.materials()[current].name) << "\n";
    }
    const auto& tri = scene.triangles()[t];
    obj << fmt::format("f {} {} {}\n", tri[0] + 1, tri[1] + 1, tri[2] + 1);
  }
  io::AtomicOutputs outputs;
  outputs.stage(mtlPath, mtl.str());
  outputs.stage(output, obj.str());
  outputs.commit();
  std::cout << fmt::format("{}: {} triangles, {} rooms, {} materials\n", options.output,
                           scene.triangleCount(), scene.rooms.size(), scene.materials().size());
  return kExitOk;
}

}  // namespace

std::function<int()> addInfoCommand(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Describe a model: schema, units, storeys, rooms, element counts, unsupported parts");
  cmd->add_option("file", options->file, "Model: .ifc, .obj, .plan.json or .luxplan.json project")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", options->json,
                  "Also write the description as JSON to this file ('-': stdout only)");
  addModelOptions(*cmd, options->model);
  return [options, cmd]() { return cmd->parsed() ? runInfo(*options) : -1; };
}

std::function<int()> addConvertCommand(CLI::App& app) {
  auto options = std::make_shared<ConvertOptions>();
  CLI::App* cmd = app.add_subcommand("convert",
                                     "Write a model as OBJ + MTL (reflectance as Kd, one group per "
                                     "room) or as IFC4 (storeys, rooms as IfcSpace, elements)");
  cmd->add_option("input", options->input, "Model: .ifc, .obj, .plan.json or .luxplan.json project")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("output", options->output, "The .obj (the .mtl goes beside it) or .ifc to write")
      ->required();
  addModelOptions(*cmd, options->model);
  return [options, cmd]() { return cmd->parsed() ? runConvert(*options) : -1; };
}

}  // namespace luxplan::cli
