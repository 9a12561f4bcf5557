// SPDX-License-Identifier: MIT
#include "luxplan/core/geometry.h"

#include <gtest/gtest.h>

namespace luxplan {
namespace {

double triangulatedArea(const Polygon2& outer, const std::vector<Polygon2>& holes) {
  Polygon2 all = outer;
  for (const auto& h : holes) all.insert(all.end(), h.begin(), h.end());
  double area = 0;
  for (const auto& t : triangulate(outer, holes)) {
    const double a = signedArea({all[t[0]], all[t[1]], all[t[2]]});
    EXPECT_GT(a, 0) << "triangles are counter-clockwise";
    area += a;
  }
  return area;
}

TEST(Geometry, SignedAreaAndOrientation) {
  const Polygon2 square{{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  EXPECT_DOUBLE_EQ(signedArea(square), 12.0);
  EXPECT_DOUBLE_EQ(signedArea({{0, 0}, {0, 3}, {4, 3}, {4, 0}}), -12.0);
}

TEST(Geometry, ContainsAndDistance) {
  const Polygon2 l{{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};
  EXPECT_TRUE(contains(l, {1, 1}));
  EXPECT_TRUE(contains(l, {1, 3}));
  EXPECT_FALSE(contains(l, {3, 3}));
  EXPECT_TRUE(contains(l, {4, 1}));  // on the boundary
  EXPECT_DOUBLE_EQ(distanceToBoundary(l, {1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(distanceToBoundary(l, {3, 3}), 1.0);  // to the inner edge x = 2
  EXPECT_NEAR(distanceToBoundary(l, {5, 3}), std::sqrt(2.0),
              1e-12);  // outside, to the corner (4, 2)
}

TEST(Geometry, SimplePolygons) {
  EXPECT_TRUE(isSimple({{0, 0}, {4, 0}, {4, 3}, {0, 3}}));
  EXPECT_FALSE(isSimple({{0, 0}, {4, 3}, {4, 0}, {0, 3}}));  // bow tie
  EXPECT_FALSE(isSimple({{0, 0}, {4, 0}}));
  EXPECT_FALSE(isSimple({{0, 0}, {4, 0}, {4, 0}, {0, 3}}));  // repeated point
  EXPECT_FALSE(isSimple({{0, 0}, {1, 1}, {2, 2}}));          // zero area
  // Touching itself at a vertex is not simple.
  EXPECT_FALSE(isSimple({{0, 0}, {4, 0}, {2, 2}, {4, 4}, {0, 4}, {2, 2}}));
}

TEST(Geometry, TriangulationCoversThePolygonExactly) {
  const Polygon2 l{{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};
  EXPECT_NEAR(triangulatedArea(l, {}), 12.0, 1e-12);
  // Clockwise input gives the same counter-clockwise triangles.
  const Polygon2 reversed(l.rbegin(), l.rend());
  EXPECT_NEAR(triangulatedArea(reversed, {}), 12.0, 1e-12);
  // A wall 5 × 2.6 m with a door 0.9 × 2.1 m cut out of its bottom edge is a U-shaped polygon;
  // a window hole inside is a hole.
  const Polygon2 wall{{0, 0}, {5, 0}, {5, 2.6}, {0, 2.6}};
  const Polygon2 window{{3, 1}, {4.2, 1}, {4.2, 2.2}, {3, 2.2}};
  EXPECT_NEAR(triangulatedArea(wall, {window}), 13.0 - 1.2 * 1.2, 1e-12);
}

// Crossing constraints make CGAL vertices of their own, which index no input point: they came
// back as triangles with uninitialised indices (an IFC wall profile crossed by one changed
// coordinate crashed the import). Such rings give no triangles.
TEST(Geometry, RingsThatCrossGiveNoTriangles) {
  EXPECT_TRUE(triangulate({{0, 0}, {4, 3}, {4, 0}, {0, 3}}).empty());  // bow tie
  // A hole through the outer ring.
  EXPECT_TRUE(
      triangulate({{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{3, 1}, {5, 1}, {5, 2}, {3, 2}}}).empty());
  // Two holes that cross each other.
  EXPECT_TRUE(triangulate({{0, 0}, {6, 0}, {6, 6}, {0, 6}},
                          {{{1, 1}, {3, 1}, {3, 3}, {1, 3}}, {{2, 2}, {4, 2}, {4, 4}, {2, 4}}})
                  .empty());
  // A hole wholly inside still triangulates: 4 + 4 triangles around it.
  EXPECT_EQ(
      triangulate({{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}}).size(), 8u);
}

}  // namespace
}  // namespace luxplan
