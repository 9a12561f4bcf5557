// SPDX-License-Identifier: MIT
// Warnings collected while reading input, shown by the CLI and the GUI.
#pragma once

#include <string>
#include <vector>

namespace luxplan {

/// Non-fatal findings about the input ("cornell_box.obj:12: degenerate face skipped").
/// Each message names the file and the place, like an Error.
struct Diagnostics {
  std::vector<std::string> warnings;
  void warn(std::string message) { warnings.push_back(std::move(message)); }
};

}  // namespace luxplan
