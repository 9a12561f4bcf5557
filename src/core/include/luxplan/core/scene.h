// SPDX-License-Identifier: MIT
// The building model every module reads: triangles with surface attributes, rooms, storeys,
// luminaires. Lengths in m, z up.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "luxplan/core/geometry.h"

namespace luxplan {

namespace photometry {
class Photometry;  // luxplan/photometry/photometry.h: the photometry module builds on core
}

/// What a surface is to the lighting calculation.
enum class SurfaceRole : std::uint8_t { Floor, Wall, Ceiling, Furniture, Door, Glazing, Other };
const char* toString(SurfaceRole role);
/// Parses "floor", "wall", ... (as written by toString); returns nullopt when unknown.
std::optional<SurfaceRole> parseSurfaceRole(const std::string& text);
/// Default diffuse reflectance for a role when the source gives no material
/// (EN 12464-1 guidance: ceiling 0.7, walls 0.5, floor 0.2, furniture 0.4; glazing 0).
double defaultReflectance(SurfaceRole role);

/// A diffuse material. Reflectance ρ in [0, 1).
struct Material {
  std::string name;
  double reflectance = 0.5;
};

/// The element of the source model a face came from (OBJ group, plan wall, IFC product).
struct SourceElement {
  std::string id;    ///< stable identifier in the source (IFC GlobalId, "Kitchen/wall/2", ...)
  std::string kind;  ///< source class ("obj-group", "plan-wall", "IfcWallStandardCase", ...)
};

/// A glare observer the project places in a room (a desk, a reception counter): the eye above
/// `at` (plan x, y, m), looking along `viewDeg` (azimuth from +x, counter-clockwise) or, when
/// unset, in every direction the room's observers look.
struct NamedObserver {
  std::string name;
  Vec2 at = Vec2::Zero();
  std::optional<double> viewDeg;
};

/// Per-room overrides of the calculation; unset values fall back to the project settings.
struct RoomCalculation {
  std::optional<double> workPlaneHeight;        ///< above the room floor, m
  std::optional<double> borderZone;             ///< excluded band along the walls, m
  std::optional<double> gridSpacing;            ///< forced grid spacing, m
  std::optional<double> targetIlluminance;      ///< required maintained illuminance Em, lx
  std::optional<double> targetUniformity;       ///< required U0 = Emin / Eavg
  std::optional<double> targetWallIlluminance;  ///< required mean on the walls, lx (0: not checked)
  std::optional<double>
      targetCeilingIlluminance;  ///< required mean on the ceiling, lx (0: not checked)
  std::optional<double> targetColourRendering;  ///< required minimum Ra (0: not checked)
  std::optional<double> targetUgrLimit;         ///< UGR_L (0: not checked)
  std::optional<double> targetCylindrical;      ///< required mean cylindrical illuminance Ēz, lx
  std::optional<double> eyeHeight;  ///< glare observers' eyes above the floor, m (1.6 standing)
  std::vector<NamedObserver> observers;  ///< glare observers the project names, besides the lattice
};

/// A room: the space the standard's requirements apply to.
struct Room {
  std::string name;
  std::string longName;  ///< descriptive name (IfcSpace LongName, "Schlafzimmer"); may be empty
  std::string guid;      ///< IFC GlobalId of the space; empty for rooms from other sources
  std::string storey;
  std::string type;    ///< room type key of the requirements table ("office", "corridor", ...)
  Polygon2 footprint;  ///< clear floor outline, counter-clockwise, m
  double floorZ = 0;   ///< finished floor level, m
  double height = 0;   ///< clear height floor to ceiling, m
  RoomCalculation calculation;

  /// What tables and reports show: the name, and the long name after it when it says more
  /// ("4 Schlafzimmer" for an IfcSpace numbered 4).
  std::string label() const {
    return longName.empty() || longName == name ? name : name + " " + longName;
  }
};

/// A building storey.
struct Storey {
  std::string name;
  double elevation = 0;  ///< floor level, m
  double height = 0;     ///< storey height, m (0: unknown)
};

/// A point luminaire: position, orientation and photometry at its nominal flux, times a scale.
struct Luminaire {
  std::string id;
  Vec3 position = Vec3::Zero();  ///< photometric centre, m
  Vec3 aim = Vec3(0, 0, -1);     ///< direction of γ = 0 (nadir), unit vector
  double spinDeg = 0;            ///< rotation of the C0 plane about the aim, degrees
  std::shared_ptr<const photometry::Photometry> photometry;  ///< at the flux to emit, cd
  std::string photometrySource;  ///< "isotropic", "lambertian" or the file path
  double powerW = 0;             ///< electrical input power, W (0: unknown)
  /// Ra given for this luminaire (the luminaire file's "ra"), overriding the photometry's.
  /// Its intensity towards a direction and its Ra are in luxplan/photometry/luminaire.h.
  std::optional<double> colourRenderingOverride;

  /// Rotation from the luminaire frame (aim = −z, C0 = +x) to the world frame.
  Mat3 localToWorld() const;
};

/// The whole model. Faces are parallel arrays indexed by triangle.
class Scene {
 public:
  /// Adds a material and returns its index.
  std::uint32_t addMaterial(Material material);
  /// Index of the material named `name`, adding it with `reflectance` when absent.
  std::uint32_t materialIndex(const std::string& name, double reflectance);
  /// Adds a source element and returns its index.
  std::uint32_t addElement(SourceElement element);
  /// Adds a vertex (m) and returns its index.
  std::uint32_t addVertex(const Vec3& position);
  /// Adds a triangle of existing vertices with its attributes; room −1 when it belongs to none.
  void addTriangle(std::array<std::uint32_t, 3> vertices, std::uint32_t material, SurfaceRole role,
                   std::int32_t room, std::uint32_t element);
  /// Appends `other` (its vertices, faces, materials by name, elements, rooms, storeys,
  /// luminaires), offsetting its room indices.
  void append(const Scene& other);

  std::size_t triangleCount() const { return m_triangles.size(); }
  const std::vector<Vec3>& vertices() const { return m_vertices; }
  const std::vector<std::array<std::uint32_t, 3>>& triangles() const { return m_triangles; }
  const std::vector<std::uint32_t>& faceMaterials() const { return m_faceMaterial; }
  const std::vector<SurfaceRole>& faceRoles() const { return m_faceRole; }
  const std::vector<std::int32_t>& faceRooms() const { return m_faceRoom; }
  const std::vector<std::uint32_t>& faceElements() const { return m_faceElement; }
  std::vector<std::int32_t>& faceRooms() { return m_faceRoom; }
  std::vector<SurfaceRole>& faceRoles() { return m_faceRole; }

  /// Unit normal of triangle `t` (right-hand rule); zero for a degenerate triangle.
  Vec3 faceNormal(std::size_t t) const;
  /// Area of triangle `t` in m².
  double faceArea(std::size_t t) const;
  /// Reflectance of triangle `t`.
  double faceReflectance(std::size_t t) const { return m_materials[m_faceMaterial[t]].reflectance; }

  const std::vector<Material>& materials() const { return m_materials; }
  std::vector<Material>& materials() { return m_materials; }
  const std::vector<SourceElement>& elements() const { return m_elements; }

  std::vector<Room> rooms;
  std::vector<Storey> storeys;
  std::vector<Luminaire> luminaires;

  /// Index of the room named `name`, or −1.
  std::int32_t findRoom(const std::string& name) const;
  /// Index of the first room (scene order) whose prism (footprint, floor to ceiling, bounds
  /// included) holds `position`, or −1.
  std::int32_t roomAt(const Vec3& position) const;
  /// The room that holds a luminaire or a piece of furniture at `position`: as roomAt, with 5 cm
  /// above the ceiling for the photometric centre of a surface-mounted luminaire; −1 when none.
  std::int32_t roomHolding(const Vec3& position) const;
  /// Axis-aligned bounds of all vertices, m.
  Eigen::AlignedBox3d bounds() const;

 private:
  std::vector<Vec3> m_vertices;
  std::vector<std::array<std::uint32_t, 3>> m_triangles;
  std::vector<std::uint32_t> m_faceMaterial;
  std::vector<SurfaceRole> m_faceRole;
  std::vector<std::int32_t> m_faceRoom;
  std::vector<std::uint32_t> m_faceElement;
  std::vector<Material> m_materials;
  std::vector<SourceElement> m_elements;
};

}  // namespace luxplan
