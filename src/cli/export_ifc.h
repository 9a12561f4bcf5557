// SPDX-License-Identifier: MIT
// The IFC export shared by `export-ifc` and `design --out-ifc`.
#pragma once

#include <span>
#include <string>

#include "luxplan/io/atomic_file.h"
#include "luxplan/io/ifc_writer.h"
#include "luxplan/io/project.h"

namespace luxplan::cli {

/// Refuses, before any work, an export that cannot be written: a model that is not an IFC, an
/// output that is not .ifc or whose directory does not exist.
void checkIfcExport(const io::Project& project, const std::string& out);

/// Stages `luminaires` written into a copy of the project's IFC (io::exportIfc) and says what it
/// wrote.
void stageIfcExport(const io::Project& project, std::span<const Luminaire> luminaires,
                    const std::string& mounting, const std::string& out, io::AtomicOutputs& outputs,
                    bool quiet);

}  // namespace luxplan::cli
