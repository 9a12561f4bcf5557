// SPDX-License-Identifier: MIT
#include "luxplan/transport/patch_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "../check_failure.h"
#include "luxplan/core/diagnostics.h"
#include "luxplan/core/error.h"
#include "luxplan/io/plan_reader.h"

namespace luxplan::transport {
namespace {

using luxplan::testing::kCheckFailed;

// No patch angle below 20°: an isotropic remeshing is kept only when it meets this, and the
// Delaunay refinement used otherwise guarantees about 20.7° (sin² ≥ 0.125) for inputs without
// smaller angles. Measured smallest: apartment 20.4–21.0°, office floor 21.0–22.2° at 0.15,
// 0.3 and 0.6 m.
constexpr double kMinAngleDeg = 20.0;
// Isotropic remeshing splits edges longer than 4/3 of the target.
constexpr double kMaxEdgeFactor = 1.4;

// Adds the quad a-b-c-d (counter-clockwise seen from the side its normal points to) as its own
// element, with a material of reflectance `rho` and room `room`.
void addQuad(Scene& scene, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
             SurfaceRole role, double rho, std::int32_t room, const std::string& id) {
  const std::uint32_t m = scene.materialIndex(id + "-material", rho);
  const std::uint32_t e = scene.addElement({id, "test"});
  const auto ia = scene.addVertex(a), ib = scene.addVertex(b), ic = scene.addVertex(c),
             id4 = scene.addVertex(d);
  scene.addTriangle({ia, ib, ic}, m, role, room, e);
  scene.addTriangle({ia, ic, id4}, m, role, room, e);
}

// An axis-aligned box room [0,X]×[0,Y]×[0,Z] with faces pointing inwards, one element each.
Scene boxRoom(double x, double y, double z) {
  Scene s;
  addQuad(s, {0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0}, SurfaceRole::Floor, 0.2, 0, "floor");
  addQuad(s, {0, 0, z}, {0, y, z}, {x, y, z}, {x, 0, z}, SurfaceRole::Ceiling, 0.7, 0, "ceiling");
  addQuad(s, {0, 0, 0}, {0, y, 0}, {0, y, z}, {0, 0, z}, SurfaceRole::Wall, 0.5, 0, "west");
  addQuad(s, {x, 0, 0}, {x, 0, z}, {x, y, z}, {x, y, 0}, SurfaceRole::Wall, 0.51, 0, "east");
  addQuad(s, {0, 0, 0}, {0, 0, z}, {x, 0, z}, {x, 0, 0}, SurfaceRole::Wall, 0.52, 0, "south");
  addQuad(s, {0, y, 0}, {x, y, 0}, {x, y, z}, {0, y, z}, SurfaceRole::Door, 0.4, 1, "north");
  return s;
}

double sceneArea(const Scene& s) {
  double a = 0;
  for (std::size_t t = 0; t < s.triangleCount(); ++t) a += s.faceArea(t);
  return a;
}

double patchArea(const PatchMesh& mesh) {
  double a = 0;
  for (std::size_t p = 0; p < mesh.patchCount(); ++p) a += mesh.area(p);
  return a;
}

Vec3 corner(const PatchMesh& mesh, std::size_t p, int k) {
  return mesh.vertices[mesh.triangles[p][k]];
}

// Smallest interior angle of patch p, degrees.
double minAngleDeg(const PatchMesh& mesh, std::size_t p) {
  double smallest = 180;
  for (int k = 0; k < 3; ++k) {
    const Vec3 a = (corner(mesh, p, (k + 1) % 3) - corner(mesh, p, k)).normalized();
    const Vec3 b = (corner(mesh, p, (k + 2) % 3) - corner(mesh, p, k)).normalized();
    smallest =
        std::min(smallest, std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / std::numbers::pi);
  }
  return smallest;
}

double maxEdge(const PatchMesh& mesh, std::size_t p) {
  double longest = 0;
  for (int k = 0; k < 3; ++k)
    longest = std::max(longest, (corner(mesh, p, (k + 1) % 3) - corner(mesh, p, k)).norm());
  return longest;
}

// Checks that hold for every patch mesh: structure, area per region, normals, and (unless the
// input is broken, `checkShape` false) the shape of every patch.
void expectWellFormed(const Scene& scene, const PatchMesh& mesh, double target,
                      bool checkShape = true) {
  const std::vector<SourceRegion> sources = planarRegions(scene);
  ASSERT_EQ(mesh.regions.size(), sources.size());
  ASSERT_EQ(mesh.patchRegion.size(), mesh.patchCount());
  std::vector<int> owner(mesh.vertices.size(), -1);
  std::size_t patches = 0;
  for (std::size_t r = 0; r < mesh.regions.size(); ++r) {
    const PatchRegion& region = mesh.regions[r];
    EXPECT_NEAR(region.normal.norm(), 1.0, 1e-12);
    double area = 0, source = 0;
    for (const std::uint32_t t : sources[r].faces) source += scene.faceArea(t);
    for (const std::uint32_t p : region.patches) {
      ASSERT_EQ(mesh.patchRegion[p], r);
      area += mesh.area(p);
      for (const std::uint32_t v : mesh.triangles[p]) {
        // Patches of different regions do not share vertices.
        EXPECT_TRUE(owner[v] == -1 || owner[v] == static_cast<int>(r));
        owner[v] = static_cast<int>(r);
        EXPECT_NEAR(region.normal.dot(mesh.vertices[v]), region.offset, 1e-9);
      }
      // The right-hand normal of the patch is the region's normal: same side, same plane.
      const Vec3 n =
          (corner(mesh, p, 1) - corner(mesh, p, 0)).cross(corner(mesh, p, 2) - corner(mesh, p, 0));
      EXPECT_LT((n.normalized() - region.normal).norm(), 1e-9) << "patch " << p;
      if (!checkShape) continue;
      EXPECT_LE(maxEdge(mesh, p), kMaxEdgeFactor * target) << "patch " << p;
      EXPECT_GE(minAngleDeg(mesh, p), kMinAngleDeg) << "patch " << p << " in region " << r;
    }
    // Every region's patches cover exactly its source faces (the border is kept, the plane is
    // flat): area to rounding.
    EXPECT_NEAR(area, source, 1e-9 * source) << "region " << r;
    patches += region.patches.size();
  }
  EXPECT_EQ(patches, mesh.patchCount());
  EXPECT_NEAR(patchArea(mesh), sceneArea(scene), 1e-9 * sceneArea(scene));
}

// Every vertex of the region's source faces that lies on the region's border (an edge used by
// one source face only) is a vertex of the region's patches.
void expectBorderKept(const Scene& scene, const SourceRegion& source, const PatchMesh& mesh,
                      const PatchRegion& region) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edgeUse;
  for (const std::uint32_t t : source.faces)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = scene.triangles()[t][k], b = scene.triangles()[t][(k + 1) % 3];
      edgeUse[{std::min(a, b), std::max(a, b)}] += 1;
    }
  std::set<std::uint32_t> border;
  for (const auto& [e, uses] : edgeUse)
    if (uses == 1) border.insert({e.first, e.second});
  ASSERT_FALSE(border.empty());
  for (const std::uint32_t v : border) {
    const Vec3& p = scene.vertices()[v];
    double nearest = 1e300;
    for (const std::uint32_t patch : region.patches)
      for (const std::uint32_t w : mesh.triangles[patch])
        nearest = std::min(nearest, (mesh.vertices[w] - p).norm());
    EXPECT_LT(nearest, 1e-12) << "border vertex " << p.transpose() << " lost";
  }
}

// Length of the edges used by one patch of the region only, m.
double borderLength(const PatchMesh& mesh, const PatchRegion& region) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edgeUse;
  for (const std::uint32_t p : region.patches)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.triangles[p][k], b = mesh.triangles[p][(k + 1) % 3];
      edgeUse[{std::min(a, b), std::max(a, b)}] += 1;
    }
  double length = 0;
  for (const auto& [e, uses] : edgeUse)
    if (uses == 1) length += (mesh.vertices[e.first] - mesh.vertices[e.second]).norm();
  return length;
}

TEST(PatchMesh, BoxRoomIsRemeshedIntoSixRegions) {
  const Scene scene = boxRoom(4, 3, 2.6);
  const double target = 0.3;
  const PatchMesh mesh = buildPatchMesh(scene, {target}, Progress::none());
  ASSERT_EQ(mesh.regions.size(), 6u);
  expectWellFormed(scene, mesh, target);
  // Area 2·(12 + 10.4 + 7.8) = 60.4 m²; an equilateral triangle of side 0.3 m has 0.039 m², so
  // a few more than 60.4 / 0.039 ≈ 1550 patches (border pieces are shorter than the target).
  EXPECT_GT(mesh.patchCount(), 1200u);
  EXPECT_LT(mesh.patchCount(), 3000u);

  const std::vector<SourceRegion> sources = planarRegions(scene);
  for (std::size_t r = 0; r < mesh.regions.size(); ++r) {
    const PatchRegion& region = mesh.regions[r];
    const std::uint32_t face = sources[r].faces.front();
    EXPECT_EQ(sources[r].faces.size(), 2u);
    EXPECT_EQ(region.role, scene.faceRoles()[face]);
    EXPECT_EQ(region.room, scene.faceRooms()[face]);
    EXPECT_EQ(region.element, scene.faceElements()[face]);
    EXPECT_EQ(region.material, scene.faceMaterials()[face]);
    EXPECT_EQ(region.reflectance, scene.faceReflectance(face));
    EXPECT_LT((region.normal - scene.faceNormal(face)).norm(), 1e-12);
    EXPECT_NEAR(region.offset,
                scene.faceNormal(face).dot(scene.vertices()[scene.triangles()[face][0]]), 1e-12);
    for (const std::uint32_t p : region.patches) EXPECT_EQ(mesh.reflectance(p), region.reflectance);
    expectBorderKept(scene, sources[r], mesh, region);
  }
  EXPECT_EQ(mesh.regions[5].role, SurfaceRole::Door);
  EXPECT_EQ(mesh.regions[5].room, 1);
  EXPECT_DOUBLE_EQ(mesh.regions[3].reflectance, 0.51);
}

// A model that would make more patches than a workstation holds is refused before remeshing
// allocates them (limits::kPatches), with what to change.
TEST(PatchMesh, MoreThanTheLimitsPatchesIsRefusedBeforeMeshing) {
  // 2·(400·400) + 4·400·3 = 324,800 m² of surfaces: 8.3 million 0.3 m patches, 2.1 million of 0.6
  // m.
  const Scene scene = boxRoom(400, 400, 3);
  try {
    buildPatchMesh(scene, {0.3}, Progress::none());
    ADD_FAILURE() << "meshed";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(),
              "the model's 324800 m² of room surfaces would make about 8.33e+06 patches of 0.3 m "
              "(at most 2e+06): "
              "give a larger patch size, or work on a part of the building");
  }
  EXPECT_THROW(buildPatchMesh(scene, {0.6}, Progress::none()), Error);
}

TEST(PatchMesh, CoarseAndFineTargetsKeepAreaAndShape) {
  const Scene scene = boxRoom(4, 3, 2.6);
  for (const double target : {0.15, 0.6, 2.0}) {
    SCOPED_TRACE(target);
    const PatchMesh mesh = buildPatchMesh(scene, {target}, Progress::none());
    expectWellFormed(scene, mesh, target);
  }
}

TEST(PatchMesh, FacesOfOnePlaneAndElementFormOneRegion) {
  // Four quads tiling the floor of one element, with their own (duplicated) vertices: one
  // region, welded into one mesh; a quad of another element, or a parallel plane, is another.
  Scene scene;
  const std::uint32_t m = scene.materialIndex("floor", 0.2);
  const std::uint32_t e = scene.addElement({"floor", "test"});
  const std::uint32_t other = scene.addElement({"rug", "test"});
  auto quad = [&](double x0, double y0, double x1, double y1, double z, std::uint32_t element) {
    const auto a = scene.addVertex({x0, y0, z}), b = scene.addVertex({x1, y0, z}),
               c = scene.addVertex({x1, y1, z}), d = scene.addVertex({x0, y1, z});
    scene.addTriangle({a, b, c}, m, SurfaceRole::Floor, 0, element);
    scene.addTriangle({a, c, d}, m, SurfaceRole::Floor, 0, element);
  };
  quad(0, 0, 1, 1, 0, e);
  quad(1, 0, 2, 1, 0, e);
  quad(0, 1, 1, 2, 0, e);
  quad(1, 1, 2, 2, 1e-12, e);  // coplanar within rounding
  quad(3, 0, 4, 1, 0, other);
  quad(0, 0, 1, 1, 0.01, e);  // 1 cm above: another plane
  const std::vector<SourceRegion> regions = planarRegions(scene);
  ASSERT_EQ(regions.size(), 3u);
  EXPECT_EQ(regions[0].faces.size(), 8u);
  EXPECT_EQ(regions[1].region.element, other);
  EXPECT_NEAR(regions[2].region.offset, 0.01, 1e-15);
  const PatchMesh mesh = buildPatchMesh(scene, {0.3}, Progress::none());
  expectWellFormed(scene, mesh, 0.3);
  // Welded: the inner borders of the four quads are gone, the border is the 2 × 2 m outline.
  EXPECT_NEAR(borderLength(mesh, mesh.regions[0]), 8.0, 1e-9);
}

TEST(PatchMesh, DegenerateFacesAreSkippedAndEmptySceneGivesEmptyMesh) {
  const PatchMesh empty = buildPatchMesh(Scene(), {0.3}, Progress::none());
  EXPECT_EQ(empty.patchCount(), 0u);
  EXPECT_TRUE(empty.regions.empty());
  EXPECT_TRUE(empty.vertices.empty());

  Scene scene = boxRoom(2, 2, 2);
  const auto a = scene.addVertex({0.5, 0.5, 1}), b = scene.addVertex({1, 1, 1}),
             c = scene.addVertex({1.5, 1.5, 1});
  scene.addTriangle({a, b, c}, 0, SurfaceRole::Other, -1, 0);  // collinear: zero area
  scene.addTriangle({a, a, b}, 0, SurfaceRole::Other, -1, 0);
  const PatchMesh mesh = buildPatchMesh(scene, {0.3}, Progress::none());
  EXPECT_EQ(mesh.regions.size(), 6u);
  expectWellFormed(scene, mesh, 0.3);
}

TEST(PatchMesh, NonManifoldInputDoesNotFail) {
  // In one plane of one element: a square, a duplicate of one of its faces, two faces below it
  // on the same edge (three faces on v0-v1) and a face touching the square at one vertex only.
  Scene scene;
  const std::uint32_t m = scene.materialIndex("m", 0.5);
  const std::uint32_t e = scene.addElement({"e", "test"});
  const auto v0 = scene.addVertex({0, 0, 0}), v1 = scene.addVertex({1, 0, 0}),
             v2 = scene.addVertex({1, 1, 0}), v3 = scene.addVertex({0, 1, 0}),
             v4 = scene.addVertex({0.5, -0.5, 0}), v5 = scene.addVertex({0.3, -0.2, 0}),
             v6 = scene.addVertex({2, 1, 0}), v7 = scene.addVertex({2, 2, 0});
  for (const std::array<std::uint32_t, 3>& tri : {std::array{v0, v1, v2},
                                                  {v0, v2, v3},
                                                  {v0, v1, v2},
                                                  {v0, v4, v1},
                                                  {v0, v5, v1},
                                                  {v2, v6, v7}})
    scene.addTriangle(tri, m, SurfaceRole::Floor, 0, e);
  PatchMesh mesh;
  ASSERT_NO_THROW(mesh = buildPatchMesh(scene, {0.3}, Progress::none()));
  ASSERT_EQ(mesh.regions.size(), 1u);
  // Overlapping faces are all kept: the area is that of the source faces, counted with overlap.
  // Such a region is remeshed from its own faces, without the angle guarantee (about 16° here).
  expectWellFormed(scene, mesh, 0.3, /*checkShape=*/false);
}

// A plan of one 4 × 3 m room, 2.6 m high, with a 1.2 × 1.3 m window in its south wall.
std::filesystem::path writeWindowPlan() {
  const auto dir =
      std::filesystem::path(::testing::TempDir()) / "luxplan" / "PatchMesh.WallWithWindow";
  std::filesystem::create_directories(dir);
  const auto file = dir / "window.plan.json";
  std::ofstream(file) << R"({
    "format": "luxplan-plan", "version": 1,
    "defaults": {"room_height": 2.6, "exterior_wall_thickness": 0.3},
    "storeys": [{"name": "Ground floor",
      "rooms": [{"name": "Room", "type": "office", "polygon": [[0, 0], [4, 0], [4, 3], [0, 3]]}],
      "openings": [{"type": "window", "room": "Room", "at": [2, -0.15], "width": 1.2, "sill": 0.9,
                    "height": 1.3}]}]})";
  return file;
}

TEST(PatchMesh, WallWithWindowKeepsItsHoleAndBorders) {
  Diagnostics diagnostics;
  const Scene scene = io::readPlan(writeWindowPlan(), diagnostics);
  const double target = 0.3;
  const PatchMesh mesh = buildPatchMesh(scene, {target}, Progress::none());
  expectWellFormed(scene, mesh, target);

  const std::vector<SourceRegion> sources = planarRegions(scene);
  std::size_t holed = 0;
  for (std::size_t r = 0; r < mesh.regions.size(); ++r) {
    const PatchRegion& region = mesh.regions[r];
    expectBorderKept(scene, sources[r], mesh, region);
    if (scene.elements()[region.element].kind != "plan-wall" || region.normal.y() < 0.5) continue;
    ++holed;
    double area = 0;
    for (const std::uint32_t p : region.patches) {
      area += mesh.area(p);
      const Vec3 c = mesh.centroid(p);
      EXPECT_FALSE(c.x() > 1.4 && c.x() < 2.6 && c.z() > 0.9 && c.z() < 2.2)
          << "patch in the window";
    }
    EXPECT_NEAR(area, 4 * 2.6 - 1.2 * 1.3, 1e-9);
  }
  EXPECT_EQ(holed, 1u);
  // The four reveals are 0.3 m strips around the window, one region each, plus the glazing.
  std::size_t reveals = 0;
  for (const PatchRegion& region : mesh.regions)
    reveals += scene.elements()[region.element].kind == "plan-window";
  EXPECT_EQ(reveals, 5u);
}

TEST(PatchMesh, ThinStripBecomesOneRowWithoutSlivers) {
  // Strips narrower than the target: a 0.1 × 2.05 m reveal-like strip, a 0.03 m one, and an
  // L of 0.1 m legs.
  Scene scene;
  addQuad(scene, {0, 0, 0}, {2.05, 0, 0}, {2.05, 0.1, 0}, {0, 0.1, 0}, SurfaceRole::Wall, 0.5, 0,
          "strip");
  addQuad(scene, {0, 1, 0}, {1.0, 1, 0}, {1.0, 1.03, 0}, {0, 1.03, 0}, SurfaceRole::Wall, 0.5, 0,
          "thin");
  {
    const std::uint32_t m = scene.materialIndex("l", 0.5);
    const std::uint32_t e = scene.addElement({"L", "test"});
    const Polygon2 outline{{0, 0}, {1.5, 0}, {1.5, 0.1}, {0.1, 0.1}, {0.1, 1.2}, {0, 1.2}};
    std::vector<std::uint32_t> v;
    for (const Vec2& p : outline) v.push_back(scene.addVertex({p.x() + 3, p.y(), 0}));
    for (const auto& t : triangulate(outline))
      scene.addTriangle({v[t[0]], v[t[1]], v[t[2]]}, m, SurfaceRole::Wall, 0, e);
  }
  for (const double target : {0.3, 0.15, 0.6}) {
    SCOPED_TRACE(target);
    const PatchMesh mesh = buildPatchMesh(scene, {target}, Progress::none());
    ASSERT_EQ(mesh.regions.size(), 3u);
    expectWellFormed(scene, mesh, target);
    // One row: every patch of the straight strips touches both long sides.
    for (const auto& [region, width] : {std::pair{0, 0.1}, std::pair{1, 0.03}}) {
      const double y0 = region == 0 ? 0 : 1;
      for (const std::uint32_t p : mesh.regions[region].patches) {
        bool low = false, high = false;
        for (int k = 0; k < 3; ++k) {
          low |= std::abs(corner(mesh, p, k).y() - y0) < 1e-12;
          high |= std::abs(corner(mesh, p, k).y() - (y0 + width)) < 1e-12;
        }
        EXPECT_TRUE(low && high) << "patch " << p << " of region " << region;
      }
    }
  }
}

// A wall piece (plane y = 0) as real IFC geometry gives it: the lower strip meets the upper
// one at T-junctions (0.5, 0.2) and (0.5008, 0.2) on the upper strip's edge, with a 0.8 mm edge
// between them (duplex.ifc's stair flight has 0.9 mm edges and 30 T-junctions), a vertex
// duplicated at one position, and a zero-area face.
TEST(PatchMesh, SubMillimetreEdgesAndTJunctionsMeshWithoutNaN) {
  Scene scene;
  const std::uint32_t m = scene.materialIndex("wall", 0.5);
  const std::uint32_t e = scene.addElement({"wall", "test"});
  const auto at = [&](double x, double z) { return scene.addVertex({x, 0, z}); };
  const auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    scene.addTriangle({a, b, c}, m, SurfaceRole::Wall, 0, e);
  };
  const auto b0 = at(0, 0), b1 = at(1, 0), m0 = at(0, 0.2), m1 = at(1, 0.2), t0 = at(0, 0.5),
             t1 = at(1, 0.5);
  const auto j0 = at(0.5, 0.2), j1 = at(0.5008, 0.2), j0twin = at(0.5, 0.2), b03 = at(0.3, 0);
  // Counter-clockwise in (x, z) faces −y.
  tri(b0, b1, j0);
  tri(b0, j0twin, m0);
  tri(b1, m1, j1);
  tri(b1, j1, j0);
  tri(m0, m1, t1);
  tri(m0, t1, t0);
  tri(b0, b03, b1);  // zero area
  const double target = 0.3;
  const PatchMesh mesh = buildPatchMesh(scene, {target}, Progress::none());
  ASSERT_EQ(mesh.regions.size(), 1u);
  ASSERT_GT(mesh.patchCount(), 0u);
  for (const Vec3& v : mesh.vertices) EXPECT_TRUE(v.allFinite());
  // The merge and T-junction tolerances (0.1 mm) move nothing here: area to rounding.
  EXPECT_NEAR(patchArea(mesh), 0.5, 1e-6 * 0.5);
  for (std::size_t p = 0; p < mesh.patchCount(); ++p) {
    const Vec3 n =
        (corner(mesh, p, 1) - corner(mesh, p, 0)).cross(corner(mesh, p, 2) - corner(mesh, p, 0));
    EXPECT_GT(n.dot(mesh.regions[0].normal), 0) << "patch " << p;
    EXPECT_LE(maxEdge(mesh, p), kMaxEdgeFactor * target) << "patch " << p;
  }
  // The patch budget: 8 (A / h² + P / h) + P / 1 cm + 16 with A = 0.5 m², P = 3 m.
  EXPECT_LE(mesh.patchCount(),
            static_cast<std::size_t>(8 * (0.5 / 0.09 + 3 / 0.3) + 3 / 0.01 + 16));
}

// A 3 m wedge with a 0.19° tip (a sliver CGAL's refinement must not see) and a 1.5 cm² face
// (below the minimum patch area): the wedge is detail (5 mm wide on average) and keeps its face
// bisected to 4/3 of the target, with its area; the small face is no patch; all points finite.
TEST(PatchMesh, SliversKeepBisectedFacesAndTinyRegionsAreNoPatches) {
  Scene scene;
  const std::uint32_t m = scene.materialIndex("other", 0.3);
  const std::uint32_t wedge = scene.addElement({"wedge", "test"}),
                      tiny = scene.addElement({"tiny", "test"});
  scene.addTriangle(
      {scene.addVertex({0, 0, 0}), scene.addVertex({3, 0, 0}), scene.addVertex({3, 0.01, 0})}, m,
      SurfaceRole::Other, 0, wedge);
  scene.addTriangle(
      {scene.addVertex({0, 0, 1}), scene.addVertex({0.01, 0, 1}), scene.addVertex({0, 0.03, 1})}, m,
      SurfaceRole::Other, 0, tiny);
  const double target = 0.3;
  const PatchMesh mesh = buildPatchMesh(scene, {target, 0.005}, Progress::none());
  ASSERT_EQ(mesh.regions.size(), 1u);
  EXPECT_EQ(mesh.fallbackRegions, 0u);
  EXPECT_EQ(mesh.keptRegions, 1u);
  EXPECT_EQ(mesh.smallRegions, 1u);
  EXPECT_NEAR(mesh.smallArea, 0.5 * 0.01 * 0.03, 1e-12);
  for (const std::uint32_t p : mesh.regions[0].patches)
    EXPECT_LE(maxEdge(mesh, p), 4.0 / 3.0 * target + 1e-12);
  for (const Vec3& v : mesh.vertices) EXPECT_TRUE(v.allFinite());
  EXPECT_NEAR(patchArea(mesh) + mesh.smallArea, sceneArea(scene), 1e-9 * sceneArea(scene));
  for (const std::uint32_t p : mesh.regions[0].patches)
    EXPECT_LE(maxEdge(mesh, p), 4.0 / 3.0 * target + 1e-12);
  EXPECT_LE(mesh.regions[0].patches.size(),
            static_cast<std::size_t>(8 * (0.015 / 0.09 + 6.01 / 0.3) + 6.01 / 0.01 + 16));
}

TEST(PatchMesh, ReportsProgressAndCancels) {
  const Scene scene = boxRoom(4, 3, 2.6);
  std::vector<double> fractions;
  Progress progress([&](std::string_view stage, double fraction) {
    EXPECT_EQ(stage, "patch mesh");
    fractions.push_back(fraction);
  });
  buildPatchMesh(scene, {0.3}, progress);
  ASSERT_FALSE(fractions.empty());
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);

  Progress cancelled;
  cancelled.cancel();
  EXPECT_THROW(buildPatchMesh(scene, {0.3}, cancelled), Cancelled);

  // Cancelled while running: checked between regions.
  Progress* self = nullptr;
  int reports = 0;
  Progress midway([&](std::string_view, double fraction) {
    ++reports;
    if (fraction > 0.3 && self) self->cancel();
  });
  self = &midway;
  EXPECT_THROW(buildPatchMesh(scene, {0.3}, midway), Cancelled);
  EXPECT_LT(reports, 7);

  EXPECT_DEATH(buildPatchMesh(scene, {0.0}, Progress::none()), kCheckFailed);
}

TEST(PatchMesh, ApartmentSampleKeepsItsArea) {
  Diagnostics diagnostics;
  const Scene scene =
      io::readPlan(std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data/apartment/apartment.plan.json",
                   diagnostics);
  ASSERT_GT(scene.triangleCount(), 0u);
  const double target = 0.3;
  const PatchMesh mesh = buildPatchMesh(scene, {target}, Progress::none());
  expectWellFormed(scene, mesh, target);
}

}  // namespace
}  // namespace luxplan::transport
