// SPDX-License-Identifier: MIT
// The luminous opening of a luminaire as a shape, and its area seen from a direction.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {

const char* toString(LuminousArea::Shape shape) {
  switch (shape) {
    case LuminousArea::Shape::None:
      return "none";
    case LuminousArea::Shape::Box:
      return "rectangular";
    case LuminousArea::Shape::Disc:
      return "round";
    case LuminousArea::Shape::Ellipse:
      return "elliptical";
    case LuminousArea::Shape::Sphere:
      return "sphere";
    case LuminousArea::Shape::Ellipsoid:
      return "ellipsoid";
    case LuminousArea::Shape::CylinderAlongX:
      return "horizontal cylinder along C0-C180";
    case LuminousArea::Shape::CylinderAlongY:
      return "horizontal cylinder along C90-C270";
  }
  return "none";
}

namespace {

LuminousArea makeArea(LuminousArea::Shape shape, double sizeX, double sizeY, double height) {
  LuminousArea a;
  a.shape = shape;
  a.sizeX = sizeX;
  a.sizeY = sizeY;
  a.heightC0 = a.heightC90 = a.heightC180 = a.heightC270 = height;
  return a;
}

}  // namespace

// LM-63-2002 Table 1, with the length along x (0–180°) and the width along y (90–270°).
LuminousArea LuminousArea::fromIes(double width, double length, double height) {
  using S = Shape;
  const double w = std::abs(width), l = std::abs(length), h = std::abs(height);
  if (w == 0 && l == 0 && h == 0) return {};
  if (width < 0 && length == 0) {
    if (height < 0) return makeArea(S::Sphere, w, w, w);
    return makeArea(S::Disc, w, w, h);  // a vertical cylinder when h > 0
  }
  if (width < 0 && length < 0 && w == l && height >= 0) return makeArea(S::Disc, w, w, h);
  if (width == 0 && length > 0 && height < 0) return makeArea(S::CylinderAlongX, l, h, 0);
  if (width > 0 && length == 0 && height < 0) return makeArea(S::CylinderAlongY, h, w, 0);
  if ((width < 0) != (length < 0)) return makeArea(height < 0 ? S::Ellipsoid : S::Ellipse, l, w, h);
  // Rectangular (with luminous sides when h > 0); a combination Table 1 does not list is read as
  // the box of its absolute values.
  if (l == 0 && w == 0) return {};
  return makeArea(S::Box, l, w, h);
}

// EULUMDAT: the length along C90–C270, the width (0 for a round area) along C0–C180.
LuminousArea LuminousArea::fromEulumdat(double length, double width, double heightC0,
                                        double heightC90, double heightC180, double heightC270) {
  length = std::abs(length);
  width = std::abs(width);
  if (length == 0 && width == 0) return {};
  LuminousArea a;
  if (width == 0) {
    // A round area has one side: the mean of the four heights stands for it.
    a = makeArea(
        Shape::Disc, length, length,
        (std::abs(heightC0) + std::abs(heightC90) + std::abs(heightC180) + std::abs(heightC270)) /
            4);
    return a;
  }
  a.shape = Shape::Box;
  a.sizeX = width;
  a.sizeY = length;
  a.heightC0 = std::abs(heightC0);
  a.heightC90 = std::abs(heightC90);
  a.heightC180 = std::abs(heightC180);
  a.heightC270 = std::abs(heightC270);
  return a;
}

double LuminousArea::projectedArea(double cDeg, double gammaDeg) const {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  constexpr double kQuarterPi = std::numbers::pi / 4;
  const double c = cDeg * kDegToRad, g = gammaDeg * kDegToRad;
  const double sinG = std::sin(g), cosG = std::abs(std::cos(g));
  const double cosC = std::cos(c), sinC = std::sin(c);
  // The unit direction towards the observer, in the luminaire's frame.
  const double dx = sinG * cosC, dy = sinG * sinC, dz = std::cos(g);
  switch (shape) {
    case Shape::None:
      return 0;
    case Shape::Box:
      return sizeX * sizeY * cosG + sinG * (std::max(cosC, 0.0) * sizeY * heightC0 +
                                            std::max(-cosC, 0.0) * sizeY * heightC180 +
                                            std::max(sinC, 0.0) * sizeX * heightC90 +
                                            std::max(-sinC, 0.0) * sizeX * heightC270);
    case Shape::Disc:
      return kQuarterPi * sizeX * sizeX * cosG + sizeX * heightC0 * sinG;
    case Shape::Ellipse:
      // The side, seen horizontally from azimuth C, is as wide as the ellipse across that azimuth.
      return kQuarterPi * sizeX * sizeY * cosG +
             heightC0 * sinG * std::hypot(sizeX * sinC, sizeY * cosC);
    case Shape::Sphere:
      return kQuarterPi * sizeX * sizeX;
    case Shape::Ellipsoid: {
      // An ellipsoid of semi-axes a, b, c projects to an ellipse of area π √((bc dx)² + (ac dy)² +
      // (ab dz)²).
      const double a = sizeX / 2, b = sizeY / 2, h = heightC0 / 2;
      return std::numbers::pi *
             std::sqrt((b * h * dx) * (b * h * dx) + (a * h * dy) * (a * h * dy) +
                       (a * b * dz) * (a * b * dz));
    }
    case Shape::CylinderAlongX:
      return sizeX * sizeY * std::sqrt(std::max(0.0, 1 - dx * dx)) +
             kQuarterPi * sizeY * sizeY * std::abs(dx);
    case Shape::CylinderAlongY:
      return sizeY * sizeX * std::sqrt(std::max(0.0, 1 - dy * dy)) +
             kQuarterPi * sizeX * sizeX * std::abs(dy);
  }
  return 0;
}

}  // namespace luxplan::photometry
