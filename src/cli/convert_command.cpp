// SPDX-License-Identifier: MIT
// `luxplan convert`: a model as OBJ + MTL (rooms as groups; io::sceneObj) or as IFC4
// (io::sceneIfc).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/ifc_writer.h"
#include "luxplan/io/obj_writer.h"
#include "luxplan/study/report_builder.h"
#include "model_options.h"

namespace luxplan::cli {
namespace {

struct ConvertOptions {
  std::string input;
  std::string output;
  ModelOptions model;
};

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
  const io::ObjText text = io::sceneObj(scene, options.input, mtlPath.filename().string());
  io::AtomicOutputs outputs;
  outputs.stage(mtlPath, text.mtl);
  outputs.stage(output, text.obj);
  outputs.commit();
  std::cout << fmt::format("{}: {} triangles, {} rooms, {} materials\n", options.output,
                           scene.triangleCount(), scene.rooms.size(), scene.materials().size());
  return kExitOk;
}

}  // namespace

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
