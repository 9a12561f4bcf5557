// SPDX-License-Identifier: MIT
#include "model_options.h"

namespace luxplan::cli {

void addModelOptions(CLI::App& command, ModelOptions& options) {
  command.add_option("--unit", options.unit, "Length unit of an OBJ model")
      ->check(CLI::IsMember({"mm", "cm", "m", "ft"}));
  command.add_option("--up", options.up, "Up axis of an OBJ model (default y)")
      ->check(CLI::IsMember({"y", "z"}));
  command
      .add_option("--doors", options.doors,
                  "Door leaves of an IFC model: closed (default) or open (left out)")
      ->check(CLI::IsMember({"open", "closed"}));
}

void addPartOptions(CLI::App& command, study::RoomSelection& selection) {
  command
      .add_option("--storey", selection.storeys,
                  "Work on this storey's rooms only (names as `luxplan info` lists them; "
                  "comma-separated or "
                  "repeated); light from the rest of the building still counts")
      ->delimiter(',');
  command
      .add_option(
          "--rooms", selection.rooms,
          "Work on these rooms only: names, labels or IFC GlobalIds, comma-separated or repeated "
          "(with --storey: both); light from the rest of the building still counts")
      ->delimiter(',');
}

io::LoadOptions loadOptionsOf(const ModelOptions& options) {
  io::LoadOptions load;
  if (!options.unit.empty()) load.unit = io::parseLengthUnit(options.unit, "--unit");
  if (!options.up.empty()) load.yUp = options.up == "y";
  load.openDoors = options.doors == "open";
  return load;
}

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

}  // namespace luxplan::cli
