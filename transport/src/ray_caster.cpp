// SPDX-License-Identifier: MIT
#include "luxplan/transport/ray_caster.h"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "luxplan/core/error.h"

namespace luxplan::transport {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::size_t triangles = 0;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  bool occluded(const Vec3& from, const Vec3& to) const {
    const Vec3 d = to - from;
    const double length = d.norm();
    if (length <= 2 * kEndOffset) return false;
    return occluded(from, Vec3(d / length), length);
  }

  bool occluded(const Vec3& from, const Vec3& direction, double length) const {
    if (length <= 2 * kEndOffset) return false;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray;
    ray.org_x = static_cast<float>(from.x());
    ray.org_y = static_cast<float>(from.y());
    ray.org_z = static_cast<float>(from.z());
    ray.dir_x = static_cast<float>(direction.x());
    ray.dir_y = static_cast<float>(direction.y());
    ray.dir_z = static_cast<float>(direction.z());
    // Embree works in float: keep the end offsets above float resolution at building scale.
    const double offset = std::max(kEndOffset, 1e-6 * from.cwiseAbs().maxCoeff());
    ray.tnear = static_cast<float>(offset);
    ray.tfar = static_cast<float>(length - offset);
    ray.time = 0;
    ray.mask = std::numeric_limits<unsigned>::max();
    ray.id = 0;
    ray.flags = 0;
    if (ray.tfar <= ray.tnear) return false;
    rtcOccluded1(scene, &context, &ray);
    return ray.tfar < 0;  // Embree sets tfar to −inf on a hit
  }
};

RayCaster::RayCaster(const Scene& scene) : m_impl(std::make_unique<Impl>()) {
  m_impl->device = rtcNewDevice(nullptr);
  if (!m_impl->device) throw std::runtime_error("Embree: cannot create a device");
  m_impl->scene = rtcNewScene(m_impl->device);
  rtcSetSceneBuildQuality(m_impl->scene, RTC_BUILD_QUALITY_HIGH);
  m_impl->triangles = scene.triangleCount();
  if (m_impl->triangles > 0) {
    RTCGeometry geometry = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), scene.vertices().size()));
    for (std::size_t i = 0; i < scene.vertices().size(); ++i)
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = static_cast<float>(scene.vertices()[i][k]);
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m_impl->triangles));
    for (std::size_t t = 0; t < m_impl->triangles; ++t)
      for (int k = 0; k < 3; ++k) indices[3 * t + k] = scene.triangles()[t][static_cast<std::size_t>(k)];
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(m_impl->scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(m_impl->scene);
  if (rtcGetDeviceError(m_impl->device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: scene build failed");
}

RayCaster::~RayCaster() = default;

bool RayCaster::occluded(const Vec3& from, const Vec3& to) const { return m_impl->occluded(from, to); }

bool RayCaster::occluded(const Vec3& origin, const Vec3& direction, double length) const {
  return m_impl->occluded(origin, direction, length);
}

void RayCaster::occluded(std::span<const Segment> segments, std::span<std::uint8_t> blocked) const {
  LUXPLAN_CHECK(segments.size() == blocked.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segments.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        blocked[i] = m_impl->occluded(segments[i].from, segments[i].to) ? 1 : 0;
                    });
}

std::optional<Hit> RayCaster::firstHit(const Vec3& origin, const Vec3& direction, double maxDistance) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray.org_x = static_cast<float>(origin.x());
  query.ray.org_y = static_cast<float>(origin.y());
  query.ray.org_z = static_cast<float>(origin.z());
  query.ray.dir_x = static_cast<float>(direction.x());
  query.ray.dir_y = static_cast<float>(direction.y());
  query.ray.dir_z = static_cast<float>(direction.z());
  query.ray.tnear = static_cast<float>(kEndOffset);
  query.ray.tfar = std::isinf(maxDistance) ? std::numeric_limits<float>::infinity() : static_cast<float>(maxDistance);
  query.ray.mask = std::numeric_limits<unsigned>::max();
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(m_impl->scene, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return Hit{query.ray.tfar, query.hit.primID};
}

std::size_t RayCaster::triangleCount() const { return m_impl->triangles; }

}  // namespace luxplan::transport
