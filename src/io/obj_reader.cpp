// SPDX-License-Identifier: MIT
#include "luxplan/io/obj_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "luxplan/core/error.h"
#include "luxplan/core/text.h"

namespace luxplan::io {

double metresPer(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Millimetre:
      return 0.001;
    case LengthUnit::Centimetre:
      return 0.01;
    case LengthUnit::Metre:
      return 1.0;
    case LengthUnit::Foot:
      return 0.3048;
  }
  return 1.0;
}

LengthUnit parseLengthUnit(const std::string& text, const std::string& context) {
  if (text == "mm") return LengthUnit::Millimetre;
  if (text == "cm") return LengthUnit::Centimetre;
  if (text == "m") return LengthUnit::Metre;
  if (text == "ft") return LengthUnit::Foot;
  throw Error(context, "unknown length unit \"" + text + "\" (use mm, cm, m or ft)");
}

namespace {

struct MtlMaterial {
  double reflectance = -1;  // < 0: no Kd given
  bool emissive = false;
};

// Reads lines, joining backslash continuations, counting the physical line of each.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : m_in(in) {}
  bool next(std::string& line, int& lineNumber) {
    line.clear();
    std::string part;
    bool any = false;
    while (std::getline(m_in, part)) {
      ++m_line;
      any = true;
      if (!part.empty() && part.back() == '\r') part.pop_back();
      if (!part.empty() && part.back() == '\\') {
        part.pop_back();
        line += part + " ";
        continue;
      }
      line += part;
      break;
    }
    lineNumber = m_line;
    return any;
  }

 private:
  std::istream& m_in;
  int m_line = 0;
};

double parseNumber(const std::string& token, const std::string& file, int line) {
  double value = 0;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (!token.empty() && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || !std::isfinite(value))
    throw Error(file, line, "expected a finite number, found \"" + token + "\"");
  return value;
}

double luminanceOf(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }

// The library an OBJ file's `mtllib` line (`where`: file:line) names.
std::map<std::string, MtlMaterial> readMtl(const std::filesystem::path& file,
                                           const std::string& where, Diagnostics& diagnostics) {
  std::map<std::string, MtlMaterial> materials;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    diagnostics.warn(where + ": material library " + file.string() +
                     " not found; default reflectances by role are used");
    return materials;
  }
  std::istringstream in(readTextFile(file));
  LineReader reader(in);
  std::string text;
  int line = 0;
  MtlMaterial* current = nullptr;
  while (reader.next(text, line)) {
    std::istringstream ss(text);
    std::string keyword;
    if (!(ss >> keyword) || keyword[0] == '#') continue;
    if (keyword == "newmtl") {
      std::string rest;
      std::getline(ss, rest);
      current = &materials[trim(rest)];
      continue;
    }
    if (keyword != "Kd" && keyword != "Ke") continue;
    if (!current) throw Error(file.string(), line, keyword + " before any newmtl");
    std::string tokens[3];
    int count = 0;
    while (count < 3 && ss >> tokens[count]) ++count;
    if (count == 0) throw Error(file.string(), line, keyword + " needs a colour");
    double rgb[3];
    for (int i = 0; i < count; ++i) rgb[i] = parseNumber(tokens[i], file.string(), line);
    for (int i = count; i < 3; ++i) rgb[i] = rgb[0];  // "Kd 0.5" means grey
    if (keyword == "Kd") {
      const double rho = luminanceOf(rgb[0], rgb[1], rgb[2]);
      if (rho < 0) throw Error(file.string(), line, "negative Kd");
      if (rho >= 1) {
        diagnostics.warn(file.string() + ":" + std::to_string(line) + ": Kd gives reflectance " +
                         std::to_string(rho) + " >= 1, clamped to 0.95");
      }
      current->reflectance = std::min(rho, 0.95);
    } else if (rgb[0] > 0 || rgb[1] > 0 || rgb[2] > 0) {
      current->emissive = true;
    }
  }
  return materials;
}

// A role spelled out by a group, object or material name, if any.
std::optional<SurfaceRole> roleFromName(const std::string& name) {
  const std::string n = toLower(name);
  auto has = [&](const char* word) { return n.find(word) != std::string::npos; };
  if (has("glass") || has("glazing") || has("window")) return SurfaceRole::Glazing;
  if (has("door")) return SurfaceRole::Door;
  if (has("ceiling")) return SurfaceRole::Ceiling;
  if (has("floor")) return SurfaceRole::Floor;
  if (has("wall")) return SurfaceRole::Wall;
  if (has("furniture") || has("table") || has("chair") || has("desk") || has("sofa") ||
      has("bed") || has("shelf") || has("cabinet"))
    return SurfaceRole::Furniture;
  return std::nullopt;
}

int resolveIndex(const std::string& token, std::size_t count, const std::string& file, int line) {
  const std::string first = token.substr(0, token.find('/'));
  long value = 0;
  auto [ptr, ec] = std::from_chars(first.data(), first.data() + first.size(), value);
  if (ec != std::errc() || ptr != first.data() + first.size() || value == 0)
    throw Error(file, line, "bad vertex index \"" + token + "\"");
  const long resolved = value > 0 ? value - 1 : static_cast<long>(count) + value;
  if (resolved < 0 || resolved >= static_cast<long>(count))
    throw Error(file, line,
                "vertex index " + std::to_string(value) + " out of range (" +
                    std::to_string(count) + " vertices defined so far)");
  return static_cast<int>(resolved);
}

struct PendingFace {
  std::array<std::uint32_t, 3> vertices;
  std::string material;
  std::uint32_t element;
  std::optional<SurfaceRole> namedRole;
};

}  // namespace

Scene readObj(const std::filesystem::path& file, const ObjOptions& options,
              Diagnostics& diagnostics) {
  const std::string name = file.string();
  std::istringstream in(readTextFile(file));
  const double scale = metresPer(options.unit);

  Scene scene;
  std::map<std::string, MtlMaterial> library;
  std::vector<Vec3> positions;
  std::vector<PendingFace> faces;
  std::map<std::string, std::uint32_t> elementIndex;
  std::string group = "default", object, material;
  std::uint32_t currentElement = 0;
  bool elementDirty = true;
  std::size_t degenerate = 0, emissiveFaces = 0;

  auto element = [&]() {
    if (elementDirty) {
      const std::string id = object.empty() ? group : object + "/" + group;
      auto [it, inserted] = elementIndex.try_emplace(id, 0);
      if (inserted) it->second = scene.addElement({id, "obj-group"});
      currentElement = it->second;
      elementDirty = false;
    }
    return currentElement;
  };

  LineReader reader(in);
  std::string text;
  int line = 0;
  while (reader.next(text, line)) {
    std::istringstream ss(text);
    std::string keyword;
    if (!(ss >> keyword) || keyword[0] == '#') continue;
    if (keyword == "v") {
      std::string t[3];
      if (!(ss >> t[0] >> t[1] >> t[2])) throw Error(name, line, "vertex needs x y z");
      Vec3 p(parseNumber(t[0], name, line), parseNumber(t[1], name, line),
             parseNumber(t[2], name, line));
      if (options.yUp) p = Vec3(p.x(), -p.z(), p.y());
      positions.push_back(p * scale);
    } else if (keyword == "f") {
      std::vector<int> polygon;
      std::string token;
      while (ss >> token) polygon.push_back(resolveIndex(token, positions.size(), name, line));
      if (polygon.size() < 3) throw Error(name, line, "face needs at least 3 vertices");
      // Fan triangulation of planar convex polygons is exact; non-convex ones go through CDT in
      // their own plane.
      std::vector<std::array<int, 3>> tris;
      if (polygon.size() == 3) {
        tris.push_back({polygon[0], polygon[1], polygon[2]});
      } else {
        Vec3 normal = Vec3::Zero();  // Newell's method
        for (std::size_t i = 0; i < polygon.size(); ++i) {
          const Vec3& a = positions[polygon[i]];
          const Vec3& b = positions[polygon[(i + 1) % polygon.size()]];
          normal += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                         (a.x() - b.x()) * (a.y() + b.y()));
        }
        if (normal.norm() == 0) {
          ++degenerate;
          continue;
        }
        normal.normalize();
        const Vec3 u =
            (std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(normal).normalized();
        const Vec3 v = normal.cross(u);
        Polygon2 flat;
        for (int idx : polygon) flat.emplace_back(positions[idx].dot(u), positions[idx].dot(v));
        if (!isSimple(flat)) {
          ++degenerate;
          continue;
        }
        for (const auto& t : triangulate(flat))
          tris.push_back({polygon[t[0]], polygon[t[1]], polygon[t[2]]});
      }
      for (const auto& t : tris) {
        const Vec3 n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
        if (n.norm() < 1e-12) {
          ++degenerate;
          continue;
        }
        std::optional<SurfaceRole> named = roleFromName(material);
        if (!named) named = roleFromName(group);
        if (!named) named = roleFromName(object);
        faces.push_back({{static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
                          static_cast<std::uint32_t>(t[2])},
                         material,
                         element(),
                         named});
        if (auto it = library.find(material); it != library.end() && it->second.emissive)
          ++emissiveFaces;
      }
    } else if (keyword == "g") {
      std::string rest;
      std::getline(ss, rest);
      group = trim(rest).empty() ? "default" : trim(rest);
      elementDirty = true;
    } else if (keyword == "o") {
      std::string rest;
      std::getline(ss, rest);
      object = trim(rest);
      elementDirty = true;
    } else if (keyword == "usemtl") {
      std::string rest;
      std::getline(ss, rest);
      material = trim(rest);
      if (!library.count(material))
        diagnostics.warn(name + ":" + std::to_string(line) + ": material \"" + material +
                         "\" is not defined in any material library; default reflectance by role");
    } else if (keyword == "mtllib") {
      std::string rest;
      std::getline(ss, rest);
      auto loaded =
          readMtl(file.parent_path() / trim(rest), name + ":" + std::to_string(line), diagnostics);
      library.insert(loaded.begin(), loaded.end());
    }
    // vn, vt, s, l, p and others carry nothing the lighting calculation uses.
  }

  if (degenerate > 0)
    diagnostics.warn(name + ": " + std::to_string(degenerate) + " degenerate face(s) skipped");
  if (emissiveFaces > 0)
    diagnostics.warn(
        name + ": " + std::to_string(emissiveFaces) +
        " face(s) have an emissive material (Ke); area emitters are not supported, they "
        "are treated as diffuse surfaces — declare luminaires in a luminaire file");

  for (const Vec3& p : positions) scene.addVertex(p);
  // Roles from normals need the vertical extent: floors are the lowest up-facing faces,
  // ceilings the highest down-facing ones, other horizontal faces belong to furniture. A group
  // with such a furniture face that stays below the ceiling is furniture as a whole, so the
  // sides of a cabinet are not taken for walls.
  const Eigen::AlignedBox3d box = scene.bounds();
  const double levelTolerance = 0.05;  // m
  auto roleFromNormal = [&](const PendingFace& f) {
    const Vec3 a = positions[f.vertices[0]], b = positions[f.vertices[1]],
               c = positions[f.vertices[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    const double z = (a.z() + b.z() + c.z()) / 3;
    if (std::abs(n.z()) <= 0.7) return SurfaceRole::Wall;
    if (n.z() > 0)
      return z <= box.min().z() + levelTolerance ? SurfaceRole::Floor : SurfaceRole::Furniture;
    return z >= box.max().z() - levelTolerance ? SurfaceRole::Ceiling : SurfaceRole::Furniture;
  };
  std::vector<char> hasFurnitureFace(scene.elements().size(), 0);
  std::vector<double> elementTop(scene.elements().size(), -std::numeric_limits<double>::infinity());
  for (const PendingFace& f : faces) {
    for (auto v : f.vertices)
      elementTop[f.element] = std::max(elementTop[f.element], positions[v].z());
    if (!f.namedRole && roleFromNormal(f) == SurfaceRole::Furniture)
      hasFurnitureFace[f.element] = 1;
  }
  for (const PendingFace& f : faces) {
    SurfaceRole role = f.namedRole ? *f.namedRole : roleFromNormal(f);
    if (!f.namedRole && role == SurfaceRole::Wall && hasFurnitureFace[f.element] &&
        elementTop[f.element] < box.max().z() - levelTolerance)
      role = SurfaceRole::Furniture;
    double rho = defaultReflectance(role);
    if (auto it = library.find(f.material); it != library.end() && it->second.reflectance >= 0)
      rho = it->second.reflectance;
    const std::string materialName = f.material.empty() || !library.count(f.material)
                                         ? std::string("default-") + toString(role)
                                         : f.material;
    scene.addTriangle(f.vertices, scene.materialIndex(materialName, rho), role, -1, f.element);
  }
  if (scene.triangleCount() == 0) throw Error(name, "no faces");
  return scene;
}

}  // namespace luxplan::io
