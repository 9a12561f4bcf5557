// SPDX-License-Identifier: MIT
// The flag by which the CLI's user sets each of the libraries' settings (luxplan/core/setting.h):
// the one place where a library's SettingError meets a flag's name.
#pragma once

#include <string_view>

#include "luxplan/core/setting.h"

namespace luxplan::cli {

/// "--lights" for Setting::Lights; Setting::Interreflections is "--direct-only" (its opposite).
std::string_view flagOf(Setting setting);

}  // namespace luxplan::cli
