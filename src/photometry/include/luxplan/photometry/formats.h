// SPDX-License-Identifier: MIT
// The photometry file formats luxplan reads, in one table: readFile() dispatches on it, and the
// CLI's help, the GUI's file dialogs and the error for an unknown extension are made from it.
// A new format is its reader and one row in formats.cpp.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {

/// One format: a name for people, its file extensions and its reader.
struct Format {
  const char* name;                         ///< "IES LM-63", "EULUMDAT"
  std::span<const char* const> extensions;  ///< lower case, with the dot: ".ies"
  Photometry (*read)(const std::filesystem::path& file);
};

/// Every format, in the order help texts list them.
std::span<const Format> formats();

/// The format whose extension `file` has (case-insensitive), or nullptr.
const Format* formatOf(const std::filesystem::path& file);

/// The extensions for a sentence: ".ies or .ldt".
std::string extensionsInWords();

/// The formats' names for a sentence: "IES LM-63 or EULUMDAT".
std::string namesInWords();

/// A Qt file-dialog filter: "Photometry (*.ies *.IES *.ldt *.LDT)".
std::string fileDialogFilter();

}  // namespace luxplan::photometry
