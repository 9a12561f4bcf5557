// SPDX-License-Identifier: MIT
#include "luxplan/transport/ray_caster.h"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "embree_device.h"
#include "luxplan/core/error.h"

namespace luxplan::transport {
namespace {

Vec3 closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 == 0) return a;
  return a + std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) * ab;
}

// The point of triangle abc nearest to p: Ericson, Real-Time Collision Detection (2005), 5.1.5,
// which finds the Voronoi region of p (a vertex, an edge or the face) from barycentric terms.
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  // The face-region branch divides by |ab × ac|²; a sliver or collinear triangle is its edges.
  if (ab.cross(ac).squaredNorm() <= 1e-24 * ab.squaredNorm() * ac.squaredNorm()) {
    const Vec3 candidates[] = {closestPointOnSegment(p, a, b), closestPointOnSegment(p, b, c),
                               closestPointOnSegment(p, c, a)};
    const Vec3* nearest = &candidates[0];
    for (const Vec3& q : candidates)
      if ((q - p).squaredNorm() < (*nearest - p).squaredNorm()) nearest = &q;
    return *nearest;
  }
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denominator = 1 / (va + vb + vc);
  return a + vb * denominator * ab + vc * denominator * ac;
}

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::size_t triangles = 0;
  // Double-precision copies for exact distances: Embree holds the triangles in float.
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> indices;

  // One surfaceWithin() call: its query point and radius, and whether a triangle was found.
  struct ProximityQuery {
    const Impl* impl;
    Vec3 point;
    double radius2;
    bool found;
  };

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

  // Segments traced eight at a time (rtcOccluded8): a link's rays run between two nodes, and
  // coherent rays share the traversal.
  void occludedBatch(std::span<const Segment> segments, std::span<std::uint8_t> blocked) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (std::size_t base = 0; base < segments.size(); base += 8) {
      RTCRay8 ray;
      alignas(32) int valid[8];
      const std::size_t n = std::min<std::size_t>(8, segments.size() - base);
      for (std::size_t k = 0; k < 8; ++k) {
        valid[k] = 0;
        if (k >= n) continue;
        const Segment& seg = segments[base + k];
        const Vec3 d = seg.to - seg.from;
        const double length = d.norm();
        const double offset = std::max(kEndOffset, 1e-6 * seg.from.cwiseAbs().maxCoeff());
        const float tnear = static_cast<float>(offset), tfar = static_cast<float>(length - offset);
        if (length <= 2 * kEndOffset || tfar <= tnear) continue;
        const Vec3 dir = d / length;
        ray.org_x[k] = static_cast<float>(seg.from.x());
        ray.org_y[k] = static_cast<float>(seg.from.y());
        ray.org_z[k] = static_cast<float>(seg.from.z());
        ray.dir_x[k] = static_cast<float>(dir.x());
        ray.dir_y[k] = static_cast<float>(dir.y());
        ray.dir_z[k] = static_cast<float>(dir.z());
        ray.tnear[k] = tnear;
        ray.tfar[k] = tfar;
        ray.time[k] = 0;
        ray.mask[k] = std::numeric_limits<unsigned>::max();
        ray.id[k] = 0;
        ray.flags[k] = 0;
        valid[k] = -1;
      }
      rtcOccluded8(valid, scene, &context, &ray);
      for (std::size_t k = 0; k < n; ++k)
        blocked[base + k] = valid[k] != 0 && ray.tfar[k] < 0 ? 1 : 0;
    }
  }

  // Called by rtcPointQuery for each triangle whose bounds reach the query sphere.
  static bool testTriangle(RTCPointQueryFunctionArguments* args) {
    auto& query = *static_cast<ProximityQuery*>(args->userPtr);
    if (query.found) return false;
    const auto& t = query.impl->indices[args->primID];
    const std::vector<Vec3>& v = query.impl->vertices;
    const Vec3 nearest = closestPointOnTriangle(query.point, v[t[0]], v[t[1]], v[t[2]]);
    if ((nearest - query.point).squaredNorm() > query.radius2) return false;
    // Embree has no early exit: a zero radius prunes every node that does not hold the point.
    query.found = true;
    args->query->radius = 0;
    return true;  // the radius changed
  }

  bool surfaceWithin(const Vec3& point, double radius) const {
    ProximityQuery state{this, point, radius * radius, false};
    // Embree culls with float bounds of float vertices: widen its sphere so that no triangle
    // within `radius` in double precision is culled; testTriangle() applies the exact radius.
    const double margin =
        std::max(kEndOffset, 1e-6 * std::max(radius, point.cwiseAbs().maxCoeff()));
    RTCPointQuery query;
    query.x = static_cast<float>(point.x());
    query.y = static_cast<float>(point.y());
    query.z = static_cast<float>(point.z());
    query.time = 0;
    query.radius = static_cast<float>(radius + margin);
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(scene, &query, &context, &testTriangle, &state);
    return state.found;
  }
};

RayCaster::RayCaster(const Scene& scene) : m_impl(std::make_unique<Impl>()) {
  m_impl->device = detail::newEmbreeDevice();  // Embree's errors fail a check
  m_impl->scene = rtcNewScene(m_impl->device);
  rtcSetSceneBuildQuality(m_impl->scene, RTC_BUILD_QUALITY_HIGH);
  m_impl->triangles = scene.triangleCount();
  m_impl->vertices = scene.vertices();
  m_impl->indices = scene.triangles();
  if (m_impl->triangles > 0) {
    RTCGeometry geometry = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), scene.vertices().size()));
    for (std::size_t i = 0; i < scene.vertices().size(); ++i)
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = static_cast<float>(scene.vertices()[i][k]);
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), m_impl->triangles));
    for (std::size_t t = 0; t < m_impl->triangles; ++t)
      for (int k = 0; k < 3; ++k)
        indices[3 * t + k] = scene.triangles()[t][static_cast<std::size_t>(k)];
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(m_impl->scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(m_impl->scene);  // a failed build fails the device's check
}

RayCaster::~RayCaster() = default;

bool RayCaster::occluded(const Vec3& from, const Vec3& to) const {
  return m_impl->occluded(from, to);
}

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

void RayCaster::occludedBatch(std::span<const Segment> segments,
                              std::span<std::uint8_t> blocked) const {
  LUXPLAN_CHECK(segments.size() == blocked.size());
  m_impl->occludedBatch(segments, blocked);
}

std::optional<Hit> RayCaster::firstHit(const Vec3& origin, const Vec3& direction,
                                       double maxDistance) const {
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
  query.ray.tfar = std::isinf(maxDistance) ? std::numeric_limits<float>::infinity()
                                           : static_cast<float>(maxDistance);
  query.ray.mask = std::numeric_limits<unsigned>::max();
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(m_impl->scene, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return Hit{query.ray.tfar, query.hit.primID};
}

bool RayCaster::surfaceWithin(const Vec3& point, double radius) const {
  LUXPLAN_CHECK(radius >= 0);
  return m_impl->surfaceWithin(point, radius);
}

std::size_t RayCaster::triangleCount() const { return m_impl->triangles; }

}  // namespace luxplan::transport
