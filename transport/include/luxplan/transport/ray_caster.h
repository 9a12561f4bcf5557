// SPDX-License-Identifier: MIT
// Visibility queries against the scene's triangles. Embree stays behind this header.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>

#include "luxplan/core/scene.h"

namespace luxplan::transport {

/// A segment whose interior is tested for occlusion; lengths in m.
struct Segment {
  Vec3 from;
  Vec3 to;
};

/// The first surface a ray meets.
struct Hit {
  double distance = 0;         ///< along the unit direction, m
  std::uint32_t triangle = 0;  ///< index into Scene::triangles()
};

/// An Embree 3 scene of all triangles of a Scene (built once, then read-only and thread-safe).
class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// True when a triangle blocks the open segment from `from` to `to`. The ends are pulled in by
  /// a small relative offset so that a point on a surface does not shadow itself.
  bool occluded(const Vec3& from, const Vec3& to) const;
  /// occluded() for the segment from `origin` along the unit `direction` for `length` m, when
  /// the caller has the direction already.
  bool occluded(const Vec3& origin, const Vec3& direction, double length) const;
  /// occluded() for many segments at once, in parallel; `blocked[i]` = 1 when segment i is blocked.
  void occluded(std::span<const Segment> segments, std::span<std::uint8_t> blocked) const;

  /// occluded() for a few coherent segments (the rays of one link) on the calling thread,
  /// traced as packets; `blocked[i]` = 1 when segment i is blocked.
  void occludedBatch(std::span<const Segment> segments, std::span<std::uint8_t> blocked) const;

  /// The nearest triangle hit by the ray from `origin` along the unit `direction`, up to
  /// `maxDistance` m; nullopt when nothing is hit.
  std::optional<Hit> firstHit(const Vec3& origin, const Vec3& direction,
                              double maxDistance = std::numeric_limits<double>::infinity()) const;

  /// True when some triangle has a point within `radius` m (distance ≤ radius) of `point`; the
  /// distance is exact (closest point on each nearby triangle, in double precision). `radius`
  /// must be ≥ 0. Safe to call from many threads at once.
  bool surfaceWithin(const Vec3& point, double radius) const;

  /// Distance offset applied at both ends of every segment, m.
  static constexpr double kEndOffset = 1e-5;

  std::size_t triangleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace luxplan::transport
