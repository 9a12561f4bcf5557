// SPDX-License-Identifier: MIT
// The bare-Embree baseline of the ray-throughput benchmarks: the scene's triangles in an Embree 3
// scene and rtcOccluded1 in a TBB loop, with none of luxplan's wrapping.
#pragma once

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "luxplan/core/scene.h"
#include "luxplan/transport/ray_caster.h"

namespace luxplan::bench {

// The segment from → to as an Embree ray, its ends pulled in as RayCaster does.
inline RTCRay segmentRay(const Vec3& from, const Vec3& to) {
  const Vec3 d = to - from;
  const double r = d.norm();
  RTCRay ray{};
  ray.org_x = static_cast<float>(from.x());
  ray.org_y = static_cast<float>(from.y());
  ray.org_z = static_cast<float>(from.z());
  ray.dir_x = static_cast<float>(d.x() / r);
  ray.dir_y = static_cast<float>(d.y() / r);
  ray.dir_z = static_cast<float>(d.z() / r);
  ray.tnear = static_cast<float>(transport::RayCaster::kEndOffset);
  ray.tfar = static_cast<float>(r - transport::RayCaster::kEndOffset);
  ray.mask = ~0u;
  return ray;
}

struct BareEmbree {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = rtcNewScene(device);
  explicit BareEmbree(const Scene& s) {
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), s.vertices().size()));
    for (std::size_t i = 0; i < s.vertices().size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(s.vertices()[i][k]);
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), s.triangleCount()));
    for (std::size_t i = 0; i < s.triangleCount(); ++i)
      for (int k = 0; k < 3; ++k) t[3 * i + k] = s.triangles()[i][static_cast<std::size_t>(k)];
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
  }
  ~BareEmbree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  // Occlusion of precomputed rays; returns the number blocked.
  std::size_t run(const std::vector<RTCRay>& rays) const {
    std::vector<std::uint8_t> blocked(rays.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& range) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        RTCRay ray = rays[i];
        rtcOccluded1(scene, &context, &ray);
        blocked[i] = ray.tfar < 0;
      }
    });
    return static_cast<std::size_t>(std::count(blocked.begin(), blocked.end(), 1));
  }
};

}  // namespace luxplan::bench
