// 2-D polygons: signed area, exact winding and convexity, exact point in polygon (edges, corners,
// horizontal edges, points one ulp off an edge), and triangulation of convex and non-convex
// polygons (random star-shaped ones: triangles wound like the polygon, areas adding up, interiors
// disjoint by the exact overlap test).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/overlap2d.hpp"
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

// A random star-shaped (so simple) polygon around the origin on an even integer grid, with the
// midpoints of some edges added as collinear corners. The angles are spread enough that rounding
// to the grid keeps their order.
Poly random_star(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> jitter(-0.25, 0.25), radius(0.2, 1.0);
  std::bernoulli_distribution midpoint(0.3);
  Poly p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * (k + jitter(rng)) / n, r = 128 * radius(rng);
    p.push_back(2.0 * glm::round(glm::dvec2(r * std::cos(a), r * std::sin(a)) / 2.0));
  }
  Poly q;
  for (int k = 0; k < n; ++k) {
    q.push_back(p[k]);
    if (midpoint(rng)) q.push_back((p[k] + p[(k + 1) % n]) / 2.0);
  }
  return q;
}

// The triangles cover the polygon exactly: wound like it, areas adding up, interiors disjoint.
void check_triangulation(const Poly& p) {
  std::vector<glm::uvec3> tris;
  triangulate_polygon(p, tris);
  const double area = signed_area(p);
  double sum = 0;
  for (size_t i = 0; i < tris.size(); ++i) {
    const Poly ti{p[tris[i].x], p[tris[i].y], p[tris[i].z]};
    const double a = signed_area(ti);
    ASSERT_TRUE(a == 0 || (a > 0) == (area > 0)) << "triangle " << i << " wound the wrong way";
    sum += a;
    for (size_t j = 0; j < i; ++j) {
      const Poly tj{p[tris[j].x], p[tris[j].y], p[tris[j].z]};
      ASSERT_NE(convex_overlap(ti, tj), Overlap::kOverlapping) << i << " " << j;
    }
  }
  ASSERT_NEAR(sum, area, 1e-9 * std::abs(area));
}

TEST(Polygon2d, TriangulatesConvexAndNonConvexPolygons) {
  std::vector<glm::uvec3> tris;
  triangulate_polygon(Poly{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, tris);
  EXPECT_EQ(tris, (std::vector<glm::uvec3>{{0, 1, 2}, {0, 2, 3}}));  // a fan
  tris.clear();
  triangulate_polygon(Poly{{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 0}}, tris);  // repeats dropped
  EXPECT_EQ(tris, (std::vector<glm::uvec3>{{0, 1, 3}}));
  tris.clear();
  triangulate_polygon(Poly{{0, 0}, {1, 1}}, tris);
  EXPECT_TRUE(tris.empty());
  const Poly u{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  check_triangulation(u);
  check_triangulation(reversed(u));
  // A comb, and a polygon whose reflex corner lies exactly on a would-be diagonal.
  check_triangulation(Poly{{0, 0},
                           {5, 0},
                           {5, 3},
                           {4, 3},
                           {4, 1},
                           {3, 1},
                           {3, 3},
                           {2, 3},
                           {2, 1},
                           {1, 1},
                           {1, 3},
                           {0, 3}});
  check_triangulation(Poly{{0, 0}, {4, 0}, {4, 4}, {2, 2}, {0, 4}});
  check_triangulation(Poly{{0, 0}, {2, 0}, {4, 0}, {4, 4}, {2, 2}, {0, 4}, {0, 2}});
  std::mt19937_64 rng(1);
  for (int k = 0; k < 300; ++k) {
    const Poly p = random_star(rng, 4 + k % 20);
    check_triangulation(p);
    check_triangulation(reversed(p));
  }
}

}  // namespace
}  // namespace vsd
