// SPDX-License-Identifier: MIT
// `luxplan info`: what a model file holds (schema, units, storeys, rooms, elements).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "commands.h"
#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/project.h"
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

}  // namespace luxplan::cli
