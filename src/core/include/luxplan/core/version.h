// SPDX-License-Identifier: MIT
// The program's version, as the project's CMake declares it.
#pragma once

namespace luxplan {

/// "MAJOR.MINOR.PATCH" of this build (written into JSON outputs, reports and IFC headers). One
/// source file knows it, so a version bump rebuilds that file alone.
const char* version();

}  // namespace luxplan
