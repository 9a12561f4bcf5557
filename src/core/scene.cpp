// SPDX-License-Identifier: MIT
#include "luxplan/core/scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "luxplan/core/error.h"

namespace luxplan {

const char* toString(SurfaceRole role) {
  switch (role) {
    case SurfaceRole::Floor:
      return "floor";
    case SurfaceRole::Wall:
      return "wall";
    case SurfaceRole::Ceiling:
      return "ceiling";
    case SurfaceRole::Furniture:
      return "furniture";
    case SurfaceRole::Door:
      return "door";
    case SurfaceRole::Glazing:
      return "glazing";
    case SurfaceRole::Other:
      return "other";
  }
  return "other";
}

std::optional<SurfaceRole> parseSurfaceRole(const std::string& text) {
  for (SurfaceRole role :
       {SurfaceRole::Floor, SurfaceRole::Wall, SurfaceRole::Ceiling, SurfaceRole::Furniture,
        SurfaceRole::Door, SurfaceRole::Glazing, SurfaceRole::Other})
    if (text == toString(role)) return role;
  return std::nullopt;
}

double defaultReflectance(SurfaceRole role) {
  switch (role) {
    case SurfaceRole::Ceiling:
      return 0.7;
    case SurfaceRole::Wall:
      return 0.5;
    case SurfaceRole::Floor:
      return 0.2;
    case SurfaceRole::Furniture:
      return 0.4;
    case SurfaceRole::Door:
      return 0.4;
    case SurfaceRole::Glazing:
      return 0.0;
    case SurfaceRole::Other:
      return 0.4;
  }
  return 0.4;
}

Mat3 Luminaire::localToWorld() const {
  const Vec3 a = aim.normalized();
  // Minimal rotation taking local −z onto the aim, then the spin about the aim.
  const Mat3 tilt = Eigen::Quaterniond::FromTwoVectors(Vec3(0, 0, -1), a).toRotationMatrix();
  const Mat3 spin =
      Eigen::AngleAxisd(spinDeg * std::numbers::pi / 180.0, Vec3(0, 0, 1)).toRotationMatrix();
  return tilt * spin;
}

std::uint32_t Scene::addMaterial(Material material) {
  m_materials.push_back(std::move(material));
  return static_cast<std::uint32_t>(m_materials.size() - 1);
}

std::uint32_t Scene::materialIndex(const std::string& name, double reflectance) {
  for (std::size_t i = 0; i < m_materials.size(); ++i)
    if (m_materials[i].name == name) return static_cast<std::uint32_t>(i);
  return addMaterial({name, reflectance});
}

std::uint32_t Scene::addElement(SourceElement element) {
  m_elements.push_back(std::move(element));
  return static_cast<std::uint32_t>(m_elements.size() - 1);
}

std::uint32_t Scene::addVertex(const Vec3& position) {
  m_vertices.push_back(position);
  return static_cast<std::uint32_t>(m_vertices.size() - 1);
}

void Scene::addTriangle(std::array<std::uint32_t, 3> vertices, std::uint32_t material,
                        SurfaceRole role, std::int32_t room, std::uint32_t element) {
  LUXPLAN_CHECK(vertices[0] < m_vertices.size() && vertices[1] < m_vertices.size() &&
                vertices[2] < m_vertices.size());
  LUXPLAN_CHECK(material < m_materials.size() && element < m_elements.size());
  m_triangles.push_back(vertices);
  m_faceMaterial.push_back(material);
  m_faceRole.push_back(role);
  m_faceRoom.push_back(room);
  m_faceElement.push_back(element);
}

void Scene::append(const Scene& other) {
  const auto vertexOffset = static_cast<std::uint32_t>(m_vertices.size());
  const auto elementOffset = static_cast<std::uint32_t>(m_elements.size());
  const auto roomOffset = static_cast<std::int32_t>(rooms.size());
  m_vertices.insert(m_vertices.end(), other.m_vertices.begin(), other.m_vertices.end());
  m_elements.insert(m_elements.end(), other.m_elements.begin(), other.m_elements.end());
  std::vector<std::uint32_t> materialMap;
  for (const Material& m : other.m_materials)
    materialMap.push_back(materialIndex(m.name, m.reflectance));
  for (std::size_t t = 0; t < other.m_triangles.size(); ++t) {
    auto tri = other.m_triangles[t];
    for (auto& v : tri) v += vertexOffset;
    const std::int32_t room = other.m_faceRoom[t] < 0 ? -1 : other.m_faceRoom[t] + roomOffset;
    addTriangle(tri, materialMap[other.m_faceMaterial[t]], other.m_faceRole[t], room,
                other.m_faceElement[t] + elementOffset);
  }
  rooms.insert(rooms.end(), other.rooms.begin(), other.rooms.end());
  storeys.insert(storeys.end(), other.storeys.begin(), other.storeys.end());
  luminaires.insert(luminaires.end(), other.luminaires.begin(), other.luminaires.end());
}

Vec3 Scene::faceNormal(std::size_t t) const {
  const auto& tri = m_triangles[t];
  const Vec3 n =
      (m_vertices[tri[1]] - m_vertices[tri[0]]).cross(m_vertices[tri[2]] - m_vertices[tri[0]]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double Scene::faceArea(std::size_t t) const {
  const auto& tri = m_triangles[t];
  return 0.5 * (m_vertices[tri[1]] - m_vertices[tri[0]])
                   .cross(m_vertices[tri[2]] - m_vertices[tri[0]])
                   .norm();
}

std::int32_t Scene::findRoom(const std::string& name) const {
  for (std::size_t i = 0; i < rooms.size(); ++i)
    if (rooms[i].name == name) return static_cast<std::int32_t>(i);
  return -1;
}

std::int32_t Scene::roomAt(const Vec3& position) const {
  for (std::size_t r = 0; r < rooms.size(); ++r) {
    const Room& room = rooms[r];
    if (position.z() >= room.floorZ && position.z() <= room.floorZ + room.height &&
        contains(room.footprint, position.head<2>()))
      return static_cast<std::int32_t>(r);
  }
  return -1;
}

std::int32_t Scene::roomHolding(const Vec3& position) const {
  constexpr double kAboveCeilingM = 0.05;
  for (std::size_t r = 0; r < rooms.size(); ++r) {
    const Room& room = rooms[r];
    if (position.z() >= room.floorZ && position.z() <= room.floorZ + room.height + kAboveCeilingM &&
        contains(room.footprint, position.head<2>()))
      return static_cast<std::int32_t>(r);
  }
  return -1;
}

Eigen::AlignedBox3d Scene::bounds() const {
  Eigen::AlignedBox3d box;
  for (const Vec3& v : m_vertices) box.extend(v);
  return box;
}

}  // namespace luxplan
