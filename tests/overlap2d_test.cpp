// Exact overlap of projected polygons (interiors overlap / touch only / disjoint) and Warnock's
// rectangle cases: shared edges and corners, T-junctions, corners one ulp across an edge,
// polygons with no area, non-convex polygons, and random polygons on a small grid (where
// degenerate contacts are the rule) against independent exact checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/clip2d.hpp"
#include "core/overlap2d.hpp"
#include "geometry_test_util.hpp"

namespace vsd {

// Readable failures.
void PrintTo(Overlap o, std::ostream* os) {
  *os << (o == Overlap::kDisjoint   ? "disjoint"
          : o == Overlap::kTouching ? "touching"
                                    : "overlapping");
}
void PrintTo(RectRelation r, std::ostream* os) {
  const char* names[] = {"disjoint", "contained", "intersecting", "surrounding"};
  *os << names[int(r)];
}

namespace {

using test::Poly2;
using test::reversed;

// Every winding combination gives the same answer, and so does swapping the two; the convex test
// is asked too when both are convex.
void expect_overlap(const Poly2& a, const Poly2& b, Overlap expected, int line = __builtin_LINE()) {
  SCOPED_TRACE(line);
  const bool convex = is_convex(a) && is_convex(b);
  for (const Poly2& p : {a, reversed(a)}) {
    for (const Poly2& q : {b, reversed(b)}) {
      if (convex) {
        EXPECT_EQ(convex_overlap(p, q), expected);
        EXPECT_EQ(convex_overlap(q, p), expected);
      }
      EXPECT_EQ(polygon_overlap(p, q), expected);
      EXPECT_EQ(polygon_overlap(q, p), expected);
    }
  }
}

TEST(Overlap2d, ConvexBasics) {
  const Poly2 square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  expect_overlap(square, {{3, 0}, {4, 0}, {4, 1}}, Overlap::kDisjoint);
  expect_overlap(square, {{1, 1}, {3, 1}, {3, 3}}, Overlap::kOverlapping);
  expect_overlap(square, square, Overlap::kOverlapping);
  expect_overlap(square, {{0.5, 0.5}, {1, 0.5}, {1, 1}}, Overlap::kOverlapping);  // inside
  expect_overlap(square, {{-1, -1}, {5, -1}, {-1, 5}}, Overlap::kOverlapping);    // around
  // A square and a diamond crossing without a corner inside the other's interior.
  expect_overlap({{-1, 0}, {0, -1}, {1, 0}, {0, 1}}, {{-0.8, -0.8}, {0.8, -0.8}, {0.8, 0.8}},
                 Overlap::kOverlapping);
}

TEST(Overlap2d, SharedEdgesAndCornersOnlyTouch) {
  // The two triangles of a quad: depth sort's fifth test must not call these overlapping.
  expect_overlap({{0, 0}, {1, 0}, {1, 1}}, {{0, 0}, {1, 1}, {0, 1}}, Overlap::kTouching);
  // The same on a slanted edge whose points are not representable.
  const glm::dvec2 a(0.1, 0.1), b(0.7, 0.3);
  expect_overlap({a, b, {0.3, 0.9}}, {b, a, {0.5, -0.5}}, Overlap::kTouching);
  // A shared corner only.
  expect_overlap({{0, 0}, {1, 0}, {1, 1}}, {{1, 1}, {2, 1}, {2, 2}}, Overlap::kTouching);
  // Part of an edge shared, the polygons on either side of it.
  expect_overlap({{0, 0}, {4, 0}, {4, 2}, {0, 2}}, {{1, 2}, {3, 2}, {2, 5}}, Overlap::kTouching);
  // A T-junction: a corner in the middle of the other's edge, from outside.
  expect_overlap({{0, 0}, {4, 0}, {4, 2}, {0, 2}}, {{2, 2}, {3, 4}, {1, 4}}, Overlap::kTouching);
  // A corner on the line of an edge, but beyond its end: disjoint.
  expect_overlap({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{2, 1}, {3, 1.5}, {2.5, 3}},
                 Overlap::kDisjoint);
}

TEST(Overlap2d, OneUlpDecides) {
  const Poly2 below{{0, 0}, {1, 0}, {0.5, -1}};
  const double tiny = std::ldexp(1.0, -60);
  // A triangle above the edge (0, 0)-(1, 0) whose apex points down at it.
  auto apex_at = [](double y) { return Poly2{{0.5, y}, {1, 1}, {0, 1}}; };
  expect_overlap(below, apex_at(-tiny), Overlap::kOverlapping);
  expect_overlap(below, apex_at(0), Overlap::kTouching);
  expect_overlap(below, apex_at(tiny), Overlap::kDisjoint);
  // Along a slanted edge: a corner rounded from a point on it is just inside, on, or outside,
  // and the answer follows orient2d exactly.
  const glm::dvec2 a(0.1, 0.1), b(0.7, 0.3);
  const Poly2 left{a, b, {0.3, 0.9}};
  for (int k = 1; k < 50; ++k) {
    const glm::dvec2 p = a + (b - a) * (k / 50.0);
    const Poly2 tri{p, {0.5, -0.5}, {0.9, -0.2}};
    const int o = orient2d(a, b, p);
    expect_overlap(
        left, tri,
        o > 0 ? Overlap::kOverlapping : (o == 0 ? Overlap::kTouching : Overlap::kDisjoint));
  }
}

TEST(Overlap2d, PolygonsWithoutAreaNeverOverlap) {
  const Poly2 square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  expect_overlap(square, {{-1, 1}, {3, 1}}, Overlap::kTouching);          // a segment across
  expect_overlap(square, {{-1, 1}, {1, 1}, {3, 1}}, Overlap::kTouching);  // collinear corners
  expect_overlap(square, {{1, 1}}, Overlap::kTouching);                   // a point inside
  expect_overlap(square, {{2, 1}}, Overlap::kTouching);                   // on an edge
  expect_overlap(square, {{3, 1}}, Overlap::kDisjoint);
  expect_overlap(square, {{3, 1}, {4, 2}}, Overlap::kDisjoint);
  expect_overlap(square, {{-1, 3}, {3, -1}}, Overlap::kTouching);  // through two corners
  expect_overlap(square, {{-1, 5.5}, {5.5, -1}}, Overlap::kDisjoint);
  // Collinear segments: overlapping, end to end, apart.
  expect_overlap({{0, 0}, {2, 2}}, {{1, 1}, {3, 3}}, Overlap::kTouching);
  expect_overlap({{0, 0}, {1, 1}}, {{1, 1}, {3, 3}}, Overlap::kTouching);
  expect_overlap({{0, 0}, {1, 1}}, {{2, 2}, {3, 3}}, Overlap::kDisjoint);
  expect_overlap({{0, 0}, {1, 1}}, {{0, 1}, {1, 2}}, Overlap::kDisjoint);  // parallel
  expect_overlap({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}, Overlap::kTouching);  // crossing
  expect_overlap({{0, 0}}, {{0, 0}}, Overlap::kTouching);
  expect_overlap({{0, 0}}, {{0, 1}}, Overlap::kDisjoint);
  EXPECT_EQ(convex_overlap(Poly2{}, square), Overlap::kDisjoint);
}

TEST(Overlap2d, NonConvexPolygons) {
  const Poly2 u{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  // In the notch: touching its three sides, short of them, or sticking into an arm.
  expect_overlap(u, {{1, 1}, {2, 1}, {2, 3}, {1, 3}}, Overlap::kTouching);
  expect_overlap(u, {{1.2, 1.5}, {1.8, 1.5}, {1.8, 4}, {1.2, 4}}, Overlap::kDisjoint);
  expect_overlap(u, {{1.2, 1.5}, {2.1, 1.5}, {2.1, 4}, {1.2, 4}}, Overlap::kOverlapping);
  // Two Us interlocked without touching, then touching along an arm.
  const Poly2 flipped{{1.2, 4}, {1.2, 1.5}, {1.8, 1.5}, {1.8, 4}};
  expect_overlap(u, flipped, Overlap::kDisjoint);
  const Poly2 l{{3, 1}, {5, 1}, {5, 2}, {3, 2}};
  expect_overlap(u, l, Overlap::kTouching);
}

// The truth for two convex polygons from independent exact checks: the closed polygons meet iff
// a corner of one is in the other or two edges meet; the interiors overlap iff both have area and
// two edges cross properly, a corner is strictly inside the other, or a witness point (the centre
// of the clipped intersection) is strictly inside both.
Overlap reference_overlap(const Poly2& a, const Poly2& b) {
  auto edge = [](const Poly2& p, size_t i) { return std::pair{p[i], p[(i + 1) % p.size()]}; };
  bool meet = false, cross = false, inside = false;
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) {
      const auto [p, q] = edge(a, i);
      const auto [r, s] = edge(b, j);
      meet |= segments_meet(p, q, r, s);
      cross |=
          orient2d(p, q, r) * orient2d(p, q, s) < 0 && orient2d(r, s, p) * orient2d(r, s, q) < 0;
    }
  }
  for (const glm::dvec2& p : a) {
    const Containment c = point_in_polygon(p, b);
    meet |= c != Containment::kOutside;
    inside |= c == Containment::kInside;
  }
  for (const glm::dvec2& p : b) {
    const Containment c = point_in_polygon(p, a);
    meet |= c != Containment::kOutside;
    inside |= c == Containment::kInside;
  }
  if (!meet) return Overlap::kDisjoint;
  const bool area = convex_orientation(a) != 0 && convex_orientation(b) != 0;
  if (!area) return Overlap::kTouching;
  std::vector<glm::dvec2> both;
  intersect_convex(a, b, both);
  glm::dvec2 centre(0.0);
  for (const glm::dvec2& p : both) centre += p / double(both.size());
  const bool witness = !both.empty() && point_in_polygon(centre, a) == Containment::kInside &&
                       point_in_polygon(centre, b) == Containment::kInside;
  return cross || inside || witness ? Overlap::kOverlapping : Overlap::kTouching;
}

TEST(Overlap2d, RandomGridPolygonsAgainstIndependentChecks) {
  std::mt19937_64 rng(17);
  int counts[3] = {0, 0, 0};
  for (int k = 0; k < 20000; ++k) {
    const Poly2 a = test::random_grid_convex(rng, 4), b = test::random_grid_convex(rng, 4);
    const Overlap o = convex_overlap(a, b);
    ASSERT_EQ(o, reference_overlap(a, b)) << k;
    ASSERT_EQ(convex_overlap(b, a), o);
    ASSERT_EQ(polygon_overlap(a, b), o);
    ++counts[int(o)];
  }
  // Each case is well represented.
  EXPECT_GT(counts[0], 2000);
  EXPECT_GT(counts[1], 2000);
  EXPECT_GT(counts[2], 2000);
}

// Simple non-convex polygons against the same checks, taken triangle by triangle.
TEST(Overlap2d, RandomNonConvexPolygonsAgainstIndependentChecks) {
  std::mt19937_64 rng(19);
  auto star = [&] { return test::random_grid_star(rng, 3); };
  int counts[3] = {0, 0, 0};
  for (int k = 0; k < 3000; ++k) {
    const Poly2 a = star(), b = k % 2 ? star() : test::random_grid_convex(rng, 4);
    const Overlap o = polygon_overlap(a, b);
    ASSERT_EQ(polygon_overlap(b, a), o);
    // Reference: the closed polygons meet iff corners or edges meet; the interiors overlap iff
    // some pair of triangles' do (each pair checked by reference_overlap).
    std::vector<glm::uvec3> ta, tb;
    triangulate_polygon(a, ta);
    auto tri = [](const Poly2& p, const glm::uvec3& t) { return Poly2{p[t.x], p[t.y], p[t.z]}; };
    Overlap expected = Overlap::kDisjoint;
    std::vector<Poly2> parts_b;
    if (is_convex(b)) {
      parts_b.push_back(b);
    } else {
      triangulate_polygon(b, tb);
      for (const glm::uvec3& t : tb) parts_b.push_back(tri(b, t));
    }
    for (const glm::uvec3& t : ta) {
      for (const Poly2& pb : parts_b)
        expected = std::max(expected, reference_overlap(tri(a, t), pb));
    }
    ASSERT_EQ(o, expected) << k;
    ++counts[int(o)];
  }
  EXPECT_GT(counts[0], 200);
  EXPECT_GT(counts[1], 100);
  EXPECT_GT(counts[2], 200);
}

// Warnock's cases.
void expect_rect(const Poly2& p, const Rect& r, RectRelation expected,
                 int line = __builtin_LINE()) {
  SCOPED_TRACE(line);
  EXPECT_EQ(classify_rect(p, r), expected);
  EXPECT_EQ(classify_rect(reversed(p), r), expected);
}

TEST(RectRelation, FourCasesWithTouchingBorders) {
  const Rect r{{0, 0}, {4, 4}};
  expect_rect({{5, 0}, {6, 0}, {6, 1}}, r, RectRelation::kDisjoint);
  expect_rect({{4, 0}, {6, 0}, {6, 4}, {4, 4}}, r, RectRelation::kDisjoint);  // shares a side
  expect_rect({{4, 4}, {6, 4}, {6, 6}}, r, RectRelation::kDisjoint);          // shares a corner
  expect_rect({{5, 2}, {4, 2}, {6, 0}}, r, RectRelation::kDisjoint);          // corner on a side
  expect_rect({{-1, 2}, {2, -1}, {-2, -2}}, r, RectRelation::kIntersecting);  // cuts a corner off
  expect_rect({{-1, 1}, {1, -1}, {-2, -2}}, r, RectRelation::kDisjoint);      // just touches (0,0)
  expect_rect({{1, 1}, {3, 1}, {2, 3}}, r, RectRelation::kContained);
  expect_rect({{0, 0}, {4, 0}, {2, 4}}, r, RectRelation::kContained);            // corners on sides
  expect_rect({{0, 0}, {4, 0}, {4, 4}, {0, 4}}, r, RectRelation::kSurrounding);  // equal
  expect_rect({{-1, -1}, {5, -1}, {5, 5}, {-1, 5}}, r, RectRelation::kSurrounding);
  expect_rect({{0, -4}, {12, 4}, {0, 4}}, r, RectRelation::kSurrounding);  // a corner on an edge
  expect_rect({{-1, -1}, {5, -1}, {2, 3}}, r, RectRelation::kIntersecting);
  expect_rect({{2, 2}, {6, 2}, {6, 6}}, r, RectRelation::kIntersecting);
  // One ulp inside or outside decides: the corner (4 - ulp, 2) pokes in, (4, 2) touches.
  const double in = std::nextafter(4.0, 0.0);
  expect_rect({{in, 2}, {6, 0}, {6, 4}}, r, RectRelation::kIntersecting);
  expect_rect({{4, 2}, {6, 0}, {6, 4}}, r, RectRelation::kDisjoint);
  // No area: never more than disjoint.
  expect_rect({{-1, 2}, {5, 2}, {6, 2}}, r, RectRelation::kDisjoint);
}

TEST(RectRelation, NonConvexPolygons) {
  const Rect r{{1, 1}, {2, 3}};
  const Poly2 u{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  expect_rect(u, r, RectRelation::kDisjoint);  // the rectangle is the notch
  expect_rect(u, Rect{{0.5, 0.5}, {2.5, 2.5}}, RectRelation::kIntersecting);
  expect_rect(u, Rect{{0, 0}, {3, 1}}, RectRelation::kSurrounding);  // the U's base
  expect_rect(u, Rect{{-1, -1}, {4, 4}}, RectRelation::kContained);
  // A polygon around the rectangle but with a dent reaching into it.
  expect_rect({{0, 0}, {3, 0}, {3, 4}, {1.5, 2}, {0, 4}}, r, RectRelation::kIntersecting);
  expect_rect({{0, 0}, {3, 0}, {3, 4}, {1.5, 3}, {0, 4}}, r, RectRelation::kSurrounding);
}

// Against the area the polygon covers in the rectangle (its triangles clipped to it): none,
// all, or part, and part within the rectangle is contained. Convex and non-convex polygons.
TEST(RectRelation, RandomPolygonsAgainstCoveredArea) {
  std::mt19937_64 rng(23);
  std::uniform_int_distribution<int> c(0, 8);
  int counts[4] = {0, 0, 0, 0};
  for (int k = 0; k < 40000; ++k) {
    const Poly2 p = k % 2 ? test::random_grid_convex(rng, 8) : test::random_grid_star(rng, 8);
    int x0 = c(rng), x1 = c(rng), y0 = c(rng), y1 = c(rng);
    if (x0 == x1 || y0 == y1) continue;
    const Rect r{{2.0 * std::min(x0, x1), 2.0 * std::min(y0, y1)},
                 {2.0 * std::max(x0, x1), 2.0 * std::max(y0, y1)}};
    std::vector<glm::uvec3> triangles;
    triangulate_polygon(p, triangles);
    double covered = 0;
    std::vector<glm::dvec2> clipped;
    for (const glm::uvec3& t : triangles) {
      clip_to_rect(Poly2{p[t.x], p[t.y], p[t.z]}, r, clipped);
      covered += std::abs(signed_area(clipped));
    }
    const double full = (r.max.x - r.min.x) * (r.max.y - r.min.y);
    bool within = true;
    for (const glm::dvec2& q : p) {
      within &= q.x >= r.min.x && q.x <= r.max.x && q.y >= r.min.y && q.y <= r.max.y;
    }
    RectRelation expected = RectRelation::kIntersecting;
    if (covered < 1e-9) {
      expected = RectRelation::kDisjoint;
    } else if (covered > full - 1e-9) {
      expected = RectRelation::kSurrounding;
    } else if (within) {
      expected = RectRelation::kContained;
    }
    ASSERT_EQ(classify_rect(p, r), expected) << k;
    ASSERT_EQ(has_area(p), signed_area(p) != 0) << k;  // simple polygons: area is |signed area|
    if (has_area(p)) {
      ASSERT_EQ(classify_rect_with_area(p, r), expected) << k;
    }
    ++counts[int(expected)];
  }
  for (int n : counts) EXPECT_GT(n, 200);  // every case well represented
}

}  // namespace
}  // namespace vsd
