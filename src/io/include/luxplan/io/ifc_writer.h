// SPDX-License-Identifier: MIT
// A luminaire layout written back into the IFC model it was designed on, as light fixtures a
// BIM tool shows (docs/ifc-export.md).
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "luxplan/core/scene.h"
#include "luxplan/io/atomic_file.h"

namespace luxplan::io {

struct IfcExportSettings {
  double maintenanceFactor = 0.8;  ///< Pset_LightFixtureTypeCommon.MaintenanceFactor
  /// Pset_LightFixtureTypeCommon.LightFixtureMountingType: SURFACE, SUSPENDED, RECESSED, ...
  std::string mounting = "SURFACE";
};

struct IfcExportResult {
  std::string schema;        ///< "IFC4", "IFC2X3"
  std::size_t fixtures = 0;  ///< light fixtures written
  std::size_t types = 0;     ///< light fixture types written (one per photometry file)
  std::size_t replaced = 0;  ///< fixtures of an earlier luxplan export taken out
  std::size_t entities = 0;  ///< entity instances written
  std::vector<std::filesystem::path> photometry;  ///< photometry files copied next to the output
};

/// Stages in `outputs` a copy of the IFC file `model`, entity for entity, with `luminaires`
/// (positions in the scene's metres, as `scene` was read from `model`) added as light fixtures:
/// one IfcLightFixtureType per photometry file, one IfcLightFixture (IFC4) or IfcFlowTerminal
/// (IFC2X3) per luminaire, contained in its storey and referenced by its room; the photometry
/// files are staged next to `out`. Fixtures that an earlier export wrote are replaced. Throws
/// luxplan::Error (nothing staged) for a schema luxplan does not write, a luminaire below every
/// storey, a luminaire whose photometry is not a file.
IfcExportResult exportIfc(const std::filesystem::path& model, const Scene& scene,
                          std::span<const Luminaire> luminaires, const IfcExportSettings& settings,
                          const std::filesystem::path& out, AtomicOutputs& outputs);

/// `scene` (a floor plan, an OBJ, a project) as an IFC4 file's text: storeys, rooms as IfcSpace
/// (the footprint extruded to the room's height, ObjectType the room's type), and every source
/// element as IfcWall, IfcSlab, IfcCovering (ceilings), IfcDoor, IfcWindow, IfcFurniture or
/// IfcBuildingElementProxy by its surfaces' role, with its triangles (IfcTriangulatedFaceSet)
/// and its material. `date` goes into the header (ISO 8601).
std::string sceneIfc(const Scene& scene, const std::string& name, const std::string& fileName,
                     const std::string& date);

/// An IFC GlobalId (22 characters of IFC's base-64 alphabet, 128 bits) derived from `seed`.
std::string ifcGlobalId(const std::string& seed);

}  // namespace luxplan::io
