// SPDX-License-Identifier: MIT
// Private to the IFC reader: body representations (IfcShapeRepresentation 'Body') to triangle
// meshes in the product's local coordinates, file length units.
#pragma once

#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "ifc_mesh.h"
#include "ifc_model.h"
#include "step.h"

namespace luxplan::io::ifc {

/// A closed planar outline with holes in its profile plane, file length units.
struct Profile {
  Polygon2 outer;
  std::vector<Polygon2> holes;
};

/// A representation item the reader could not turn into triangles.
struct UnsupportedItem {
  std::uint32_t id = 0;
  std::string type;    ///< IFC type in upper case
  std::string reason;  ///< what was not supported
};

class Geometry {
 public:
  Geometry(const step::File& file, Placements& placements, const Units& units)
      : m_file(file), m_placements(placements), m_units(units) {}

  /// The body of a product's shape (IfcProductDefinitionShape), local coordinates. Items that
  /// cannot be read are recorded in unsupported() and left out.
  Mesh body(const step::Instance& productShape);
  /// The same body as one mesh per representation item (the solids a boolean operation needs
  /// one at a time; mapped items give one part per item of the mapped representation).
  std::vector<Mesh> bodyParts(const step::Instance& productShape);
  /// True when the shape has a body representation (or an unnamed solid one).
  bool hasBody(const step::Instance& productShape) const;

  /// Every unsupported item met so far, once each.
  const std::vector<UnsupportedItem>& unsupported() const { return m_unsupported; }
  /// Boolean operations that could not be done (the first operand was kept), as messages.
  const std::vector<std::string>& booleanProblems() const { return m_booleanProblems; }

  /// A profile definition as an outline with holes; nullopt (and recorded) when unsupported.
  std::optional<Profile> profile(const step::Instance& definition);
  /// A 2D curve as a polyline (arcs discretised); false (and recorded) when unsupported.
  bool curve(const step::Instance& curve, std::vector<Vec2>& out);

 private:
  const step::File& m_file;
  Placements& m_placements;
  Units m_units;
  std::unordered_map<std::uint32_t, Mesh> m_items;     // item id -> local mesh
  std::unordered_map<std::uint32_t, bool> m_reported;  // unsupported ids already listed
  std::vector<UnsupportedItem> m_unsupported;
  std::vector<std::string> m_booleanProblems;

  std::vector<step::Instance> bodyRepresentations(const step::Instance& productShape) const;
  const Mesh& item(const step::Instance& item);
  Mesh computeItem(const step::Instance& item);
  void representation(const step::Instance& shapeRepresentation, Mesh& out);
  void representationParts(const step::Instance& shapeRepresentation, const Transform& transform,
                           std::vector<Mesh>& out);
  Mesh extrusion(const step::Instance& solid);
  void faces(const std::vector<step::Instance>& faces, Mesh& out);
  Mesh triangulatedFaceSet(const step::Instance& set);
  Mesh polygonalFaceSet(const step::Instance& set);
  Mesh boolean(const step::Instance& result);
  Mesh block(const step::Instance& block);
  bool trimmedCurve(const step::Instance& curve, std::vector<Vec2>& out);
  bool indexedPolyCurve(const step::Instance& curve, std::vector<Vec2>& out);
  void unsupported(const step::Instance& item, const std::string& reason);
};

/// Appends a planar polygon with holes (3D loops), triangulated; its normal follows the outer
/// loop's winding (right-hand rule).
void addPolygon(Mesh& mesh, std::vector<Vec3> outer, std::vector<std::vector<Vec3>> holes = {});
/// A prism of `profile` (in the xy plane) swept along `sweep`, outward oriented.
Mesh extrudeProfile(const Profile& profile, const Vec3& sweep);

}  // namespace luxplan::io::ifc
