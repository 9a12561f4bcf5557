// SPDX-License-Identifier: MIT
#include "flags.h"

namespace luxplan::cli {

std::string_view flagOf(Setting setting) {
  switch (setting) {
    case Setting::Lights:
      return "--lights";
    case Setting::Method:
      return "--method";
    case Setting::WorkplaneHeight:
      return "--workplane-height";
    case Setting::Storey:
      return "--storey";
    case Setting::Rooms:
      return "--rooms";
    case Setting::Photometry:
      return "--photometry";
    case Setting::Spacing:
      return "--spacing";
    case Setting::Clearance:
      return "--clearance";
    case Setting::Interreflections:
      return "--direct-only";
  }
  LUXPLAN_CHECK_MSG(false, "a Setting without a flag");
  return {};
}

}  // namespace luxplan::cli
