// SPDX-License-Identifier: MIT
#include "embree_device.h"

#include <string>

#include "luxplan/core/check.h"

namespace luxplan::transport::detail {
namespace {

// Embree reports every failure of any call (a build that ran out of memory, an invalid argument
// inside a traversal) here, on the thread that made the call. luxplan never passes Embree what
// it could refuse, so each is a broken invariant: the check names Embree's code and message.
void embreeError(void* /*userPtr*/, RTCError code, const char* message) {
  LUXPLAN_CHECK_MSG(code == RTC_ERROR_NONE, std::string("Embree: ") + embreeErrorName(code) + ": " +
                                                (message != nullptr ? message : ""));
}

}  // namespace

const char* embreeErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unknown error";
}

RTCDevice newEmbreeDevice() {
  RTCDevice device = rtcNewDevice(nullptr);
  LUXPLAN_CHECK_MSG(device != nullptr, std::string("Embree: cannot create a device: ") +
                                           embreeErrorName(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(device, &embreeError, nullptr);
  return device;
}

}  // namespace luxplan::transport::detail
