// SPDX-License-Identifier: MIT
// Discomfort glare in a room by the CIE 117 observer method.
#include "luxplan/compliance/glare.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "luxplan/core/error.h"
#include "luxplan/photometry/luminaire.h"
#include "luxplan/photometry/ugr.h"

namespace luxplan::compliance {

std::vector<GlareObserver> glareObservers(const Scene& scene, const CalcGrid& grid,
                                          const GlareSettings& settings) {
  LUXPLAN_CHECK(settings.spacing > 0);
  LUXPLAN_CHECK(settings.viewStepDeg > 0 && settings.viewStepDeg <= 90);
  LUXPLAN_CHECK(grid.cells.size() == grid.points.size());
  std::vector<GlareObserver> observers;
  if (grid.points.empty()) return observers;
  const Room& room = scene.rooms.at(static_cast<std::size_t>(grid.room));
  const double eyeZ = room.floorZ + room.calculation.eyeHeight.value_or(settings.eyeHeight);
  // The views: from +u counter-clockwise (towards +v) by the step, so the main axes are among them.
  const Vec3 u = Vec3(grid.axisU.x(), grid.axisU.y(), 0).normalized();
  const Vec3 v = Vec3(-u.y(), u.x(), 0);
  const int views = std::max(4, static_cast<int>(std::lround(360.0 / settings.viewStepDeg)));
  std::vector<Vec3> directions;
  for (int k = 0; k < views; ++k) {
    const double a = 2 * std::numbers::pi * k / views;
    directions.push_back(std::cos(a) * u + std::sin(a) * v);
  }
  std::size_t eyes = 0;
  auto lookAround = [&](const Vec3& eye, const std::string& name) {
    for (const Vec3& d : directions) observers.push_back({eye, d, eyes, name});
    ++eyes;
  };
  // Every k-th cell along each axis, centred in the grid, so small rooms keep their middle.
  const int stepU =
      std::max(1, static_cast<int>(std::lround(settings.spacing / std::max(grid.spacingU, 1e-9))));
  const int stepV =
      std::max(1, static_cast<int>(std::lround(settings.spacing / std::max(grid.spacingV, 1e-9))));
  const int firstU = ((grid.countU - 1) % stepU) / 2, firstV = ((grid.countV - 1) % stepV) / 2;
  for (std::size_t k = 0; k < grid.points.size(); ++k) {
    const auto [iu, iv] = grid.cells[k];
    if ((iu - firstU) % stepU != 0 || (iv - firstV) % stepV != 0) continue;
    lookAround(Vec3(grid.points[k].x(), grid.points[k].y(), eyeZ), "");
  }
  // A room too narrow for the lattice still gets its middle point.
  if (observers.empty()) {
    const Vec3& p = grid.points[grid.points.size() / 2];
    lookAround(Vec3(p.x(), p.y(), eyeZ), "");
  }
  for (const NamedObserver& named : room.calculation.observers) {
    const Vec3 eye(named.at.x(), named.at.y(), eyeZ);
    if (!named.viewDeg) {
      lookAround(eye, named.name);
      continue;
    }
    const double a = *named.viewDeg * std::numbers::pi / 180;
    observers.push_back({eye, Vec3(std::cos(a), std::sin(a), 0), eyes++, named.name});
  }
  return observers;
}

std::vector<Vec3> eyesOf(std::span<const GlareObserver> observers) {
  std::vector<Vec3> eyes;
  for (const GlareObserver& o : observers)
    if (o.eyeIndex == eyes.size()) eyes.push_back(o.eye);
  return eyes;
}

ObserverGlare observerGlare(std::span<const Luminaire> luminaires, const GlareObserver& observer,
                            std::span<const std::uint8_t> visible) {
  LUXPLAN_CHECK(visible.size() == luminaires.size());
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  const Vec3 up(0, 0, 1);
  const Vec3 side = observer.direction.cross(up).normalized();
  ObserverGlare out;
  for (std::size_t i = 0; i < luminaires.size(); ++i) {
    if (!visible[i]) continue;
    const Luminaire& l = luminaires[i];
    const Vec3 toLuminaire = l.position - observer.eye;
    const double ahead = toLuminaire.dot(observer.direction), height = toLuminaire.dot(up);
    if (ahead <= 0 || height < 0) continue;  // behind the eye, or below its horizon
    const std::optional<double> index =
        photometry::guthPositionIndex(height / ahead, std::abs(toLuminaire.dot(side)) / ahead);
    if (!index) continue;  // out of the field the position index covers
    const double distance = toLuminaire.norm();
    const Vec3 local = l.localToWorld().transpose() * (-toLuminaire / distance);
    const double intensity = l.photometry->intensity(local);
    if (intensity <= 0) continue;
    const photometry::LuminousArea& area = l.photometry->metadata().luminousArea;
    if (area.empty()) {
      out.withoutArea.push_back(i);
      continue;
    }
    const double gammaDeg = std::acos(std::clamp(-local.z(), -1.0, 1.0)) * kRadToDeg;
    const double cDeg = std::atan2(local.y(), local.x()) * kRadToDeg;
    const double projected = area.projectedArea(cDeg, gammaDeg);
    if (projected <= 0) continue;
    out.ugrSum += photometry::ugrTerm(intensity, projected, distance, *index);
  }
  return out;
}

double observerUgr(double ugrSum, double backgroundLuminance) {
  if (!(ugrSum > 0) || !(backgroundLuminance > 0)) return 0;
  return std::max(0.0, photometry::unifiedGlareRating(ugrSum, backgroundLuminance));
}

Verdict glareVerdict(const RoomGlare& glare) {
  if (!glare.limit) return Verdict::NotRequired;
  if (!glare.maximum) return Verdict::Unknown;
  return *glare.maximum <= *glare.limit ? Verdict::Pass : Verdict::Fail;
}

RoomGlare judgeGlare(std::optional<double> limit, std::span<const GlareObserver> observers,
                     std::span<const double> sums, std::span<const double> backgrounds,
                     const std::string& unrated) {
  LUXPLAN_CHECK(sums.size() == observers.size() && backgrounds.size() == observers.size());
  RoomGlare glare;
  glare.limit = limit;
  glare.views.assign(observers.begin(), observers.end());
  if (!unrated.empty() || observers.empty()) {
    glare.note = unrated.empty() ? "the room has no observer position" : unrated;
  } else {
    for (std::size_t i = 0; i < observers.size(); ++i) {
      if (sums[i] > 0 && !(backgrounds[i] > 0)) {
        glare.maximum.reset();
        glare.note = "an observer sees a luminaire but no light from the room's surfaces (L_b = 0)";
        break;
      }
      const double ugr = observerUgr(sums[i], backgrounds[i]);
      if (!glare.maximum || ugr > *glare.maximum) {
        glare.maximum = ugr;
        glare.worst = observers[i];
      }
    }
    if (glare.maximum) glare.backgrounds.assign(backgrounds.begin(), backgrounds.end());
  }
  glare.verdict = glareVerdict(glare);
  return glare;
}

double directCylindricalIlluminance(std::span<const Luminaire> luminaires, const Vec3& point,
                                    std::span<const std::uint8_t> visible) {
  LUXPLAN_CHECK(visible.size() == luminaires.size());
  double sum = 0;
  for (std::size_t i = 0; i < luminaires.size(); ++i) {
    if (!visible[i]) continue;
    const Luminaire& l = luminaires[i];
    const Vec3 toPoint = point - l.position;
    const double d2 = toPoint.squaredNorm();
    if (d2 <= 0) continue;
    const double d = std::sqrt(d2);
    const double sinEpsilon = toPoint.head<2>().norm() / d;
    sum += photometry::intensityTowards(l, toPoint / d) * sinEpsilon / (std::numbers::pi * d2);
  }
  return sum;
}

CylindricalIlluminance cylindricalStatistics(std::span<const double> cylindrical,
                                             std::span<const double> horizontal,
                                             std::optional<double> target) {
  LUXPLAN_CHECK(cylindrical.size() == horizontal.size());
  CylindricalIlluminance c;
  c.target = target;
  c.points = cylindrical.size();
  if (c.points > 0) {
    double sumZ = 0, sumH = 0;
    for (std::size_t i = 0; i < c.points; ++i) sumZ += cylindrical[i], sumH += horizontal[i];
    c.mean = sumZ / static_cast<double>(c.points);
    c.minimum = *std::min_element(cylindrical.begin(), cylindrical.end());
    c.uniformity = c.mean > 0 ? c.minimum / c.mean : 0;
    c.horizontal = sumH / static_cast<double>(c.points);
    c.modelling = c.horizontal > 0 ? c.mean / c.horizontal : 0;
  }
  c.verdict = cylindricalVerdict(c);
  return c;
}

Verdict cylindricalVerdict(const CylindricalIlluminance& c) {
  if (!c.target) return Verdict::NotRequired;
  if (c.points == 0) return Verdict::Unknown;
  return c.mean >= *c.target ? Verdict::Pass : Verdict::Fail;
}

}  // namespace luxplan::compliance
