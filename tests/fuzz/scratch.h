// SPDX-License-Identifier: MIT
// The per-process scratch directory the fuzz entries write their inputs to.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace luxplan::fuzz {

/// `<temp>/luxplan-fuzz-<pid>/model`: created on first use, removed (with its parent) at exit.
const std::filesystem::path& scratchDirectory();

/// Writes `bytes` to `name` in the scratch directory, replacing what an earlier input left
/// there; returns its path. Aborts when the file cannot be written (a harness fault, not a
/// finding about the reader).
std::filesystem::path writeScratch(const std::string& name, std::string_view bytes);

/// Copies the repository's small example files (data/studio, data/apartment, data/cornell_box
/// into the scratch directory, data/photometry into ../photometry), once per process, so an
/// input can name them as the shipped projects do. A missing data/ is not an error.
void provideExampleFiles();

}  // namespace luxplan::fuzz
