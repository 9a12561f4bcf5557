// SPDX-License-Identifier: MIT
// Fuzz entry points, one per reader. Each hands the bytes to the reader the way a user's file
// would reach it (a file with the right extension in a per-process scratch directory), and
// catches luxplan::Error only: bad input is reported that way by design. Anything else that
// leaves a reader (another exception, an abort, a signal, a sanitizer report) is a defect.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace luxplan::fuzz {

/// One fuzz entry: reads `size` bytes at `data`; returns 0 (libFuzzer's convention).
using Entry = int (*)(const std::uint8_t* data, std::size_t size);

/// IES LM-63 photometry (fuzz.ies), then its summary and a few intensities.
int fuzzIes(const std::uint8_t* data, std::size_t size);
/// EULUMDAT photometry (fuzz.ldt), then its summary and a few intensities.
int fuzzLdt(const std::uint8_t* data, std::size_t size);
/// Wavefront OBJ (fuzz.obj). The bytes after the first kMtlSeparator go to fuzz.mtl beside it
/// (an OBJ that says `mtllib fuzz.mtl` reads them); without a separator fuzz.mtl is empty.
int fuzzObj(const std::uint8_t* data, std::size_t size);
/// Floor plan (fuzz.plan.json); the repository's data/ files lie beside it for OBJ furniture.
int fuzzPlan(const std::uint8_t* data, std::size_t size);
/// Project (fuzz.luxplan.json) through loadProject(); the repository's studio, apartment and
/// Cornell box files lie beside it (and data/photometry one level up), so a project can name them.
int fuzzProject(const std::uint8_t* data, std::size_t size);
/// Luminaire layout (fuzz.luminaires.json), beside the same files as fuzzProject.
int fuzzLuminaires(const std::uint8_t* data, std::size_t size);
/// The STEP physical-file parser alone (in memory), then every instance's arguments decoded.
int fuzzStep(const std::uint8_t* data, std::size_t size);
/// The whole IFC reader (fuzz.ifc) to a scene, with its report.
int fuzzIfc(const std::uint8_t* data, std::size_t size);

/// Where fuzzObj splits its input into the OBJ and the MTL (an OBJ comment line).
inline constexpr std::string_view kMtlSeparator = "#luxplan-fuzz-mtl\n";

/// A target's name (as tools/fuzz.sh and tests/fuzz/corpus/<name>/ spell it) and entry.
struct Target {
  const char* name;
  Entry entry;
};

/// The targets of the readers in luxplan::core.
std::span<const Target> coreTargets();

}  // namespace luxplan::fuzz
