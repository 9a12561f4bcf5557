// SPDX-License-Identifier: MIT
// `luxplan export-ifc`: a luminaire layout written into a copy of its IFC model
// (docs/ifc-export.md).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>

#include "commands.h"
#include "export_ifc.h"
#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/luminaire_file.h"
#include "model_options.h"
#include "report_outputs.h"

namespace luxplan::cli {

void checkIfcExport(const io::Project& project, const std::string& out) {
  if (io::inputKind(project.geometry) != io::InputKind::Ifc)
    throw Error(
        project.file.string(),
        "the IFC export needs an IFC model; this one's geometry is " + project.geometry.string());
  const std::filesystem::path target(out);
  if (io::inputKind(target) != io::InputKind::Ifc)
    throw Error(out, "the output must be an .ifc file");
  checkWritable(out);
}

void stageIfcExport(const io::Project& project, std::span<const Luminaire> luminaires,
                    const std::string& mounting, const std::string& out, io::AtomicOutputs& outputs,
                    bool quiet) {
  io::IfcExportSettings settings;
  settings.maintenanceFactor = project.settings.maintenanceFactor;
  settings.mounting = mounting;
  const io::IfcExportResult r =
      io::exportIfc(project.geometry, project.scene, luminaires, settings, out, outputs);
  if (!quiet)
    std::cout << fmt::format(
        "{}: {} light fixtures of {} type{} written into a copy of {} ({}, {} new entities){}\n",
        out, r.fixtures, r.types, r.types == 1 ? "" : "s", project.geometry.string(), r.schema,
        r.entities,
        r.replaced > 0 ? fmt::format("; the {} fixtures of an earlier export replaced", r.replaced)
                       : "");
}

namespace {

struct ExportOptions {
  std::string model;
  std::string luminaires;
  std::string out;
  std::string mounting = "SURFACE";
  ModelOptions modelOptions;
  bool quiet = false;
};

int run(const ExportOptions& options) {
  Diagnostics diagnostics;
  io::Project project =
      io::loadProject(options.model, loadOptionsOf(options.modelOptions), diagnostics);
  checkIfcExport(project, options.out);
  if (!options.luminaires.empty())
    project.scene.luminaires = io::readLuminaireFile(options.luminaires, diagnostics);
  if (project.scene.luminaires.empty())
    throw Error(
        options.model,
        "no luminaires to export: give --luminaires layout.json or list them in the project");
  for (const std::string& w : diagnostics.warnings) spdlog::warn("{}", w);
  io::AtomicOutputs outputs;
  stageIfcExport(project, project.scene.luminaires, options.mounting, options.out, outputs,
                 options.quiet);
  outputs.commit();
  return kExitOk;
}

}  // namespace

std::function<int()> addExportIfcCommand(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export-ifc",
                                     "Write a luminaire layout into a copy of its IFC model as "
                                     "light fixtures (with their photometry)");
  cmd->add_option("model", options->model,
                  "Model: .ifc, or a .luxplan.json project whose geometry is an IFC")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-l,--luminaires", options->luminaires,
                  "Luminaire layout JSON (default: the project's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out,
                  "The IFC file to write (the photometry files go beside it)")
      ->required();
  cmd->add_option("--mounting", options->mounting,
                  "Pset_LightFixtureTypeCommon.LightFixtureMountingType (default SURFACE)")
      ->check(CLI::IsMember({"CABLESPANNED", "FREESTANDING", "POLE_SIDE", "POLE_TOP", "RECESSED",
                             "SURFACE", "SUSPENDED", "TRACKMOUNTED", "OTHER", "NOTKNOWN"}));
  cmd->add_flag("-q,--quiet", options->quiet, "Print nothing but warnings and errors");
  addModelOptions(*cmd, options->modelOptions);
  return [options, cmd]() { return cmd->parsed() ? run(*options) : -1; };
}

}  // namespace luxplan::cli
