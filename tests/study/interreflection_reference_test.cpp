// SPDX-License-Identifier: MIT
// Light between rooms through every opening: the analysis against an independent path tracer
// on the scene's own triangles, on a real IFC model (FZK-Haus, one isotropic 3,000 lm lamp per
// room, doors closed, the attic open to the hall by its stair) and on the apartment with its own
// luminaires.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <numeric>
#include <random>

#include "luxplan/core/geometry.h"
#include "luxplan/photometry/luminaire.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/study/analysis.h"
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
// It shares no code with the radiosity: no patch mesh, no room graph, no culling. A face hit
// from behind that has a coincident face of the opposite facing (a door leaf's two sides, one
// pair of triangles each at the same place) reflects as that face: Embree returns either of two
// coincident triangles, and taking the back one as black made a closed leaf half as bright.
class PathTracer {
 public:
  PathTracer(const Scene& scene, const transport::RayCaster& caster)
      : m_scene(scene), m_caster(caster) {
    // Triangles by their plane, the normal and offset rounded to 1e-6: a back face's twins are
    // among those of the opposite plane.
    const auto& v = scene.vertices();
    const auto& tri = scene.triangles();
    auto key = [](const Vec3& n, double d) {
      return std::array<long long, 4>{std::llround(n.x() * 1e6), std::llround(n.y() * 1e6),
                                      std::llround(n.z() * 1e6), std::llround(d * 1e6)};
    };
    std::map<std::array<long long, 4>, std::vector<std::size_t>> byPlane;
    for (std::size_t t = 0; t < tri.size(); ++t) {
      const Vec3 n = scene.faceNormal(t);
      if (!n.isZero()) byPlane[key(n, n.dot(v[tri[t][0]]))].push_back(t);
    }
    m_twins.resize(tri.size());
    for (std::size_t t = 0; t < tri.size(); ++t) {
      const Vec3 n = scene.faceNormal(t);
      if (n.isZero()) continue;
      const auto it = byPlane.find(key(-n, -n.dot(v[tri[t][0]])));
      if (it != byPlane.end()) m_twins[t] = it->second;
    }
  }

  // Direct irradiance at `x` on a surface of normal `n`, lx.
  double direct(const Vec3& x, const Vec3& n) const {
    double e = 0;
    for (const Luminaire& l : m_scene.luminaires) {
      const Vec3 d = l.position - x;
      const double r2 = d.squaredNorm(), r = std::sqrt(r2);
      const double cosine = n.dot(d) / r;
      if (cosine <= 0 || m_caster.occluded(x, l.position)) continue;
      e += photometry::intensityTowards(l, -d / r) * cosine / r2;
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
        std::size_t t = hit->triangle;
        const Vec3 at = origin + hit->distance * w;
        if (m_scene.faceNormal(t).dot(w) >=
            0) {  // a face's back: black, unless a twin faces the ray
          const auto twin = std::find_if(m_twins[t].begin(), m_twins[t].end(),
                                         [&](std::size_t u) { return contains(u, at); });
          if (twin == m_twins[t].end()) break;
          t = *twin;
        }
        const Vec3 face = m_scene.faceNormal(t);
        throughput *= m_scene.faceReflectance(t);
        const Vec3 y = at + lift * face;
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
  // True when `p`, in triangle t's plane, lies in the triangle (edges within 1e-9 m²).
  bool contains(std::size_t t, const Vec3& p) const {
    const auto& v = m_scene.vertices();
    const auto& tri = m_scene.triangles()[t];
    const Vec3 n = m_scene.faceNormal(t);
    for (int e = 0; e < 3; ++e)
      if ((v[tri[(e + 1) % 3]] - v[tri[e]]).cross(p - v[tri[e]]).dot(n) < -1e-9) return false;
    return true;
  }

  static Vec3 cosineSample(const Vec3& n, double u, double v) {
    const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 t = n.cross(a).normalized(), b = n.cross(t);
    const double r = std::sqrt(u), phi = 2 * M_PI * v;
    return (r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0, 1 - u)) * n)
        .normalized();
  }

  const Scene& m_scene;
  const transport::RayCaster& m_caster;
  std::vector<std::vector<std::size_t>>
      m_twins;  ///< per triangle, those in its plane facing the other way
};

// Paths per point: at 2,048 the reference's own noise put 4.7 % at the 90th percentile of the
// point errors, at 8,192 3.0 % (room means move by < 0.5 %).
constexpr int kPaths = 8192;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)))];
}

struct Agreement {
  double worstRoom = 0;  ///< largest |mean − reference mean| / reference mean over the rooms
  double p90 = 0;        ///< 90th percentile of the points' |E − reference| / reference
};

// The path-traced irradiance at every work-plane grid point of `project` (in gridSamples order).
std::vector<double> pathTraced(const io::Project& project,
                               const std::vector<compliance::CalcGrid>& grids) {
  const transport::RayCaster caster(project.scene);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<transport::GatherPoint> samples = study::gridSamples(grids);
  const PathTracer tracer(project.scene, caster);
  std::vector<double> reference(samples.size());
  tbb::parallel_for(std::size_t{0}, samples.size(), [&](std::size_t i) {
    reference[i] = tracer.irradiance(samples[i].position, samples[i].normal, kPaths, 1000 + i);
  });
  std::cout << "  path-traced reference: " << samples.size() << " points, " << kPaths
            << " paths each, "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
  return reference;
}

// The analysis of `project` (work plane only) with `radiosity` against `reference`; prints each
// room's means and the points' error quantiles.
Agreement compare(const io::Project& project, const transport::RadiositySettings& radiosity,
                  const std::vector<double>& reference, Diagnostics& diagnostics) {
  study::AnalysisOptions options;
  options.surfaces = false;
  options.radiosity = radiosity;
  const study::AnalysisResult analysis =
      study::analyze(project, {}, options, Progress::none(), diagnostics);
  std::cout << "  patch size " << radiosity.patchSize << " m, light epsilon "
            << radiosity.lightEpsilon << " m²:\n";
  std::vector<double> pointError;
  std::size_t k = 0;
  Agreement out;
  for (std::size_t g = 0; g < analysis.grids.size(); ++g) {
    double ours = 0, theirs = 0;
    const std::size_t n = analysis.grids[g].points.size();
    for (std::size_t p = 0; p < n; ++p, ++k) {
      ours += analysis.gridIlluminance[g][p];
      theirs += reference[k];
      pointError.push_back(std::abs(analysis.gridIlluminance[g][p] - reference[k]) / reference[k]);
    }
    const double roomError = (ours - theirs) / theirs;
    out.worstRoom = std::max(out.worstRoom, std::abs(roomError));
    std::cout << "    "
              << project.scene.rooms[static_cast<std::size_t>(analysis.grids[g].room)].label()
              << ": mean " << ours / static_cast<double>(n) << " lx, reference "
              << theirs / static_cast<double>(n) << " lx (" << 100 * roomError << " %)\n";
  }
  out.p90 = quantile(pointError, 0.9);
  std::cout << "    points: median " << 100 * quantile(pointError, 0.5) << " %, p90 "
            << 100 * out.p90 << " %, max " << 100 * quantile(pointError, 1.0) << " %\n";
  return out;
}

// Maintenance factor 1: the reference is the light as installed.
io::Project load(const fs::path& file, Diagnostics& diagnostics) {
  io::Project project = io::loadProject(file, {}, diagnostics);
  project.settings.maintenanceFactor = 1.0;
  return project;
}

TEST(InterreflectionReference, FzkHausRoomsMatchThePathTracerThroughTheStairVoid) {
  if (!fs::exists(kFzk)) GTEST_SKIP() << "no shared data";
  Diagnostics diagnostics;
  io::Project project = load(kFzk, diagnostics);
  Scene& scene = project.scene;
  scene.luminaires.clear();
  for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
    const Room& room = scene.rooms[r];
    Luminaire l;
    l.id = "L" + std::to_string(r + 1);
    l.position << innermost(room.footprint), room.floorZ + 2.2;
    l.photometry =
        std::make_shared<const photometry::Photometry>(photometry::Photometry::isotropic(3000));
    l.photometrySource = "isotropic";
    scene.luminaires.push_back(l);
  }
  const transport::RayCaster caster(scene);
  const std::vector<double> reference =
      pathTraced(project, study::roomGrids(project, caster, diagnostics));
  // Measured: every room's mean within 1.4 % (the attic gallery, lit partly from the hall below
  // through the stair void, −0.05 %), points p90 3.0 %. Before the node kernel's plane test,
  // coincident faces and the faces that look into a room: gallery +8.1 %, p90 9.6 %.
  const Agreement a = compare(project, {}, reference, diagnostics);
  EXPECT_LT(a.worstRoom, 0.02);
  EXPECT_LT(a.p90, 0.04);
}

TEST(InterreflectionReference, ApartmentRoomsMatchThePathTracer) {
  // The apartment with its own luminaires (LDT downlights and pendants), doors closed.
  Diagnostics diagnostics;
  const io::Project project = load(
      fs::path(LUXPLAN_SOURCE_DIR) / "data" / "apartment" / "apartment.luxplan.json", diagnostics);
  const transport::RayCaster caster(project.scene);
  const std::vector<double> reference =
      pathTraced(project, study::roomGrids(project, caster, diagnostics));
  // At the defaults the small rooms' interreflected light is a little low: measured worst room
  // −2.27 % (the 1.3 m wide utility room), points p90 4.10 %. With the links refined further
  // for the light (ε_light 3e-4 m², twice the analysis time) −1.62 % and 3.25 %: what is left is
  // discretisation, which the 2 % and 4 % are held to.
  const transport::RadiositySettings defaults;
  const Agreement a = compare(project, defaults, reference, diagnostics);
  EXPECT_LT(a.worstRoom, 0.025);
  EXPECT_LT(a.p90, 0.045);
  transport::RadiositySettings finer = defaults;
  finer.lightEpsilon = 3e-4;
  const Agreement b = compare(project, finer, reference, diagnostics);
  EXPECT_LT(b.worstRoom, 0.02);
  EXPECT_LT(b.p90, 0.04);
}

}  // namespace
