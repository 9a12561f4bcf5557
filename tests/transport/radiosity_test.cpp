// SPDX-License-Identifier: MIT
// Hierarchical radiosity against closed-form physics.
#include "luxplan/transport/radiosity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "luxplan/transport/form_factor.h"
#include "scene_builders.h"

namespace luxplan::transport {
namespace {

using luxplan::testing::addQuad;
using luxplan::testing::boxRoom;
using luxplan::testing::makeLuminaire;
constexpr double kPi = std::numbers::pi;

// Fine settings for form-factor checks: refinement well below the patch scale.
RadiositySettings fineSettings(double patch) {
  RadiositySettings s;
  s.patchSize = patch;
  s.epsilon = 1e-5;
  s.minArea = 1e-5;
  return s;
}

// Σ A_a F_ab over the links between two regions (m²), i.e. A F between them.
double transferBetween(const RadiosityModel& model, std::uint32_t regionA, std::uint32_t regionB) {
  const Hierarchy& h = model.hierarchy();
  double g = 0;
  for (const Link& l : model.links()) {
    const auto ra = h.node(l.a).region, rb = h.node(l.b).region;
    if ((ra == regionA && rb == regionB) || (ra == regionB && rb == regionA)) g += l.transfer;
  }
  return g;
}

// Σ_j F_ij of every patch: the links of the patch's leaf and of all its ancestors.
std::vector<double> rowSums(const RadiosityModel& model) {
  const Hierarchy& h = model.hierarchy();
  std::vector<double> sums(model.mesh().patchCount(), 0.0);
  for (std::size_t p = 0; p < sums.size(); ++p) {
    for (std::int32_t n = static_cast<std::int32_t>(h.leafOfPatch()[p]); n >= 0;
         n = h.node(static_cast<std::size_t>(n)).parent) {
      const auto node = static_cast<std::size_t>(n);
      for (std::uint32_t k = model.adjacencyStart()[node]; k < model.adjacencyStart()[node + 1];
           ++k)
        sums[p] += model.adjacency()[k].second;
    }
  }
  return sums;
}

std::uint32_t regionWithRole(const RadiosityModel& model, SurfaceRole role) {
  for (std::uint32_t r = 0; r < model.mesh().regions.size(); ++r)
    if (model.mesh().regions[r].role == role) return r;
  return 0;
}

TEST(FormFactor, VectorAngleMatchesAtan2) {
  // The series atan2 of Lambert's contour terms, over the half circle and at three scales.
  double worst = 0;
  for (double scale : {1e-3, 1.0, 1e3})
    for (int k = 0; k <= 200000; ++k) {
      const double t = kPi * k / 200000;
      const double s = scale * std::sin(t), c = scale * std::cos(t);
      worst = std::max(
          worst, std::abs(vectorAngle(std::max(0.0, s), c) - std::atan2(std::max(0.0, s), c)));
    }
  EXPECT_LT(worst, 2e-8);
  EXPECT_EQ(vectorAngle(0, 0), 0);
}

TEST(FormFactor, PointUnderTheCornerOfARectangle) {
  // A differential area facing a parallel w × l rectangle, under one corner at height h:
  // F = (1/2π)[a/√(1+a²) atan(b/√(1+a²)) + b/√(1+b²) atan(a/√(1+b²))], a = w/h, b = l/h.
  const double h = 0.7;
  for (const auto& [w, l] : {std::pair{1.0, 2.0}, std::pair{0.05, 0.1}, std::pair{10.0, 3.0}}) {
    const double a = w / h, b = l / h;
    const double closed = (a / std::sqrt(1 + a * a) * std::atan(b / std::sqrt(1 + a * a)) +
                           b / std::sqrt(1 + b * b) * std::atan(a / std::sqrt(1 + b * b))) /
                          (2 * kPi);
    const Vec3 x(0, 0, 0), n(0, 0, 1);
    const Vec3 p0(0, 0, h), p1(w, 0, h), p2(w, l, h), p3(0, l, h);
    const double f =
        pointToTriangleFormFactor(x, n, p0, p1, p2) + pointToTriangleFormFactor(x, n, p0, p2, p3);
    EXPECT_NEAR(f, closed, 1e-7 * closed) << w << " x " << l;
  }
}

TEST(FormFactor, OpposedParallelUnitSquares) {
  Scene scene;
  addQuad(scene, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, SurfaceRole::Floor);
  addQuad(scene, {0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}, SurfaceRole::Ceiling);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, fineSettings(0.1), Progress::none());
  const double f = transferBetween(model, regionWithRole(model, SurfaceRole::Floor),
                                   regionWithRole(model, SurfaceRole::Ceiling));
  // Closed form (Hottel): 0.19982; the kernel quadrature on 0.1 m patches is within 0.5 %.
  EXPECT_NEAR(f, 0.19982, 0.005 * 0.19982);
}

TEST(FormFactor, PerpendicularUnitSquaresSharingAnEdge) {
  Scene scene;
  addQuad(scene, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, SurfaceRole::Floor);
  addQuad(scene, {0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}, SurfaceRole::Wall);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, fineSettings(0.1), Progress::none());
  const double f = transferBetween(model, regionWithRole(model, SurfaceRole::Floor),
                                   regionWithRole(model, SurfaceRole::Wall));
  // Closed form: 0.20004. The shared edge is where the 1/r² kernel is singular; the
  // disk-regularised kernel keeps the error at a few per cent there.
  EXPECT_NEAR(f, 0.20004, 0.03 * 0.20004);
}

TEST(FormFactor, DifferentialAreaUnderADisk) {
  // A 128-gon of radius 1 m, 1 m above a point, facing down, radiosity 1: E = F = R²/(h² + R²).
  Scene scene;
  const std::uint32_t m = scene.materialIndex("grey", 0.5);
  const std::uint32_t e = scene.addElement({"disk", "test"});
  const int sides = 128;
  const auto centre = scene.addVertex({0, 0, 1});
  std::vector<std::uint32_t> rim;
  for (int k = 0; k < sides; ++k)
    rim.push_back(
        scene.addVertex({std::cos(2 * kPi * k / sides), std::sin(2 * kPi * k / sides), 1}));
  for (int k = 0; k < sides; ++k)  // clockwise seen from above: normals point down
    scene.addTriangle(
        {centre, rim[static_cast<std::size_t>((k + 1) % sides)], rim[static_cast<std::size_t>(k)]},
        m, SurfaceRole::Ceiling, -1, e);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, fineSettings(0.1), Progress::none());
  RadiositySolution unit;
  unit.radiosity.assign(model.hierarchy().nodes().size(), 1.0);
  const std::vector<GatherPoint> point{{Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, -1}};
  const double f = gatherIrradiance(model, unit, point, Progress::none())[0];
  // The polygon's own form factor is below the disk's by its area deficit, 4e-4 relative.
  const double polygonArea = 0.5 * sides * std::sin(2 * kPi / sides);
  EXPECT_NEAR(f, 0.5 * polygonArea / kPi, 0.005 * 0.5);
}

TEST(FormFactor, ReciprocityHoldsForEveryLink) {
  const Scene scene = boxRoom(4, 3, 2.6, 0.5);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, RadiositySettings{}, Progress::none());
  const Hierarchy& h = model.hierarchy();
  ASSERT_GT(model.links().size(), 100u);
  for (std::size_t n = 0; n < h.nodes().size(); ++n)
    for (std::uint32_t k = model.adjacencyStart()[n]; k < model.adjacencyStart()[n + 1]; ++k) {
      const auto [other, f] = model.adjacency()[k];
      double back = -1;
      for (std::uint32_t q = model.adjacencyStart()[other]; q < model.adjacencyStart()[other + 1];
           ++q)
        if (model.adjacency()[q].first == n) back = model.adjacency()[q].second;
      ASSERT_GE(back, 0);
      // The adjacency holds each direction's F in single precision, rounded once (relative
      // 2^-24 each): A_n F_n,other and A_other F_other,n agree to twice that.
      EXPECT_NEAR(h.node(n).area * f, h.node(other).area * back, 2 * 0x1p-24 * h.node(n).area * f);
    }
}

TEST(FormFactor, RowsSumToOneInAClosedRoom) {
  const Scene scene = boxRoom(4, 3, 2.6, 0.5);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, RadiositySettings{}, Progress::none());
  const std::vector<double> sums = rowSums(model);
  double mean = 0, areaSum = 0;
  for (std::size_t p = 0; p < sums.size(); ++p) {
    mean += model.mesh().area(p) * sums[p];
    areaSum += model.mesh().area(p);
  }
  mean /= areaSum;
  std::vector<double> sorted = sums;
  std::sort(sorted.begin(), sorted.end());
  std::cout << "row sums: area mean " << mean << ", patches min " << sorted.front() << " p10 "
            << sorted[sorted.size() / 10] << " median " << sorted[sorted.size() / 2] << " p90 "
            << sorted[sorted.size() * 9 / 10] << " max " << sorted.back() << "\n";
  // Energy: the area-weighted mean row sum (the fraction of all emitted light that the links
  // carry to other surfaces) is 1 to within 2 % at default settings (measured 0.973).
  EXPECT_NEAR(mean, 1.0, 0.02);
  // Single patches inherit the average form factor of the coarse nodes their links sit on, so
  // their own sums spread (measured 0.83–1.55); the dense reference solver's rows do not.
  EXPECT_GT(sorted[sorted.size() / 10], 0.85);
  EXPECT_LT(sorted[sorted.size() * 9 / 10], 1.2);
}

// Area-weighted mean indirect irradiance over the inner surfaces of a box room, from probes
// on a grid on every face (lifted 1 mm, facing in).
double meanIndirectOnSurfaces(const RadiosityModel& model, const RadiositySolution& solution,
                              double x, double y, double z, int n) {
  std::vector<GatherPoint> points;
  std::vector<double> areas;
  luxplan::testing::forEachBoxFaceCell(x, y, z, n, 1e-3,
                                       [&](const Vec3& p, const Vec3& normal, double a) {
                                         points.push_back({p, normal, 1.0, -1});
                                         areas.push_back(a);
                                       });
  const std::vector<double> e = gatherIrradiance(model, solution, points, Progress::none());
  double sum = 0, area = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    sum += e[i] * areas[i];
    area += areas[i];
  }
  return sum / area;
}

class IntegratingEnclosure : public ::testing::TestWithParam<double> {};

TEST_P(IntegratingEnclosure, MeanIndirectIrradianceIsRhoPhiOverAOneMinusRho) {
  const double rho = GetParam();
  const double x = 4, y = 4, z = 3, flux = 10000;
  const Scene scene = boxRoom(x, y, z, rho);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, RadiositySettings{}, Progress::none());
  const std::vector<Luminaire> lums{
      makeLuminaire(photometry::Photometry::isotropic(flux), {2, 2, 1.5})};
  const RadiositySolution solution =
      solveRadiosity(model, patchDirectIrradiance(model, lums, Progress::none()), Progress::none());
  EXPECT_TRUE(solution.converged);
  const double area = 2 * (x * y + x * z + y * z);
  const double expected = rho * flux / (area * (1 - rho));
  const double measured = meanIndirectOnSurfaces(model, solution, x, y, z, 40);
  RecordProperty("relative_error", std::to_string(measured / expected - 1));
  std::cout << "rho " << rho << ": mean indirect " << measured << " lx, closed form " << expected
            << " lx, error " << 100 * (measured / expected - 1) << " %\n";
  // Measured −1.7 %, −1.2 %, +1.8 % for ρ = 0.2, 0.5, 0.8 at default settings: the link and
  // gather quadrature, and the row-sum error amplified by the 1/(1 − ρ) of the series.
  EXPECT_NEAR(measured, expected, 0.025 * expected);
}

INSTANTIATE_TEST_SUITE_P(Reflectances, IntegratingEnclosure, ::testing::Values(0.2, 0.5, 0.8));

TEST(Radiosity, BlackRoomHasNoIndirectLight) {
  const Scene scene = boxRoom(4, 4, 3, 0.0);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, RadiositySettings{}, Progress::none());
  const std::vector<Luminaire> lums{
      makeLuminaire(photometry::Photometry::isotropic(10000), {2, 2, 1.5})};
  const RadiositySolution solution =
      solveRadiosity(model, patchDirectIrradiance(model, lums, Progress::none()), Progress::none());
  for (double b : solution.radiosity) EXPECT_EQ(b, 0.0);
  EXPECT_EQ(meanIndirectOnSurfaces(model, solution, 4, 4, 3, 8), 0.0);
}

TEST(Radiosity, DirectFluxOnPatchesIsTheEmittedFlux) {
  const Scene scene = boxRoom(4, 4, 3, 0.5);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, RadiositySettings{}, Progress::none());
  const std::vector<Luminaire> lums{
      makeLuminaire(photometry::Photometry::isotropic(10000), {2, 2, 1.5})};
  const std::vector<double> direct = patchDirectIrradiance(model, lums, Progress::none());
  double flux = 0;
  for (std::size_t p = 0; p < direct.size(); ++p) flux += direct[p] * model.mesh().area(p);
  // Four samples per 0.3 m patch integrate the smooth 1/r² field to better than 0.5 %.
  EXPECT_NEAR(flux, 10000, 50);
}

TEST(Radiosity, FluxBalanceAbsorbedPlusEscapedIsEmitted) {
  // A grey room whose ceiling is glazing (ρ = 0, the light leaving the building).
  Scene scene;
  const double x = 4, y = 4, z = 3, rho = 0.6, flux = 10000;
  addQuad(scene, {0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0}, SurfaceRole::Floor, rho);
  addQuad(scene, {0, 0, z}, {0, y, z}, {x, y, z}, {x, 0, z}, SurfaceRole::Glazing, 0.0);
  addQuad(scene, {0, 0, 0}, {0, y, 0}, {0, y, z}, {0, 0, z}, SurfaceRole::Wall, rho);
  addQuad(scene, {x, 0, 0}, {x, 0, z}, {x, y, z}, {x, y, 0}, SurfaceRole::Wall, rho);
  addQuad(scene, {0, 0, 0}, {0, 0, z}, {x, 0, z}, {x, 0, 0}, SurfaceRole::Wall, rho);
  addQuad(scene, {0, y, 0}, {x, y, 0}, {x, y, z}, {0, y, z}, SurfaceRole::Wall, rho);
  const RayCaster caster(scene);
  const RadiosityModel model(scene, caster, RadiositySettings{}, Progress::none());
  const std::vector<Luminaire> lums{
      makeLuminaire(photometry::Photometry::isotropic(flux), {2, 2, 1.5})};
  const RadiositySolution solution =
      solveRadiosity(model, patchDirectIrradiance(model, lums, Progress::none()), Progress::none());
  const Hierarchy& h = model.hierarchy();
  // Per patch: irradiance E = B/ρ for grey patches; absorbed (1 − ρ) A E; the glazing's
  // irradiance (direct + gathered over its links) all escapes.
  double absorbed = 0, escaped = 0;
  for (std::size_t p = 0; p < model.mesh().patchCount(); ++p) {
    const double a = model.mesh().area(p);
    const double r = model.mesh().reflectance(p);
    if (r > 0) {
      absorbed += (1 - r) * a * solution.radiosity[h.leafOfPatch()[p]] / r;
    } else {
      double gathered = 0;
      for (std::int32_t n = static_cast<std::int32_t>(h.leafOfPatch()[p]); n >= 0;
           n = h.node(static_cast<std::size_t>(n)).parent)
        for (std::uint32_t k = model.adjacencyStart()[static_cast<std::size_t>(n)];
             k < model.adjacencyStart()[static_cast<std::size_t>(n) + 1]; ++k)
          gathered += model.adjacency()[k].second * solution.radiosity[model.adjacency()[k].first];
      escaped += a * (solution.leafDirect[p] + gathered);
    }
  }
  RecordProperty("balance", std::to_string((absorbed + escaped) / flux));
  // Exact for exact form factors; the row-sum error of the links shows up here.
  EXPECT_NEAR(absorbed + escaped, flux, 0.03 * flux);
}

}  // namespace
}  // namespace luxplan::transport
