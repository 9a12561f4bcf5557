// SPDX-License-Identifier: MIT
#include "ifc_model.h"

#include <cmath>

#include "luxplan/core/text.h"

namespace luxplan::io::ifc {
namespace {

double siPrefix(const std::string& prefix) {
  static const std::pair<const char*, double> kPrefixes[] = {
      {"EXA", 1e18},  {"PETA", 1e15},  {"TERA", 1e12},   {"GIGA", 1e9},
      {"MEGA", 1e6},  {"KILO", 1e3},   {"HECTO", 1e2},   {"DECA", 1e1},
      {"DECI", 1e-1}, {"CENTI", 1e-2}, {"MILLI", 1e-3},  {"MICRO", 1e-6},
      {"NANO", 1e-9}, {"PICO", 1e-12}, {"FEMTO", 1e-15}, {"ATTO", 1e-18}};
  for (const auto& [name, factor] : kPrefixes)
    if (prefix == name) return factor;
  return 1.0;
}

std::string prefixSymbol(const std::string& prefix) {
  if (prefix == "MILLI") return "m";
  if (prefix == "CENTI") return "c";
  if (prefix == "DECI") return "d";
  if (prefix == "KILO") return "k";
  return prefix.empty() ? "" : toLower(prefix) + " ";
}

struct UnitFactor {
  double factor = 1.0;  // SI base per unit
  std::string name;
};

// SI factor of a named unit: IfcSIUnit (prefix to the power of the unit's dimension) or
// IfcConversionBasedUnit (its measure with unit, recursively).
UnitFactor unitFactor(const step::Instance& unit, int depth = 0) {
  if (depth > 8) unit.fail("unit conversion nests too deeply");
  if (unit.is("IFCSIUNIT")) {
    unit.expectAtLeast(4);
    const std::string type = unit.enumeration(1);
    const std::string prefix = unit.enumeration(2);
    const std::string name = unit.enumeration(3);
    const int power = type == "AREAUNIT" ? 2 : type == "VOLUMEUNIT" ? 3 : 1;
    UnitFactor f;
    f.factor = std::pow(siPrefix(prefix), power);
    if (name == "METRE")
      f.name = prefixSymbol(prefix) + "m";
    else if (name == "SQUARE_METRE")
      f.name = prefixSymbol(prefix) + "m²";
    else if (name == "RADIAN")
      f.name = "rad";
    else
      f.name = toLower(prefix.empty() ? name : prefix + " " + name);
    return f;
  }
  if (unit.is("IFCCONVERSIONBASEDUNIT") || unit.is("IFCCONVERSIONBASEDUNITWITHOFFSET")) {
    unit.expectAtLeast(4);
    const step::Instance measure = unit.ref(3);
    measure.expectAtLeast(2);
    const double value = measure.number(0);
    const UnitFactor base = unitFactor(measure.ref(1), depth + 1);
    if (!(value > 0) || !std::isfinite(value))
      measure.fail("the conversion factor must be positive");
    return {value * base.factor, toLower(unit.string(2))};
  }
  return {1.0, ""};
}

}  // namespace

Units readUnits(const step::File& file) {
  Units units;
  std::optional<step::Instance> assignment;
  for (auto id : file.ofType("IFCPROJECT")) {
    const step::Instance project(file, id);
    project.expectAtLeast(9);
    assignment = project.optionalRef(8);
    break;
  }
  if (!assignment)
    for (auto id : file.ofType("IFCUNITASSIGNMENT")) {
      assignment = step::Instance(file, id);
      break;
    }
  if (!assignment) return units;
  for (const step::Instance& unit : assignment->refs(0)) {
    if (!unit.is("IFCSIUNIT") && !unit.is("IFCCONVERSIONBASEDUNIT") &&
        !unit.is("IFCCONVERSIONBASEDUNITWITHOFFSET"))
      continue;
    const std::string type = unit.enumeration(1);
    const UnitFactor f = unitFactor(unit);
    if (type == "LENGTHUNIT") {
      units.metresPerLength = f.factor;
      units.lengthName = f.name;
    } else if (type == "AREAUNIT") {
      units.squareMetresPerArea = f.factor;
      units.areaName = f.name;
    } else if (type == "PLANEANGLEUNIT") {
      units.radiansPerAngle = f.factor;
      units.angleName = f.name;
    }
  }
  return units;
}

Vec3 Placements::point(const step::Instance& point) const {
  if (!point.is("IFCCARTESIANPOINT")) point.fail("expected an IfcCartesianPoint");
  const auto c = point.numbers(0);
  if (c.size() < 2 || c.size() > 3) point.fail("a point needs 2 or 3 coordinates");
  return {c[0], c[1], c.size() == 3 ? c[2] : 0.0};
}

Vec3 Placements::direction(const step::Instance& direction) const {
  if (!direction.is("IFCDIRECTION")) direction.fail("expected an IfcDirection");
  const auto c = direction.numbers(0);
  if (c.size() < 2 || c.size() > 3) direction.fail("a direction needs 2 or 3 components");
  const Vec3 d(c[0], c[1], c.size() == 3 ? c[2] : 0.0);
  if (d.norm() < 1e-12) direction.fail("the direction is a zero vector");
  return d.normalized();
}

namespace {
// Orthonormal frame from an axis and a reference direction (IFC's FirstProjAxis logic).
Mat3 frame(const Vec3& axis, const Vec3& reference) {
  const Vec3 z = axis.normalized();
  Vec3 x = reference - reference.dot(z) * z;
  if (x.norm() < 1e-9) {
    x = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    x = x - x.dot(z) * z;
  }
  x.normalize();
  Mat3 m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  return m;
}
}  // namespace

Transform Placements::axisPlacement(const step::Instance& placement) const {
  Transform t = Transform::Identity();
  if (placement.is("IFCAXIS2PLACEMENT3D")) {
    placement.expectAtLeast(3);
    const Vec3 axis = placement.isUnset(1) ? Vec3::UnitZ() : direction(placement.ref(1));
    const Vec3 ref = placement.isUnset(2) ? Vec3::UnitX() : direction(placement.ref(2));
    t.linear() = frame(axis, ref);
    t.translation() = point(placement.ref(0));
  } else if (placement.is("IFCAXIS2PLACEMENT2D")) {
    placement.expectAtLeast(2);
    const Vec3 ref = placement.isUnset(1) ? Vec3::UnitX() : direction(placement.ref(1));
    t.linear() = frame(Vec3::UnitZ(), Vec3(ref.x(), ref.y(), 0));
    t.translation() = point(placement.ref(0));
  } else {
    placement.fail("expected an IfcAxis2Placement3D or IfcAxis2Placement2D");
  }
  return t;
}

Transform Placements::transformationOperator(const step::Instance& op) const {
  // IfcCartesianTransformationOperator(Axis1, Axis2, LocalOrigin, Scale) + 3D: Axis3
  // (+ NonUniform: Scale2, Scale3). Base axes per the schema's BaseAxis function.
  op.expectAtLeast(4);
  const bool is3d = op.type().find("3D") != std::string::npos;
  const Vec3 z = is3d && !op.isUnset(4) ? direction(op.ref(4)) : Vec3::UnitZ();
  const Vec3 x1 = op.isUnset(0) ? Vec3::UnitX() : direction(op.ref(0));
  Mat3 m = frame(z, x1);
  if (!op.isUnset(1)) {
    // Axis2 orthogonalised against z and x (it only fixes the handedness in practice).
    const Vec3 y = direction(op.ref(1));
    if (y.dot(m.col(1)) < 0) m.col(1) = -m.col(1);
  }
  const double scale = op.isUnset(3) ? 1.0 : op.number(3);
  double scaleY = scale, scaleZ = scale;
  if (op.type().find("NONUNIFORM") != std::string::npos) {
    if (!op.isUnset(5)) scaleY = op.number(5);
    if (!op.isUnset(6)) scaleZ = op.number(6);
  }
  if (!(scale > 0) || !(scaleY > 0) || !(scaleZ > 0)) op.fail("the scale must be positive");
  Transform t = Transform::Identity();
  t.linear() = m * Eigen::DiagonalMatrix<double, 3>(scale, scaleY, scaleZ);
  t.translation() = point(op.ref(2));
  return t;
}

const Transform& Placements::world(const step::Instance& placement) {
  if (auto it = m_world.find(placement.id()); it != m_world.end()) return it->second;
  if (m_visiting[placement.id()]++) placement.fail("the placement refers to itself (a cycle)");
  Transform t = Transform::Identity();
  if (placement.is("IFCLOCALPLACEMENT")) {
    placement.expectAtLeast(2);
    Transform parent = Transform::Identity();
    if (auto rel = placement.optionalRef(0)) parent = world(*rel);
    t = parent * axisPlacement(placement.ref(1));
  } else {
    placement.fail("only IfcLocalPlacement is supported as an object placement");
  }
  m_visiting.erase(placement.id());
  return m_world.emplace(placement.id(), t).first->second;
}

}  // namespace luxplan::io::ifc
