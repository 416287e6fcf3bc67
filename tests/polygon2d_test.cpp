// 2-D polygons: signed area, exact winding and convexity, exact point in polygon (edges, corners,
// horizontal edges, points one ulp off an edge). The triangulation is tested in
// triangulate_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/polygon2d.hpp"
#include "core/predicates.hpp"

namespace vsd {
namespace {

using Poly = std::vector<glm::dvec2>;

Poly reversed(Poly p) {
  std::reverse(p.begin(), p.end());
  return p;
}

TEST(Polygon2d, PolygonListHoldsPolygonsInOneArray) {
  PolygonList2d list;
  EXPECT_TRUE(list.empty());
  list.push_back(Poly{{0, 0}, {1, 0}, {0, 1}});
  list.push_back(Poly{{5, 5}, {6, 5}, {6, 6}, {5, 6}});
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1].size(), 4u);
  EXPECT_EQ(list[1][2], glm::dvec2(6, 6));
  list.clear();
  EXPECT_TRUE(list.empty());
  EXPECT_TRUE(list.points.empty());
}

TEST(Polygon2d, SignedAreaAndWinding) {
  const Poly square{{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  EXPECT_DOUBLE_EQ(signed_area(square), 4.0);
  EXPECT_DOUBLE_EQ(signed_area(reversed(square)), -4.0);
  EXPECT_EQ(signed_area(Poly{{0, 0}, {1, 1}}), 0.0);
  EXPECT_EQ(convex_orientation(square), 1);
  EXPECT_EQ(convex_orientation(reversed(square)), -1);
  // Repeated and collinear leading corners do not hide the winding.
  EXPECT_EQ(convex_orientation(Poly{{0, 0}, {0, 0}, {1, 0}, {2, 0}, {2, 2}}), 1);
  EXPECT_EQ(convex_orientation(Poly{{0, 0}, {1, 1}, {2, 2}}), 0);
  // Far from the origin the area is still accurate (it is taken relative to a corner).
  const Poly far{{1e9, 1e9}, {1e9 + 1, 1e9}, {1e9 + 1, 1e9 + 1}};
  EXPECT_DOUBLE_EQ(signed_area(far), 0.5);
}

TEST(Polygon2d, Convexity) {
  EXPECT_TRUE(is_convex(Poly{{0, 0}, {1, 0}, {0, 1}}));
  EXPECT_TRUE(is_convex(Poly{{0, 0}, {0, 1}, {1, 0}}));                  // clockwise
  EXPECT_TRUE(is_convex(Poly{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}));  // collinear corner
  EXPECT_TRUE(is_convex(Poly{{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 0}}));  // repeated corners
  EXPECT_TRUE(is_convex(Poly{{0, 0}, {1, 1}, {2, 2}}));                  // no area
  EXPECT_TRUE(is_convex(Poly{{0, 0}}));
  EXPECT_FALSE(is_convex(Poly{{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}}));                  // a dent
  EXPECT_FALSE(is_convex(Poly{{0, 0}, {2, 0}, {2, 1}, {3, 1}, {2, 1}, {2, 2}, {0, 2}}));  // spike
  // A pentagram turns the same way at every corner but winds twice.
  Poly star;
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * std::numbers::pi * (2 * k % 5) / 5;
    star.push_back({std::cos(a), std::sin(a)});
  }
  EXPECT_FALSE(is_convex(star));
  // A bow tie.
  EXPECT_FALSE(is_convex(Poly{{0, 0}, {1, 1}, {1, 0}, {0, 1}}));
  // A corner a hair inside the hull is a dent, a hair outside a bulge, exactly.
  const double hair = std::ldexp(1.0, -60);
  EXPECT_FALSE(is_convex(Poly{{0, 0}, {1, hair}, {2, 0}, {2, 2}, {0, 2}}));
  EXPECT_TRUE(is_convex(Poly{{0, 0}, {1, -hair}, {2, 0}, {2, 2}, {0, 2}}));
  EXPECT_FALSE(is_convex(Poly{{0, 0}, {2, 0}, {2, 2}, {1, std::nextafter(2.0, 0.0)}, {0, 2}}));
}

TEST(Polygon2d, PointInPolygonExactlyOnEdgesAndCorners) {
  const Poly square{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  for (const Poly& p : {square, reversed(square)}) {
    EXPECT_EQ(point_in_polygon({2, 2}, p), Containment::kInside);
    EXPECT_EQ(point_in_polygon({5, 2}, p), Containment::kOutside);
    EXPECT_EQ(point_in_polygon({-1, 4}, p), Containment::kOutside);  // at a corner's height
    EXPECT_EQ(point_in_polygon({2, 0}, p), Containment::kBoundary);  // horizontal edges
    EXPECT_EQ(point_in_polygon({2, 4}, p), Containment::kBoundary);
    EXPECT_EQ(point_in_polygon({0, 2}, p), Containment::kBoundary);  // vertical edges
    EXPECT_EQ(point_in_polygon({4, 2}, p), Containment::kBoundary);
    for (const glm::dvec2& c : p) EXPECT_EQ(point_in_polygon(c, p), Containment::kBoundary);
    EXPECT_EQ(point_in_polygon({5, 0}, p), Containment::kOutside);  // beyond an edge's end
    EXPECT_EQ(point_in_polygon({2, std::nextafter(0.0, 1.0)}, p), Containment::kInside);
    EXPECT_EQ(point_in_polygon({2, -std::nextafter(0.0, 1.0)}, p), Containment::kOutside);
  }
  // A slanted edge through points that are not representable: exactly on it, or one ulp off.
  const Poly tri{{0.1, 0.1}, {0.7, 0.3}, {0.1, 0.9}};
  const glm::dvec2 a = tri[0], b = tri[1];
  int on = 0, in = 0, out = 0;
  for (int k = 1; k < 200; ++k) {
    const glm::dvec2 p = a + (b - a) * (k / 200.0);  // rounded: near the edge, rarely on it
    const int o = orient2d(a, b, p);
    const Containment c = point_in_polygon(p, tri);
    EXPECT_EQ(c, o == 0 ? Containment::kBoundary
                        : (o > 0 ? Containment::kInside : Containment::kOutside));
    on += c == Containment::kBoundary;
    in += c == Containment::kInside;
    out += c == Containment::kOutside;
  }
  EXPECT_GT(in, 0);
  EXPECT_GT(out, 0);
  EXPECT_GT(on, 0);
}

TEST(Polygon2d, PointInNonConvexPolygon) {
  // A U: the notch is outside, its edges are boundary.
  const Poly u{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  for (const Poly& p : {u, reversed(u)}) {
    EXPECT_EQ(point_in_polygon({0.5, 2}, p), Containment::kInside);
    EXPECT_EQ(point_in_polygon({2.5, 2}, p), Containment::kInside);
    EXPECT_EQ(point_in_polygon({1.5, 2}, p), Containment::kOutside);
    EXPECT_EQ(point_in_polygon({1.5, 1}, p), Containment::kBoundary);
    EXPECT_EQ(point_in_polygon({1.5, 0.5}, p), Containment::kInside);
    EXPECT_EQ(point_in_polygon({1.5, 3}, p), Containment::kOutside);  // across the notch's mouth
    EXPECT_EQ(point_in_polygon({-1, 3}, p), Containment::kOutside);
    EXPECT_EQ(point_in_polygon({4, 1}, p), Containment::kOutside);
  }
}

}  // namespace
}  // namespace vsd
