// SPDX-License-Identifier: MIT
// How a model file is read (OBJ unit and up axis, IFC door leaves): the same options on every
// command that takes a SCENE.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "luxplan/core/diagnostics.h"
#include "luxplan/io/ifc_reader.h"
#include "luxplan/io/project.h"
#include "luxplan/study/room_selection.h"

namespace luxplan::cli {

struct ModelOptions {
  std::string unit;   ///< OBJ length unit: mm, cm, m, ft (empty: m, or the project's)
  std::string up;     ///< OBJ up axis: y or z (empty: y, or the project's)
  std::string doors;  ///< IFC door leaves: open (left out) or closed (empty: closed)
};

/// Adds --unit, --up and --doors to `command`.
void addModelOptions(CLI::App& command, ModelOptions& options);
/// The load options they give.
io::LoadOptions loadOptionsOf(const ModelOptions& options);

/// A model as `info` and `convert` read it and, for IFC, what the reader reports. An IFC is
/// read directly, so its own rooms are kept (no default room is made).
struct LoadedModel {
  Scene scene;
  io::IfcReport ifc;
  bool isIfc = false;
  Diagnostics diagnostics;
};
std::unique_ptr<LoadedModel> loadModel(const std::string& file, const ModelOptions& options);

/// Adds --storey and --rooms (a part of the building; comma-separated or repeated) to `command`.
void addPartOptions(CLI::App& command, study::RoomSelection& selection);

}  // namespace luxplan::cli
