// SPDX-License-Identifier: MIT
// The dense reference radiosity solver: brute force on purpose, so that it shares nothing with
// the hierarchical solver but the patch mesh and the ray caster (its point-to-triangle form
// factor is its own, too).
#include "luxplan/transport/reference_radiosity.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "luxplan/core/error.h"

namespace luxplan::transport {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;
// Points on surfaces are lifted this far along their normal before a ray leaves them, m.
constexpr double kSurfaceLift = 1e-4;
// Finer sample levels that near pairs (and patches near a point) may take beyond the base level.
constexpr int kExtraLevels = 2;
// A patch is near when the gap to it is below this many sample spacings.
constexpr double kNearSpacings = 3.0;
// Pairs whose gap is below this many patch radii take the closed-form point-to-triangle factor.
constexpr double kClosedFormRadii = 4.0;

// log4(n) when n is a power of 4 (≥ 4), else −1.
int powerOfFour(int n) {
  if (n < 4) return -1;
  int level = 0;
  for (int m = n; m > 1; m /= 4) {
    if (m % 4 != 0) return -1;
    ++level;
  }
  return level;
}

// Centroids of the 4^level congruent sub-triangles of midpoint subdivision, in recursive
// order (neighbouring indices are neighbouring sub-triangles), appended to `out`.
void appendSubTriangleCentroids(const std::array<Vec3, 3>& t, int level, std::vector<Vec3>& out) {
  if (level == 0) {
    out.push_back((t[0] + t[1] + t[2]) / 3);
    return;
  }
  const Vec3 ab = (t[0] + t[1]) / 2, bc = (t[1] + t[2]) / 2, ca = (t[2] + t[0]) / 2;
  appendSubTriangleCentroids({t[0], ab, ca}, level - 1, out);
  appendSubTriangleCentroids({ab, t[1], bc}, level - 1, out);
  appendSubTriangleCentroids({ca, bc, t[2]}, level - 1, out);
  appendSubTriangleCentroids({ab, bc, ca}, level - 1, out);
}

void subTriangleCentroids(const std::array<Vec3, 3>& t, int level, std::vector<Vec3>& out) {
  out.clear();
  appendSubTriangleCentroids(t, level, out);
}

struct Geometry {
  std::array<Vec3, 3> corners;
  Vec3 normal;
  Vec3 centroid;
  double area = 0;
  double radius = 0;  // largest distance of a corner from the centroid, m
};

std::vector<Geometry> patchGeometry(const PatchMesh& mesh) {
  std::vector<Geometry> patches(mesh.patchCount());
  for (std::size_t p = 0; p < patches.size(); ++p) {
    Geometry& g = patches[p];
    for (std::size_t k = 0; k < 3; ++k) g.corners[k] = mesh.vertices[mesh.triangles[p][k]];
    g.normal = mesh.normal(p);
    g.centroid = mesh.centroid(p);
    g.area = mesh.area(p);
    for (const Vec3& c : g.corners) g.radius = std::max(g.radius, (c - g.centroid).norm());
  }
  return patches;
}

// Sample points of every patch at one level (4^level per patch, patch-major), m.
std::vector<Vec3> patchSamples(const std::vector<Geometry>& patches, int level) {
  std::vector<Vec3> points, one;
  points.reserve(patches.size() << (2 * level));
  for (const Geometry& g : patches) {
    subTriangleCentroids(g.corners, level, one);
    points.insert(points.end(), one.begin(), one.end());
  }
  return points;
}

// True when some corner of the patch lies strictly in front of the plane through `point`.
bool patchInFront(const Geometry& patch, const Vec3& normal, const Vec3& point) {
  for (const Vec3& c : patch.corners)
    if (normal.dot(c - point) > 1e-9) return true;
  return false;
}

// Unoccluded form factor from the differential area (x, n) to the triangle, by Lambert's
// contour integral F = |Σ_e θ_e n·(u_e × u_e+1)/|u_e × u_e+1|| / 2π over the part of the
// triangle in front of the plane of n (Sutherland–Hodgman clip). Exact where a sampled kernel
// is singular: the singularity of 1/r² at a shared edge is integrated in closed form.
double pointToTriangle(const Vec3& x, const Vec3& n, const std::array<Vec3, 3>& t) {
  std::array<Vec3, 4> polygon;
  std::size_t count = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec3& a = t[k];
    const Vec3& b = t[(k + 1) % 3];
    const double ha = n.dot(a - x), hb = n.dot(b - x);
    if (ha >= 0) polygon[count++] = a;
    if ((ha >= 0) != (hb >= 0)) polygon[count++] = a + (ha / (ha - hb)) * (b - a);
  }
  if (count < 3) return 0;
  double sum = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3 u = polygon[k] - x, v = polygon[(k + 1) % count] - x;
    const Vec3 c = u.cross(v);
    const double s = c.norm();
    if (s <= 0) continue;
    sum += std::atan2(s, u.dot(v)) * n.dot(c) / s;
  }
  return std::abs(sum) / (2 * kPi);
}

// Which of `count` inner samples the k-th outer sample aims its ray at: σ(k) = (stride k + 1)
// mod count, the stride near the golden section of count and odd so that σ is a permutation;
// it spreads the rays over the inner patch instead of pairing neighbours with neighbours.
std::size_t partner(std::size_t k, std::size_t count) {
  const std::size_t stride = static_cast<std::size_t>(0.618 * static_cast<double>(count)) | 1u;
  return (stride * k + 1) % count;
}

struct Transfer {
  double formFactor = 0;  // F_ij, the mean over the outer samples of V F(x → j)
  std::uint32_t rays = 0, blocked = 0;
};

// F from patch i (samples xs) to patch j (ray targets ys): the mean over the outer samples of
// V F(x → j), one ray from each to a paired sample of j. Near pairs (`exact`) take F(x → j) in
// closed form; far ones the point kernel A_j cos cos / (π r²) at the paired sample, which is
// within (R/r)² of it and much cheaper than three atan2.
Transfer pairTransfer(const RayCaster& caster, const Vec3* xs, std::size_t outer,
                      const Geometry& pi, const Vec3* ys, std::size_t inner, const Geometry& pj,
                      bool exact) {
  Transfer t;
  double sum = 0;
  for (std::size_t k = 0; k < outer; ++k) {
    const Vec3& x = xs[k];
    if (pj.normal.dot(x - pj.centroid) <= 1e-9) continue;  // x sees j's back
    const double f = exact ? pointToTriangle(x, pi.normal, pj.corners) : 1.0;
    if (f <= 0) continue;
    // The first paired sample of j that x can see at all is the ray's target.
    for (std::size_t m = 0; m < inner; ++m) {
      const Vec3& y = ys[partner(k + m, inner)];
      const Vec3 d = y - x;
      const double r2 = d.squaredNorm();
      const double cosX = pi.normal.dot(d), cosY = -pj.normal.dot(d);
      if (cosX <= 0 || cosY <= 0) continue;
      ++t.rays;
      if (caster.occluded(x + kSurfaceLift * pi.normal, y + kSurfaceLift * pj.normal))
        ++t.blocked;
      else
        sum += exact ? f : pj.area * cosX * cosY / (kPi * r2 * r2);
      break;
    }
  }
  t.formFactor = sum / static_cast<double>(outer);
  return t;
}

}  // namespace

ReferenceCost referenceCost(std::size_t patches, int pairsPerPatchPair) {
  ReferenceCost cost;
  const auto n = static_cast<std::uint64_t>(patches);
  cost.pairs = n > 0 ? n * (n - 1) / 2 : 0;
  cost.maxRays = cost.pairs * static_cast<std::uint64_t>(std::max(0, pairsPerPatchPair));
  cost.matrixBytes = n * n * sizeof(double);
  return cost;
}

ReferenceRadiosity::ReferenceRadiosity(const PatchMesh& mesh, const RayCaster& caster,
                                       int pairsPerPatchPair, Progress& progress)
    : m_mesh(&mesh), m_caster(&caster), m_patches(mesh.patchCount()) {
  if (m_patches > kMaxPatches)
    throw Error("reference radiosity", std::to_string(m_patches) +
                                           " patches exceed the dense solver's limit of " +
                                           std::to_string(kMaxPatches));
  const auto start = Clock::now();
  const int baseLevel = powerOfFour(pairsPerPatchPair);
  LUXPLAN_CHECK_MSG(baseLevel >= 0, "reference radiosity: " + std::to_string(pairsPerPatchPair) +
                                        " point pairs per patch pair is not a power of 4");
  const std::vector<Geometry> patches = patchGeometry(mesh);
  const std::vector<Vec3> points = patchSamples(patches, baseLevel);
  const std::size_t baseSamples = std::size_t{1} << (2 * baseLevel);

  m_formFactors.assign(m_patches * m_patches, 0.0);
  tbb::combinable<std::uint64_t> rayCount([] { return std::uint64_t{0}; });
  std::atomic<std::size_t> rowsDone{0};
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, m_patches, 1),
      [&](const tbb::blocked_range<std::size_t>& rows) {
        progress.check();
        std::uint64_t& localRays = rayCount.local();
        std::vector<Vec3> fine;
        for (std::size_t i = rows.begin(); i != rows.end(); ++i) {
          const Geometry& pi = patches[i];
          for (std::size_t j = i + 1; j < m_patches; ++j) {
            // Patches of one plane see nothing of each other; nor do patches behind each other.
            if (mesh.patchRegion[j] == mesh.patchRegion[i]) continue;
            const Geometry& pj = patches[j];
            if (!patchInFront(pj, pi.normal, pi.centroid) ||
                !patchInFront(pi, pj.normal, pj.centroid))
              continue;
            // Near pairs (the gap below a few sample spacings, or touching) get finer outer
            // samples, since F(x → j) varies fast there.
            const double gap = (pj.centroid - pi.centroid).norm() - pi.radius - pj.radius;
            const bool exact = gap < kClosedFormRadii * std::max(pi.radius, pj.radius);
            int level = baseLevel;
            while (level < baseLevel + kExtraLevels &&
                   kNearSpacings * pi.radius / (1 << level) > gap)
              ++level;
            const Vec3* ys = points.data() + j * baseSamples;
            Transfer t;
            for (;;) {
              const Vec3* xs = points.data() + i * baseSamples;
              if (level != baseLevel) {
                subTriangleCentroids(pi.corners, level, fine);
                xs = fine.data();
              }
              t = pairTransfer(caster, xs, std::size_t{1} << (2 * level), pi, ys, baseSamples, pj,
                               exact);
              localRays += t.rays;
              // A partly hidden pair has a shadow edge across it: resolve it once more finely.
              if (t.blocked == 0 || t.blocked == t.rays || level > baseLevel) break;
              ++level;
            }
            if (t.formFactor <= 0) continue;
            // G = A_i F_ij = A_j F_ji (m²), so reciprocity is exact.
            const double transfer = pi.area * t.formFactor;
            m_formFactors[i * m_patches + j] = t.formFactor;
            m_formFactors[j * m_patches + i] = transfer / pj.area;
          }
          const std::size_t done = ++rowsDone;
          if (done % 64 == 0)
            progress.report("reference form factors", static_cast<double>(done) / m_patches);
        }
      });
  progress.check();
  m_rays = rayCount.combine(std::plus<>());
  m_seconds = std::chrono::duration<double>(Clock::now() - start).count();
}

std::vector<double> ReferenceRadiosity::rowSums() const {
  std::vector<double> sums(m_patches, 0.0);
  for (std::size_t i = 0; i < m_patches; ++i)
    for (std::size_t j = 0; j < m_patches; ++j) sums[i] += m_formFactors[i * m_patches + j];
  return sums;
}

ReferenceSolution ReferenceRadiosity::solve(std::span<const double> patchDirect, double tolerance,
                                            int maxIterations) const {
  LUXPLAN_CHECK_EQ(patchDirect.size(), m_patches);
  ReferenceSolution solution;
  std::vector<double>& b = solution.radiosity;
  b.resize(m_patches);
  for (std::size_t i = 0; i < m_patches; ++i) b[i] = m_mesh->reflectance(i) * patchDirect[i];
  for (int it = 1; it <= maxIterations; ++it) {
    double change = 0, largest = 0;
    for (std::size_t i = 0; i < m_patches; ++i) {
      const double rho = m_mesh->reflectance(i);
      if (rho <= 0) continue;
      const double* row = &m_formFactors[i * m_patches];
      double gathered = 0;
      for (std::size_t j = 0; j < m_patches; ++j) gathered += row[j] * b[j];
      const double next = rho * (patchDirect[i] + gathered);
      change = std::max(change, std::abs(next - b[i]));
      largest = std::max(largest, next);
      b[i] = next;
    }
    solution.iterations = it;
    solution.residual = largest > 0 ? change / largest : 0.0;
    if (solution.residual < tolerance) {
      solution.converged = true;
      break;
    }
  }
  return solution;
}

std::vector<double> ReferenceRadiosity::gather(std::span<const double> radiosity,
                                               std::span<const GatherPoint> points,
                                               int samplesPerPatch, Progress& progress,
                                               std::uint64_t* rays) const {
  LUXPLAN_CHECK_EQ(radiosity.size(), m_patches);
  const int baseLevel = powerOfFour(samplesPerPatch);
  LUXPLAN_CHECK_MSG(baseLevel >= 0, "reference radiosity: " + std::to_string(samplesPerPatch) +
                                        " samples per patch is not a power of 4");
  const std::vector<Geometry> patches = patchGeometry(*m_mesh);
  const std::vector<Vec3> patchPoints = patchSamples(patches, baseLevel);
  const std::size_t baseSamples = std::size_t{1} << (2 * baseLevel);
  std::vector<double> irradiance(points.size(), 0.0);
  tbb::combinable<std::uint64_t> rayCount([] { return std::uint64_t{0}; });
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, points.size(), 4),
      [&](const tbb::blocked_range<std::size_t>& range) {
        progress.check();
        std::uint64_t& localRays = rayCount.local();
        std::vector<Vec3> fine;
        for (std::size_t s = range.begin(); s != range.end(); ++s) {
          const GatherPoint& pt = points[s];
          double e = 0;
          for (std::size_t q = 0; q < m_patches; ++q) {
            const Geometry& patch = patches[q];
            if (radiosity[q] <= 0) continue;
            if (patch.normal.dot(pt.position - patch.centroid) <= 1e-9 ||
                !patchInFront(patch, pt.normal, pt.position))
              continue;
            const double f = pointToTriangle(pt.position, pt.normal, patch.corners);
            if (f <= 0) continue;
            // The visible share of the closed-form factor, weighted by the kernel at the samples;
            // a partly hidden patch is sampled once more finely (4 × the samples).
            int level = baseLevel;
            double visibleShare = 1;
            for (;;) {
              const std::size_t n = std::size_t{1} << (2 * level);
              const Vec3* ys = patchPoints.data() + q * baseSamples;
              if (level != baseLevel) {
                subTriangleCentroids(patch.corners, level, fine);
                ys = fine.data();
              }
              std::uint32_t cast = 0, blocked = 0;
              double all = 0, visible = 0;
              for (std::size_t k = 0; k < n; ++k) {
                const Vec3 d = ys[k] - pt.position;
                const double r2 = d.squaredNorm();
                if (r2 <= 0) continue;
                const double r = std::sqrt(r2);
                const double cosS = pt.normal.dot(d) / r, cosQ = -patch.normal.dot(d) / r;
                if (cosS <= 0 || cosQ <= 0) continue;
                const double w = cosS * cosQ / r2;
                ++cast;
                all += w;
                if (m_caster->occluded(pt.position, ys[k] + kSurfaceLift * patch.normal))
                  ++blocked;
                else
                  visible += w;
              }
              localRays += cast;
              visibleShare = all > 0 ? visible / all : 1.0;
              if (blocked == 0 || blocked == cast || level > baseLevel) break;
              ++level;
            }
            e += f * visibleShare * radiosity[q];
          }
          irradiance[s] = e;
        }
      });
  progress.check();
  if (rays) *rays = rayCount.combine(std::plus<>());
  return irradiance;
}

}  // namespace luxplan::transport
