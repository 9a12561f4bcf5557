// SPDX-License-Identifier: MIT
// The settings a user chooses, as the libraries name them. Each front end says how its user
// sets one: the CLI by its flag (src/cli/flags.cpp), the GUI by its field. A library that refuses
// a setting's value throws SettingError and names no flag, so the same message reads right in
// the CLI, the GUI and a test.
#pragma once

#include <string>
#include <string_view>

#include "luxplan/core/error.h"

namespace luxplan {

enum class Setting {
  Lights,           ///< the number of lights to place, or the automatic count
  Method,           ///< the design method
  WorkplaneHeight,  ///< the work plane's height above the floor
  Storey,           ///< the storeys a study takes
  Rooms,            ///< the rooms a study takes
  Photometry,       ///< the luminaire's photometry file
  Spacing,          ///< the candidate cells' spacing
  Clearance,        ///< the candidate cells' clearance from surfaces
  Interreflections  ///< whether the light between surfaces is computed (off: direct light only)
};

/// The setting in words, as a message names it: "number of lights", "work-plane height".
std::string_view settingName(Setting setting);

/// A setting's value the library cannot use. what() reads "number of lights: must be 1 to
/// 1000"; a front end that has its own name for the setting (a flag) composes from setting()
/// and message().
class SettingError : public Error {
 public:
  SettingError(Setting setting, std::string message)
      : Error(std::string(settingName(setting)), std::move(message)), m_setting(setting) {}
  Setting setting() const { return m_setting; }

 private:
  Setting m_setting;
};

}  // namespace luxplan
