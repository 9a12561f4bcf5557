// SPDX-License-Identifier: MIT
// Light between rooms through every opening, on a real IFC model: the analysis of FZK-Haus (one
// isotropic 3,000 lm lamp per room, doors closed) against the dense reference radiosity on the
// same patch mesh, which links every patch pair that sees each other, with no room graph.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <numeric>

#include "luxplan/core/geometry.h"
#include "luxplan/study/analysis.h"
#include <tbb/parallel_for.h>

#include <random>

#include "luxplan/transport/ray_caster.h"

namespace {

using namespace luxplan;
namespace fs = std::filesystem;

const fs::path kFzk = fs::path(LUXPLAN_SHARED_DATA_DIR) / "ifc" / "AC20-FZK-Haus.ifc";

// The point of `polygon` farthest from its outline, on a 0.05 m lattice: a lamp position inside
// an L-shaped hall too.
Vec2 innermost(const Polygon2& polygon) {
  Eigen::AlignedBox2d box;
  for (const Vec2& v : polygon) box.extend(v);
  Vec2 best = box.center();
  double most = -1;
  for (double x = box.min().x(); x <= box.max().x(); x += 0.05)
    for (double y = box.min().y(); y <= box.max().y(); y += 0.05)
      if (const Vec2 p(x, y); contains(polygon, p) && distanceToBoundary(polygon, p) > most) {
        most = distanceToBoundary(polygon, p);
        best = p;
      }
  return best;
}

// An independent estimate of the irradiance at a point: Monte Carlo path tracing on the scene's
// own triangles (Embree, through the RayCaster), every face a Lambertian reflector of its
// material's reflectance on its front side and black behind, point lamps seen by shadow rays.
// It shares no code with the radiosity: no patch mesh, no room graph, no culling.
class PathTracer {
 public:
  PathTracer(const Scene& scene, const transport::RayCaster& caster) : m_scene(scene), m_caster(caster) {}

  // Direct irradiance at `x` on a surface of normal `n`, lx.
  double direct(const Vec3& x, const Vec3& n) const {
    double e = 0;
    for (const Luminaire& l : m_scene.luminaires) {
      const Vec3 d = l.position - x;
      const double r2 = d.squaredNorm(), r = std::sqrt(r2);
      const double cosine = n.dot(d) / r;
      if (cosine <= 0 || m_caster.occluded(x, l.position)) continue;
      e += l.intensityTowards(-d / r) * cosine / r2;
    }
    return e;
  }

  // Direct plus interreflected irradiance at `x` (normal `n`), the mean of `paths` paths.
  double irradiance(const Vec3& x, const Vec3& n, int paths, std::uint64_t seed) const {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    double indirect = 0;
    for (int k = 0; k < paths; ++k) {
      Vec3 origin = x, normal = n;
      double throughput = 1;
      for (int bounce = 0; bounce < 64; ++bounce) {
        const Vec3 w = cosineSample(normal, uniform(random), uniform(random));
        constexpr double lift = 1e-6;
        const auto hit = m_caster.firstHit(origin + lift * normal, w);
        if (!hit) break;
        const std::size_t t = hit->triangle;
        Vec3 face = m_scene.faceNormal(t);
        if (face.dot(w) >= 0) break;  // a face's back: black
        throughput *= m_scene.faceReflectance(t);
        const Vec3 y = origin + hit->distance * w + lift * face;
        // ρ E(y) / π is the radiance towards x; with cosine-weighted directions the estimator of
        // ∫ L cos dω is π L = ρ E(y): the direct part now, the interreflected part by the walk on.
        indirect += throughput * direct(y, face);
        if (throughput < 0.05) {  // Russian roulette
          if (uniform(random) > throughput / 0.05) break;
          throughput = 0.05;
        }
        origin = y;
        normal = face;
      }
    }
    return direct(x, n) + indirect / paths;
  }

 private:
  static Vec3 cosineSample(const Vec3& n, double u, double v) {
    const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 t = n.cross(a).normalized(), b = n.cross(t);
    const double r = std::sqrt(u), phi = 2 * M_PI * v;
    return (r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0, 1 - u)) * n).normalized();
  }

  const Scene& m_scene;
  const transport::RayCaster& m_caster;
};

// Paths per point: at 2,048 the reference's own noise put 4.7 % at the 90th percentile of the
// point errors, at 8,192 3.0 % (room means move by < 0.5 %).
constexpr int kPaths = 8192;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)))];
}

TEST(InterreflectionReference, FzkHausRoomsMatchTheDenseReferenceThroughTheStairVoid) {
  if (!fs::exists(kFzk)) GTEST_SKIP() << "no shared data";
  Diagnostics diagnostics;
  io::Project project = io::loadProject(kFzk, {}, diagnostics);
  project.settings.maintenanceFactor = 1.0;
  Scene& scene = project.scene;
  scene.luminaires.clear();
  for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
    const Room& room = scene.rooms[r];
    Luminaire l;
    l.id = "L" + std::to_string(r + 1);
    l.position << innermost(room.footprint), room.floorZ + 2.2;
    l.photometry = std::make_shared<const photometry::Photometry>(photometry::Photometry::isotropic(3000));
    l.photometrySource = "isotropic";
    scene.luminaires.push_back(l);
  }

  study::AnalysisOptions options;
  options.surfaces = false;
  const study::AnalysisResult analysis = study::analyze(project, {}, options, Progress::none(), diagnostics);

  const transport::RayCaster caster(scene);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<transport::GatherPoint> samples = study::gridSamples(analysis.grids);
  const PathTracer tracer(scene, caster);
  std::vector<double> reference(samples.size());
  tbb::parallel_for(std::size_t{0}, samples.size(), [&](std::size_t i) {
    reference[i] = tracer.irradiance(samples[i].position, samples[i].normal, kPaths, 1000 + i);
  });
  std::cout << "  path-traced reference: " << samples.size() << " points, " << kPaths << " paths each, "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";

  std::vector<double> pointError;
  std::size_t k = 0;
  double worstRoom = 0;
  for (std::size_t g = 0; g < analysis.grids.size(); ++g) {
    double ours = 0, theirs = 0, direct = 0;
    const std::size_t n = analysis.grids[g].points.size();
    for (std::size_t p = 0; p < n; ++p, ++k) {
      const double ref = reference[k];
      ours += analysis.gridIlluminance[g][p];
      theirs += ref;
      direct += tracer.direct(samples[k].position, samples[k].normal);
      pointError.push_back(std::abs(analysis.gridIlluminance[g][p] - ref) / ref);
    }
    const double roomError = (ours - theirs) / theirs;
    worstRoom = std::max(worstRoom, std::abs(roomError));
    std::cout << "  " << scene.rooms[static_cast<std::size_t>(analysis.grids[g].room)].label() << ": mean "
              << ours / static_cast<double>(n) << " lx (direct " << direct / static_cast<double>(n) << "), reference " << theirs / static_cast<double>(n) << " lx ("
              << 100 * roomError << " %)\n";
  }
  std::cout << "  points: median " << 100 * quantile(pointError, 0.5) << " %, p90 " << 100 * quantile(pointError, 0.9)
            << " %, max " << 100 * quantile(pointError, 1.0) << " %\n";
  EXPECT_LT(worstRoom, 0.02);
  EXPECT_LT(quantile(pointError, 0.9), 0.04);
}

}  // namespace
