// SPDX-License-Identifier: MIT
// Private to the IFC reader: units and placements of an IFC file (IfcUnitAssignment,
// IfcLocalPlacement chains, IfcAxis2Placement2D/3D, IfcCartesianTransformationOperator3D).
// Coordinates stay in the file's length unit here; the reader scales to metres at the end.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <unordered_map>

#include "luxplan/core/geometry.h"
#include "step.h"

namespace luxplan::io::ifc {

/// A placement or mapping transform in file length units (affine: mapped items may scale).
using Transform = Eigen::Affine3d;

/// The project's units (IfcProject.UnitsInContext).
struct Units {
  double metresPerLength = 1.0;      ///< m per file length unit (MILLI METRE: 0.001)
  double squareMetresPerArea = 1.0;  ///< m² per file area unit
  double radiansPerAngle = 1.0;      ///< rad per file plane angle unit (DEGREE: π/180)
  std::string lengthName = "m";      ///< for reports: "mm", "m", "ft", ...
  std::string areaName = "m²";
  std::string angleName = "rad";
};

/// Reads IfcProject's unit assignment; SI metres, square metres and radians where it is silent.
Units readUnits(const step::File& file);

/// Resolves placements and direction entities, caching each IfcLocalPlacement's world transform.
class Placements {
 public:
  explicit Placements(const step::File& file) : m_file(file) {}

  /// World transform of an IfcObjectPlacement (IfcLocalPlacement chain); throws on a cycle.
  const Transform& world(const step::Instance& placement);
  /// IfcAxis2Placement3D or IfcAxis2Placement2D as a transform.
  Transform axisPlacement(const step::Instance& placement) const;
  /// IfcCartesianTransformationOperator3D (and its non-uniform subtype) as a transform.
  Transform transformationOperator(const step::Instance& op) const;
  /// IfcCartesianPoint as 3D (a 2D point gets z = 0).
  Vec3 point(const step::Instance& point) const;
  /// IfcDirection normalised (2D gets z = 0); throws on a zero vector.
  Vec3 direction(const step::Instance& direction) const;

 private:
  const step::File& m_file;
  std::unordered_map<std::uint32_t, Transform> m_world;
  std::unordered_map<std::uint32_t, int> m_visiting;
};

}  // namespace luxplan::io::ifc
