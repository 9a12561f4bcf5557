// SPDX-License-Identifier: MIT
// A study's input: the model (from OBJ, IFC, floor plan or a *.luxplan.json project), its rooms,
// luminaires and calculation settings.
#pragma once

#include <filesystem>
#include <optional>

#include "luxplan/compliance/settings.h"
#include "luxplan/core/diagnostics.h"
#include "luxplan/core/scene.h"
#include "luxplan/io/obj_reader.h"

namespace luxplan::io {

/// Which kind of file a path is, by its name.
enum class InputKind { Obj, Plan, Project, Ifc };
/// Throws luxplan::Error when the name matches no supported format.
InputKind inputKind(const std::filesystem::path& file);

/// Options the user gives on the command line for formats that carry no such information.
struct LoadOptions {
  std::optional<LengthUnit> unit;  ///< OBJ length unit (default m, or the project's)
  std::optional<bool> yUp;         ///< OBJ up axis (default y up, or the project's)
  bool openDoors = false;          ///< IFC: leave door leaves out (open doorways)
};

/// Everything a calculation needs.
struct Project {
  std::filesystem::path file;      ///< the file the user opened
  std::filesystem::path geometry;  ///< the geometry source (same as file for OBJ and plans)
  std::string name;
  Scene scene;
  compliance::Settings settings;
};

/// Opens an OBJ, an IFC, a floor plan (*.plan.json) or a project (*.luxplan.json). An OBJ (or
/// an IFC without IfcSpace) without a project gets one room over its floor faces and a warning
/// that says how to declare rooms.
Project loadProject(const std::filesystem::path& file, const LoadOptions& options,
                    Diagnostics& diagnostics);

/// Refuses (luxplan::Error naming `model`) a scene larger than any building or far from the
/// origin (limits::kModelExtentM, limits::kCoordinateM): a unit or coordinate error in its file,
/// which meshing and ray casting would otherwise turn into an out-of-memory or an Embree abort.
/// loadProject() checks every model it opens.
void checkModelSize(const Scene& scene, const std::filesystem::path& model);

/// Adds one room covering the floor faces' bounding rectangle to a scene that has none, and
/// assigns every face to it.
void addDefaultRoom(Scene& scene, const std::string& name);

}  // namespace luxplan::io
