// SPDX-License-Identifier: MIT
// UGR in a room by the CIE 117 observer method: one luminaire against the formula written out,
// what counts as in view, occlusion, and the room verdict.
#include "luxplan/compliance/glare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "luxplan/compliance/statistics.h"
#include "luxplan/photometry/ugr.h"

namespace luxplan::compliance {
namespace {

// An isotropic 1000 cd source behind a flat 0.6 × 0.6 m opening, aimed down.
Luminaire panel(const Vec3& position) {
  photometry::Metadata m;
  m.luminousArea = photometry::LuminousArea::fromEulumdat(0.6, 0.6, 0, 0, 0, 0);
  std::vector<std::vector<double>> table(2, std::vector<double>{1000, 1000});
  Luminaire l;
  l.id = "P";
  l.position = position;
  l.photometry = std::make_shared<const photometry::Photometry>(std::vector<double>{0, 360},
                                                                std::vector<double>{0, 180}, table,
                                                                photometry::Symmetry::Axial, m);
  return l;
}

// 4 m ahead and 2 m above the eye: H/R = 0.5, T/R = 0, a node of the Guth table (p = 2.86). The
// luminance is I / (A cos γ), the solid angle A cos γ / r².
TEST(ObserverGlare, OneLuminaireClosedForm) {
  const GlareObserver eye{Vec3(0, 0, 1.2), Vec3(1, 0, 0), 0, ""};
  const std::vector<Luminaire> l = {panel(Vec3(4, 0, 3.2))};
  const std::vector<std::uint8_t> visible = {1};
  const double r2 = 16 + 4, cosGamma = 2 / std::sqrt(r2), p = 2.86;
  const double luminance = 1000 / (0.36 * cosGamma), omega = 0.36 * cosGamma / r2;
  const ObserverGlare seen = observerGlare(l, eye, visible);
  EXPECT_NEAR(seen.ugrSum, luminance * luminance * omega / (p * p), 1e-9 * seen.ugrSum);
  const double lb = 20;
  EXPECT_NEAR(observerUgr(seen.ugrSum, lb),
              8 * std::log10(0.25 / lb * luminance * luminance * omega / (p * p)), 1e-12);
}

TEST(ObserverGlare, OnlyLuminairesAheadAboveTheEyeAndInViewCount) {
  const GlareObserver eye{Vec3(0, 0, 1.2), Vec3(1, 0, 0), 0, ""};
  const std::vector<Luminaire> l = {panel(Vec3(-4, 0, 3.2)),   // behind
                                    panel(Vec3(4, 0, 1.0)),    // below the eye
                                    panel(Vec3(0.5, 0, 3.2)),  // nearly overhead: H/R 4
                                    panel(Vec3(1, 4, 3.2))};   // T/R 4, far to the side
  EXPECT_EQ(observerGlare(l, eye, std::vector<std::uint8_t>(4, 1)).ugrSum, 0.0);
  EXPECT_EQ(observerUgr(0.0, 20), 0.0) << "no luminaire in view rates 0 (reported as < 10)";
}

// A partition between the eye and one of two luminaires: the occluded one leaves the sum, and the
// room's rating drops by 8 log10 of the share the other one keeps.
TEST(ObserverGlare, AnOccludedLuminaireLowersTheRating) {
  const GlareObserver eye{Vec3(0, 0, 1.2), Vec3(1, 0, 0), 0, ""};
  const std::vector<Luminaire> l = {panel(Vec3(4, 0, 3.2)), panel(Vec3(4, 1, 3.2))};
  const double both = observerGlare(l, eye, std::vector<std::uint8_t>{1, 1}).ugrSum;
  const double one = observerGlare(l, eye, std::vector<std::uint8_t>{1, 0}).ugrSum;
  EXPECT_GT(both, one);
  const std::vector<GlareObserver> observers = {eye};
  const RoomGlare open =
      judgeGlare(19.0, observers, std::vector<double>{both}, std::vector<double>{5.0}, "");
  const RoomGlare partitioned =
      judgeGlare(19.0, observers, std::vector<double>{one}, std::vector<double>{5.0}, "");
  EXPECT_NEAR(*open.maximum - *partitioned.maximum, 8 * std::log10(both / one), 1e-12);
  EXPECT_LT(*partitioned.maximum, *open.maximum);
}

TEST(RoomGlare, VerdictAgainstTheLimitAndWhenItCannotBeRated) {
  const std::vector<GlareObserver> observers = {{Vec3(1, 1, 1.2), Vec3(1, 0, 0), 0, ""},
                                                {Vec3(2, 1, 1.2), Vec3(0, 1, 0), 1, ""}};
  // UGR = 8 log10(0.25 / L_b Σ): Σ 4e5, L_b 10 gives 8 log10(1e4) = 32.
  const RoomGlare high =
      judgeGlare(19.0, observers, std::vector<double>{4e5, 40}, std::vector<double>{10, 10}, "");
  EXPECT_NEAR(*high.maximum, 32, 1e-12);
  EXPECT_EQ(high.worst.eye, observers[0].eye);
  EXPECT_EQ(high.verdict, Verdict::Fail);
  const RoomGlare low =
      judgeGlare(19.0, observers, std::vector<double>{40, 400}, std::vector<double>{10, 10}, "");
  EXPECT_NEAR(*low.maximum, 8 * std::log10(10.0), 1e-12);
  EXPECT_EQ(low.worst.direction, observers[1].direction);
  EXPECT_EQ(low.verdict, Verdict::Pass);
  const RoomGlare unrated =
      judgeGlare(19.0, observers, std::vector<double>{40, 40}, std::vector<double>{0, 0}, "");
  EXPECT_EQ(unrated.verdict, Verdict::Unknown);
  EXPECT_FALSE(unrated.maximum);
  const RoomGlare noArea =
      judgeGlare(19.0, observers, std::vector<double>{0, 0}, std::vector<double>{1, 1}, "no area");
  EXPECT_EQ(noArea.verdict, Verdict::Unknown);
  EXPECT_EQ(noArea.note, "no area");
  EXPECT_EQ(
      judgeGlare(std::nullopt, observers, std::vector<double>{0, 0}, std::vector<double>{1, 1}, "")
          .verdict,
      Verdict::NotRequired);
}

// Ez of one isotropic source: I sin ε / (π d²), which is the mean over all horizontal directions
// of the vertical illuminance it gives (checked numerically over 3,600 of them).
TEST(CylindricalIlluminance, IsotropicSourceClosedFormAndMeanOfVerticalIlluminance) {
  Luminaire l;
  l.position = Vec3(0, 0, 3);
  l.photometry = std::make_shared<const photometry::Photometry>(
      photometry::Photometry::isotropic(4000 * std::numbers::pi));
  const double intensity = 1000;
  const Vec3 point(2, 0, 1.2);
  const Vec3 toSource = l.position - point;
  const double d2 = toSource.squaredNorm(), sinEpsilon = toSource.head<2>().norm() / std::sqrt(d2);
  const std::vector<Luminaire> one = {l};
  const double ez = directCylindricalIlluminance(one, point, std::vector<std::uint8_t>{1});
  EXPECT_NEAR(ez, intensity * sinEpsilon / (std::numbers::pi * d2), 1e-9);
  double mean = 0;
  const int n = 3600;
  for (int k = 0; k < n; ++k) {
    const double phi = 2 * std::numbers::pi * (k + 0.5) / n;
    const Vec3 normal(std::cos(phi), std::sin(phi), 0);
    mean += intensity * std::max(0.0, normal.dot(toSource.normalized())) / d2 / n;
  }
  EXPECT_NEAR(ez, mean, 1e-6 * ez);
  EXPECT_EQ(directCylindricalIlluminance(one, point, std::vector<std::uint8_t>{0}), 0.0)
      << "occluded";
  // Statistics and the modelling ratio.
  const CylindricalIlluminance c = cylindricalStatistics(std::vector<double>{100, 150, 200},
                                                         std::vector<double>{300, 300, 300}, 120.0);
  EXPECT_DOUBLE_EQ(c.mean, 150);
  EXPECT_DOUBLE_EQ(c.uniformity, 100.0 / 150);
  EXPECT_DOUBLE_EQ(c.modelling, 0.5);
  EXPECT_EQ(c.verdict, Verdict::Pass);
  EXPECT_EQ(
      cylindricalStatistics(std::vector<double>{100}, std::vector<double>{300}, 120.0).verdict,
      Verdict::Fail);
  EXPECT_EQ(cylindricalStatistics(std::vector<double>{100}, std::vector<double>{300}, std::nullopt)
                .verdict,
            Verdict::NotRequired);
}

// Observers on a 1 m lattice of the room's grid at eye height, four directions each.
TEST(GlareObservers, LatticeOnTheGridAtEyeHeight) {
  Scene scene;
  Room room;
  room.footprint = {{0, 0}, {6, 0}, {6, 4}, {0, 4}};
  room.floorZ = 3;
  room.height = 2.8;
  scene.rooms.push_back(room);
  CalcGrid grid;
  grid.room = 0;
  grid.countU = 10;
  grid.countV = 6;
  grid.spacingU = 0.5;
  grid.spacingV = 0.5;
  for (int v = 0; v < grid.countV; ++v)
    for (int u = 0; u < grid.countU; ++u) {
      grid.points.push_back(Vec3(0.75 + 0.5 * u, 0.75 + 0.5 * v, 3.8));
      grid.cells.push_back({u, v});
    }
  const std::vector<GlareObserver> o = glareObservers(scene, grid, GlareSettings{});
  ASSERT_EQ(o.size(), 5u * 3u * 4u);  // every second cell: u 0, 2, 4, 6, 8; v 0, 2, 4
  for (const GlareObserver& g : o) {
    EXPECT_DOUBLE_EQ(g.eye.z(), 4.2);
    EXPECT_DOUBLE_EQ(g.direction.norm(), 1.0);
    EXPECT_DOUBLE_EQ(g.direction.z(), 0.0);
  }
  EXPECT_DOUBLE_EQ(o[0].eye.y(), 0.75);
  EXPECT_DOUBLE_EQ(o.back().eye.x(), 4.75);
  EXPECT_EQ(eyesOf(o).size(), 15u);
  EXPECT_EQ(o.back().eyeIndex, 14u);
}

// The room's own eye height (standing, 1.6 m), a finer view step and the positions a project
// names: a named position looks every way the lattice does, or along its one view.
TEST(GlareObservers, StandingEyesFinerViewsAndNamedPositions) {
  Scene scene;
  Room room;
  room.footprint = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  room.height = 2.8;
  room.calculation.eyeHeight = 1.6;
  room.calculation.observers = {{"Counter", Vec2(0.3, 1.0), std::nullopt},
                                {"Desk", Vec2(1.5, 0.4), 90.0}};
  scene.rooms.push_back(room);
  CalcGrid grid;
  grid.room = 0;
  grid.countU = grid.countV = 1;
  grid.spacingU = grid.spacingV = 1;
  grid.points = {Vec3(1, 1, 0.8)};
  grid.cells = {{0, 0}};
  GlareSettings settings;
  settings.viewStepDeg = 15;
  const std::vector<GlareObserver> o = glareObservers(scene, grid, settings);
  ASSERT_EQ(o.size(), 24u + 24u + 1u);
  for (const GlareObserver& g : o) EXPECT_DOUBLE_EQ(g.eye.z(), 1.6);
  // Every 15° from +u (the grid's axis, +x here): 0°, 15°, ..., 345°, the main axes among them.
  for (int k = 0; k < 24; ++k) {
    const double a = k * 15 * std::numbers::pi / 180;
    EXPECT_NEAR(o[static_cast<std::size_t>(k)].direction.x(), std::cos(a), 1e-12);
    EXPECT_NEAR(o[static_cast<std::size_t>(k)].direction.y(), std::sin(a), 1e-12);
    EXPECT_TRUE(o[static_cast<std::size_t>(k)].name.empty());
  }
  EXPECT_EQ(o[24].name, "Counter");
  EXPECT_EQ(o[24].eyeIndex, 1u);
  EXPECT_DOUBLE_EQ(o[24].eye.x(), 0.3);
  EXPECT_EQ(o.back().name, "Desk");
  EXPECT_EQ(o.back().eyeIndex, 2u);
  EXPECT_NEAR(o.back().direction.y(), 1.0, 1e-12);
  const std::vector<Vec3> eyes = eyesOf(o);
  ASSERT_EQ(eyes.size(), 3u);
  EXPECT_DOUBLE_EQ(eyes[2].x(), 1.5);
}

}  // namespace
}  // namespace luxplan::compliance
