// SPDX-License-Identifier: MIT
#include "luxplan/io/obj_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <sstream>
#include <vector>

namespace luxplan::io {
namespace {

// OBJ names may not contain white space.
std::string objName(const std::string& text) {
  std::string out;
  for (char c : text) out += std::isspace(static_cast<unsigned char>(c)) ? '_' : c;
  return out.empty() ? "_" : out;
}

}  // namespace

ObjText sceneObj(const Scene& scene, const std::string& source, const std::string& mtlName) {
  std::ostringstream mtl;
  mtl << "# luxplan convert " << source << ": diffuse reflectance as grey Kd\n";
  for (const Material& m : scene.materials())
    mtl << fmt::format("newmtl {}\nKd {:.4f} {:.4f} {:.4f}\n", objName(m.name), m.reflectance,
                       m.reflectance, m.reflectance);

  std::ostringstream obj;
  obj << "# luxplan convert " << source
      << "\n# metres, z up (read it back with z as the up axis)\n";
  obj << "mtllib " << mtlName << "\n";
  for (const Vec3& v : scene.vertices())
    obj << fmt::format("v {:.6f} {:.6f} {:.6f}\n", v.x(), v.y(), v.z());
  // Faces grouped by room (faces outside every room last), then by material.
  std::vector<std::size_t> order(scene.triangleCount());
  for (std::size_t t = 0; t < order.size(); ++t) order[t] = t;
  auto roomKey = [&](std::size_t t) {
    const auto r = scene.faceRooms()[t];
    return r < 0 ? static_cast<long>(scene.rooms.size()) : static_cast<long>(r);
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (roomKey(a) != roomKey(b)) return roomKey(a) < roomKey(b);
    return scene.faceMaterials()[a] < scene.faceMaterials()[b];
  });
  long group = -1;
  std::uint32_t current = UINT32_MAX;
  for (std::size_t t : order) {
    if (roomKey(t) != group) {
      group = roomKey(t);
      obj << "g "
          << (group < static_cast<long>(scene.rooms.size())
                  ? objName(scene.rooms[static_cast<std::size_t>(group)].name)
                  : std::string("outside_rooms"))
          << "\n";
      current = UINT32_MAX;
    }
    if (scene.faceMaterials()[t] != current) {
      current = scene.faceMaterials()[t];
      obj << "usemtl " << objName(scene.materials()[current].name) << "\n";
    }
    const auto& tri = scene.triangles()[t];
    obj << fmt::format("f {} {} {}\n", tri[0] + 1, tri[1] + 1, tri[2] + 1);
  }
  return {obj.str(), mtl.str()};
}

}  // namespace luxplan::io
