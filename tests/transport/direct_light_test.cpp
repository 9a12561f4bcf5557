// SPDX-License-Identifier: MIT
#include "luxplan/transport/direct_light.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../shared_data.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/transport/solids.h"
#include "scene_builders.h"

namespace luxplan::transport {
namespace {

constexpr double kPi = std::numbers::pi;
using luxplan::testing::addQuad;
using luxplan::testing::boxRoom;
using luxplan::testing::makeLuminaire;

TEST(DirectLight, IsotropicFollowsInverseSquareAndCosineLaw) {
  const Scene empty;
  const RayCaster caster(empty);
  const double flux = 10000, h = 2.5;
  const Luminaire lum = makeLuminaire(photometry::Photometry::isotropic(flux), {1, -2, h});
  const double intensity = flux / (4 * kPi);
  for (double x = -6; x <= 6; x += 0.75) {
    for (double y = -6; y <= 6; y += 0.75) {
      const SamplePoint p{{x, y, 0}, {0, 0, 1}};
      const double r2 = (p.position - lum.position).squaredNorm();
      const double expected = intensity * (h / std::sqrt(r2)) / r2;  // I cosθ / r²
      EXPECT_NEAR(directIlluminance(lum, p, caster), expected, 1e-9 * expected);
    }
  }
}

TEST(DirectLight, LambertianFollowsCosineSquaredOverRSquared) {
  const Scene empty;
  const RayCaster caster(empty);
  const double flux = 3000, h = 2.0;
  const Luminaire lum = makeLuminaire(photometry::Photometry::lambertian(flux), {0, 0, h});
  const double i0 = flux / kPi;
  for (double x = 0; x <= 8; x += 0.5) {
    const SamplePoint p{{x, 0.3 * x, 0}, {0, 0, 1}};
    const double r2 = (p.position - lum.position).squaredNorm();
    const double cosine = h / std::sqrt(r2);
    const double expected = i0 * cosine * cosine / r2;
    // The built-in Lambertian is tabulated in 1° steps and interpolated linearly; between
    // nodes cos γ differs from its chord by at most (1°)²/8 · cos γ ≈ 3.8e-5 relative.
    EXPECT_NEAR(directIlluminance(lum, p, caster), expected, 4e-5 * expected + 1e-12);
  }
  // Nothing above the luminaire's horizon.
  EXPECT_EQ(directIlluminance(lum, {{1, 0, h + 1}, {0, 0, -1}}, caster), 0.0);
}

TEST(DirectLight, BackFacingPointReceivesNothing) {
  const Scene empty;
  const RayCaster caster(empty);
  const Luminaire lum = makeLuminaire(photometry::Photometry::isotropic(1000), {0, 0, 2});
  EXPECT_EQ(directIlluminance(lum, {{0.5, 0, 0}, {0, 0, -1}}, caster), 0.0);
}

TEST(DirectLight, AimRotatesThePhotometry) {
  const Scene empty;
  const RayCaster caster(empty);
  const double flux = 2000;
  // Aimed along +x: the peak I0 = Φ/π falls on a wall facing −x.
  const Luminaire lum =
      makeLuminaire(photometry::Photometry::lambertian(flux), {0, 0, 1.5}, {1, 0, 0});
  const double d = 3;
  const double onAxis = directIlluminance(lum, {{d, 0, 1.5}, {-1, 0, 0}}, caster);
  // The 1° table is scaled to emit exactly Φ, which raises I0 above Φ/π by the chord error
  // of its interpolation (< 4e-5 relative, see LambertianFollowsCosineSquaredOverRSquared).
  EXPECT_NEAR(onAxis, flux / kPi / (d * d), 4e-5 * flux / kPi / (d * d));
  // Straight down from an aim along +x is γ = 90°: no light.
  EXPECT_NEAR(directIlluminance(lum, {{0, 0, 0}, {0, 0, 1}}, caster), 0.0, 1e-12);
}

TEST(DirectLight, OccluderCastsAShadow) {
  Scene scene;
  // A 1 m square blocker at z = 1 centred under the luminaire.
  addQuad(scene, {-0.5, -0.5, 1}, {0.5, -0.5, 1}, {0.5, 0.5, 1}, {-0.5, 0.5, 1},
          SurfaceRole::Furniture);
  const RayCaster caster(scene);
  const Luminaire lum = makeLuminaire(photometry::Photometry::isotropic(1000), {0, 0, 2});
  EXPECT_EQ(directIlluminance(lum, {{0, 0, 0}, {0, 0, 1}}, caster), 0.0);
  // The shadow on z = 0 has half-width 1 m (similar triangles); outside it the light arrives.
  EXPECT_EQ(directIlluminance(lum, {{0.95, 0, 0}, {0, 0, 1}}, caster), 0.0);
  EXPECT_GT(directIlluminance(lum, {{1.05, 0, 0}, {0, 0, 1}}, caster), 0.0);
}

// Integrates the direct illuminance over the inner surfaces of a black box room with the
// midpoint rule on an n×n grid per face; probes lie on the surfaces themselves.
double fluxOnRoom(const Luminaire& lum, double x, double y, double z, int n,
                  std::uint64_t* rays = nullptr) {
  const Scene room = boxRoom(x, y, z);
  const RayCaster caster(room);
  std::vector<SamplePoint> points;
  std::vector<double> areas;
  luxplan::testing::forEachBoxFaceCell(x, y, z, n, 0.0,
                                       [&](const Vec3& p, const Vec3& normal, double a) {
                                         points.push_back({p, normal});
                                         areas.push_back(a);
                                       });
  DirectStats stats;
  const std::vector<Luminaire> lums{lum};
  const std::vector<double> e = directIlluminance(lums, points, caster, Progress::none(), &stats);
  if (rays) *rays = stats.rays;
  double flux = 0;
  for (std::size_t i = 0; i < e.size(); ++i) flux += e[i] * areas[i];
  return flux;
}

TEST(DirectLight, BlackRoomReceivesTheWholeFluxOfAnIsotropicSource) {
  const double flux = 10000;
  const Luminaire lum = makeLuminaire(photometry::Photometry::isotropic(flux), {2, 2, 1.5});
  std::uint64_t rays = 0;
  const double received = fluxOnRoom(lum, 4, 4, 3, 200, &rays);
  // Midpoint rule on 2 cm cells: the error is far below the 0.5 % the issue asks for (measured
  // 1e-5 relative); every probe sees the source, so one ray each.
  EXPECT_NEAR(received, flux, 0.005 * flux);
  EXPECT_NEAR(received, flux, 1e-4 * flux);
  EXPECT_EQ(rays, 6u * 200u * 200u);
}

TEST(DirectLight, BlackRoomReceivesTheFluxOfAMeasuredDownlight) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  photometry::Photometry p = photometry::readFile(LUXPLAN_SHARED_DATA_DIR "/ldt/sample_05.ldt");
  const double flux = p.flux();
  // Off-centre, tilted and spun: what leaves the luminaire still all lands on the room.
  const Luminaire lum = makeLuminaire(std::move(p), {1.3, 2.6, 2.2}, {0.3, -0.2, -1}, 35);
  const double received = fluxOnRoom(lum, 4, 4, 3, 250);
  // The downlight's narrow beam is resolved by 1.6 cm cells to better than 0.1 %.
  EXPECT_NEAR(received, flux, 0.001 * flux);
}

TEST(DirectLight, SpinTurnsTheCPlanes) {
  // A distribution that shines only into the C0 half-space (|C| < 90°).
  std::vector<double> c{0, 90, 90.0001, 269.9999, 270, 360};
  std::vector<double> g{0, 90, 180};
  std::vector<std::vector<double>> cd(c.size(), std::vector<double>(g.size(), 0.0));
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] <= 90 || c[i] >= 270) cd[i] = {100, 100, 100};
  photometry::Photometry half(c, g, cd, photometry::Symmetry::None, {});
  const Scene empty;
  const RayCaster caster(empty);
  const SamplePoint plusX{{1, 0, 0}, {0, 0, 1}}, plusY{{0, 1, 0}, {0, 0, 1}};
  const Luminaire unspun = makeLuminaire(half, {0, 0, 1});
  EXPECT_GT(directIlluminance(unspun, plusX, caster), 0.0);
  EXPECT_EQ(directIlluminance(unspun, {{-1, 0, 0}, {0, 0, 1}}, caster), 0.0);
  // Spun by 90° about the downward aim... C0 now points to world −y or +y; which one follows
  // from a right-handed spin about the local z axis (the opposite of the aim): +y.
  const Luminaire spun = makeLuminaire(half, {0, 0, 1}, {0, 0, -1}, 90);
  EXPECT_GT(directIlluminance(spun, plusY, caster), 0.0);
  EXPECT_EQ(directIlluminance(spun, {{0, -1, 0}, {0, 0, 1}}, caster), 0.0);
}

}  // namespace
}  // namespace luxplan::transport

namespace luxplan::transport {
namespace {

// A closed box [x0,x1]×[y0,y1]×[0,h] with outward faces but no bottom, as plans generate them.
void addFurnitureBox(Scene& s, double x0, double y0, double x1, double y1, double h) {
  const std::uint32_t m = s.materialIndex("wood", 0.4);
  const std::uint32_t e = s.addElement({"box", "test"});
  auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    const auto ia = s.addVertex(a), ib = s.addVertex(b), ic = s.addVertex(c), id = s.addVertex(d);
    s.addTriangle({ia, ib, ic}, m, SurfaceRole::Furniture, -1, e);
    s.addTriangle({ia, ic, id}, m, SurfaceRole::Furniture, -1, e);
  };
  quad({x0, y0, h}, {x1, y0, h}, {x1, y1, h}, {x0, y1, h});  // top, up
  quad({x0, y0, 0}, {x1, y0, 0}, {x1, y0, h}, {x0, y0, h});  // −y
  quad({x1, y1, 0}, {x0, y1, 0}, {x0, y1, h}, {x1, y1, h});  // +y
  quad({x0, y1, 0}, {x0, y0, 0}, {x0, y0, h}, {x0, y1, h});  // −x
  quad({x1, y0, 0}, {x1, y1, 0}, {x1, y1, h}, {x1, y0, h});  // +x
}

TEST(Solids, PointsInsideClosedFurnitureOnly) {
  Scene scene = boxRoom(6, 5, 2.6);
  addFurnitureBox(scene, 1, 1, 2, 3, 0.9);  // a counter
  addFurnitureBox(scene, 0, 4, 1, 5, 1.2);  // a cabinet in the corner: two sides on the walls
  // A lone table top at 0.75 m (open geometry: a single up-facing quad).
  const std::uint32_t m = scene.materialIndex("wood", 0.4);
  const std::uint32_t e = scene.addElement({"table", "test"});
  const auto a = scene.addVertex({3, 1, 0.75}), b = scene.addVertex({5, 1, 0.75}),
             c = scene.addVertex({5, 3, 0.75}), d = scene.addVertex({3, 3, 0.75});
  scene.addTriangle({a, b, c}, m, SurfaceRole::Furniture, -1, e);
  scene.addTriangle({a, c, d}, m, SurfaceRole::Furniture, -1, e);
  const RayCaster caster(scene);
  const std::vector<Vec3> points{{1.5, 2, 0.8}, {1.5, 2, 0.95}, {2.5, 2, 0.8},
                                 {4, 2, 0.5},   {4, 2, 0.8},    {0.5, 4.5, 0.8}};
  const std::vector<std::uint8_t> inside = insideFurniture(scene, caster, points);
  EXPECT_EQ(inside, (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 1}));
}

}  // namespace
}  // namespace luxplan::transport
