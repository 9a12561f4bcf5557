// SPDX-License-Identifier: MIT
#include "luxplan/core/setting.h"

namespace luxplan {

std::string_view settingName(Setting setting) {
  switch (setting) {
    case Setting::Lights:
      return "number of lights";
    case Setting::Method:
      return "design method";
    case Setting::WorkplaneHeight:
      return "work-plane height";
    case Setting::Storey:
      return "storey";
    case Setting::Rooms:
      return "rooms";
    case Setting::Photometry:
      return "photometry";
    case Setting::Spacing:
      return "candidate spacing";
    case Setting::Clearance:
      return "clearance";
    case Setting::Interreflections:
      return "interreflections";
  }
  LUXPLAN_CHECK_MSG(false, "a Setting without a name");
  return {};
}

}  // namespace luxplan
