// SPDX-License-Identifier: MIT
// The CLI's subcommands: each registers its options on the app and runs when chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace luxplan::cli {

/// Exit codes, documented in --help.
enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,
  kExitBadInput = 2,
  kExitNonCompliant = 3,  ///< analyze/design finished, but at least one room fails its requirements
  kExitIo = 4,            ///< a read or a write failed (luxplan::IoError: permission, disk full)
};

/// Registers `analyze`; the returned function runs it and returns the exit code.
std::function<int()> addAnalyzeCommand(CLI::App& app);
/// Registers `luminaire`.
std::function<int()> addLuminaireCommand(CLI::App& app);
/// Registers `operator`.
std::function<int()> addOperatorCommand(CLI::App& app);
/// Registers `design`.
std::function<int()> addDesignCommand(CLI::App& app);
/// Registers `info` (what a model file holds).
std::function<int()> addInfoCommand(CLI::App& app);
/// Registers `convert` (a model to OBJ + MTL).
std::function<int()> addConvertCommand(CLI::App& app);
/// Registers `export-ifc` (a layout into a copy of its IFC model).
std::function<int()> addExportIfcCommand(CLI::App& app);

}  // namespace luxplan::cli
