// SPDX-License-Identifier: MIT
// The Embree device every RayCaster builds its scene on, with Embree's error callback set:
// an error Embree reports from any call is a failed LUXPLAN_CHECK naming Embree's code and
// message (core/check.h), never a silent miss.
#pragma once

#include <embree3/rtcore.h>

namespace luxplan::transport::detail {

/// A new device (the caller releases it with rtcReleaseDevice) whose errors fail a check. A
/// device Embree cannot create (an unsupported CPU) fails a check too.
RTCDevice newEmbreeDevice();

/// Embree's name of an error code, in words ("invalid argument").
const char* embreeErrorName(RTCError code);

}  // namespace luxplan::transport::detail
