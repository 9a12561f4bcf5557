// SPDX-License-Identifier: MIT
// The device the ray caster builds on reports Embree's errors as failed checks: a call Embree
// refuses ends the process with status 1 and a message naming Embree's code, not a silent miss.
#include "embree_device.h"

#include <gtest/gtest.h>

#include "../check_failure.h"

namespace luxplan::transport::detail {
namespace {

TEST(EmbreeDevice, AnErrorEmbreeReportsIsAFailedCheck) {
  // A geometry type Embree does not have: rtcNewGeometry reports it (as RTC_ERROR_UNKNOWN,
  // "invalid geometry type", measured with Debian's Embree 3.13).
  EXPECT_DEATH(
      {
        RTCDevice device = newEmbreeDevice();
        rtcNewGeometry(device, static_cast<RTCGeometryType>(12345));
      },
      std::string(luxplan::testing::kCheckFailed) +
          ".*Embree: unknown error: invalid geometry type");
  // Without an error the device is an ordinary one.
  RTCDevice device = newEmbreeDevice();
  ASSERT_NE(device, nullptr);
  RTCGeometry triangles = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  EXPECT_NE(triangles, nullptr);
  EXPECT_EQ(rtcGetDeviceError(device), RTC_ERROR_NONE);
  rtcReleaseGeometry(triangles);
  rtcReleaseDevice(device);
}

TEST(EmbreeDevice, ErrorCodesHaveNames) {
  EXPECT_STREQ(embreeErrorName(RTC_ERROR_INVALID_ARGUMENT), "invalid argument");
  EXPECT_STREQ(embreeErrorName(RTC_ERROR_OUT_OF_MEMORY), "out of memory");
  EXPECT_STREQ(embreeErrorName(static_cast<RTCError>(99)), "unknown error");
}

}  // namespace
}  // namespace luxplan::transport::detail
