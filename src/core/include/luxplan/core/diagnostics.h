// SPDX-License-Identifier: MIT
// Warnings collected while reading input, shown by the CLI and the GUI.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace luxplan {

/// Non-fatal findings about the input ("cornell_box.obj:12: degenerate face skipped").
/// Each message names the file and the place, like an Error. A message already given is not
/// repeated (a design lays the rooms' grids out twice: for the operator and for its check).
struct Diagnostics {
  std::vector<std::string> warnings;
  void warn(std::string message) {
    if (std::find(warnings.begin(), warnings.end(), message) == warnings.end())
      warnings.push_back(std::move(message));
  }
};

}  // namespace luxplan
