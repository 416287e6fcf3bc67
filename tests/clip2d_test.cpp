// Clipping projected convex polygons: by a half-plane (both sides at once, bit-identical shared
// corners), by another convex polygon, by a rectangle (new corners exactly on its border), and
// convex differences on random polygons: pieces disjoint, outside the subtrahend, and areas adding
// up, checked by areas and by point sampling.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include "core/clip2d.hpp"
#include "core/overlap2d.hpp"
#include "geometry_test_util.hpp"

namespace vsd {
namespace {

using test::Poly2;
using test::reversed;

double area(std::span<const glm::dvec2> p) { return std::abs(signed_area(p)); }

double intersection_area(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b) {
  std::vector<glm::dvec2> both;
  intersect_convex(a, b, both);
  return area(both);
}

// Convex up to rounding: no turn against the polygon's winding by more than `tol` (as twice a
// triangle's area).
bool nearly_convex(std::span<const glm::dvec2> p, double tol) {
  const double s = signed_area(p) >= 0 ? 1 : -1;
  for (size_t i = 0, n = p.size(); i < n; ++i) {
    const glm::dvec2 u = p[(i + 1) % n] - p[i], v = p[(i + 2) % n] - p[(i + 1) % n];
    if (s * (u.x * v.y - u.y * v.x) < -tol) return false;
  }
  return true;
}

const Poly2 kSquare{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
const HalfPlane kLeftOfX1{{1, 0}, {1, 1}};  // going up x = 1: the left is x <= 1

TEST(Clip2d, HalfPlaneKeepsItsSide) {
  Poly2 out;
  clip_convex(kSquare, kLeftOfX1, out);
  EXPECT_EQ(out, (Poly2{{0, 0}, {1, 0}, {1, 2}, {0, 2}}));
  EXPECT_GT(signed_area(out), 0);  // wound like the input
  clip_convex(reversed(kSquare), kLeftOfX1, out);
  EXPECT_LT(signed_area(out), 0);
  EXPECT_NEAR(area(out), 2.0, 1e-15);
  // Wholly inside: unchanged. Wholly outside, or touching the line only: nothing.
  clip_convex(kSquare, {{3, 0}, {3, 1}}, out);
  EXPECT_EQ(out, kSquare);
  clip_convex(kSquare, {{-1, 0}, {-1, 1}}, out);
  EXPECT_TRUE(out.empty());
  clip_convex(kSquare, {{0, 0}, {0, 1}}, out);  // keeps x <= 0: only the left edge
  EXPECT_TRUE(out.empty());
  // The line through two corners: those corners are kept, no new ones.
  clip_convex(kSquare, {{0, 0}, {2, 2}}, out);
  EXPECT_EQ(out, (Poly2{{0, 0}, {2, 2}, {0, 2}}));
}

TEST(Clip2d, SplitSharesItsNewCornersBitForBit) {
  const Poly2 tri{{0.1, 0.13}, {0.93, 0.37}, {0.41, 0.89}};
  const HalfPlane h{{0.05, 0.7}, {0.97, 0.2}};
  Poly2 in, out;
  split_convex(tri, h, in, out);
  ASSERT_FALSE(in.empty());
  ASSERT_FALSE(out.empty());
  EXPECT_NEAR(area(in) + area(out), area(tri), 1e-16);
  int shared = 0;
  for (const glm::dvec2& p : in) shared += std::count(out.begin(), out.end(), p) > 0;
  EXPECT_EQ(shared, 2);
  // A neighbour across the edge tri[0]-tri[1], wound the other way along it, gets the same new
  // corner on that edge.
  const Poly2 neighbour{tri[1], tri[0], {0.6, -0.3}};
  Poly2 nin, nout;
  split_convex(neighbour, h, nin, nout);
  int same = 0;
  for (const glm::dvec2& p : nin) {
    for (const glm::dvec2& q : in) {
      same += std::bit_cast<uint64_t>(p.x) == std::bit_cast<uint64_t>(q.x) &&
              std::bit_cast<uint64_t>(p.y) == std::bit_cast<uint64_t>(q.y) &&
              std::find(tri.begin(), tri.end(), p) == tri.end();
    }
  }
  EXPECT_EQ(same, 1);
}

TEST(Clip2d, IntersectionOfConvexPolygons) {
  Poly2 out;
  intersect_convex(kSquare, Poly2{{1, 1}, {3, 1}, {3, 3}, {1, 3}}, out);
  EXPECT_NEAR(area(out), 1.0, 1e-15);
  EXPECT_GT(signed_area(out), 0);
  intersect_convex(reversed(kSquare), Poly2{{1, 1}, {1, 3}, {3, 3}, {3, 1}}, out);
  EXPECT_LT(signed_area(out), 0);  // wound like the first
  EXPECT_NEAR(area(out), 1.0, 1e-15);
  intersect_convex(kSquare, Poly2{{2, 0}, {3, 0}, {3, 2}, {2, 2}}, out);  // touching: nothing
  EXPECT_TRUE(out.empty());
  intersect_convex(kSquare, Poly2{{-1, -1}, {5, -1}, {-1, 5}}, out);  // within: itself
  EXPECT_NEAR(area(out), 4.0, 1e-15);
}

TEST(Clip2d, RectangleNewCornersLieExactlyOnTheBorder) {
  const Rect r{{0.3, 0.7}, {1.9, 2.1}};
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1, 3);
  for (int k = 0; k < 2000; ++k) {
    const Poly2 p = test::convex_hull(
        {{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}});
    if (p.size() < 3) continue;
    Poly2 out;
    clip_to_rect(p, r, out);
    const RectRelation rel = classify_rect(p, r);
    ASSERT_EQ(out.empty(), rel == RectRelation::kDisjoint) << k;
    for (const glm::dvec2& q : out) {
      const bool original = std::find(p.begin(), p.end(), q) != p.end();
      ASSERT_TRUE(q.x >= r.min.x && q.x <= r.max.x && q.y >= r.min.y && q.y <= r.max.y);
      if (!original) {
        ASSERT_TRUE(q.x == r.min.x || q.x == r.max.x || q.y == r.min.y || q.y == r.max.y);
      }
    }
    // What is cut away and what is kept add up: the parts outside each side in turn.
    double outside = 0;
    const HalfPlane sides[4] = {{{r.min.x, 1}, {r.min.x, 0}},
                                {{r.max.x, 0}, {r.max.x, 1}},
                                {{0, r.min.y}, {1, r.min.y}},
                                {{1, r.max.y}, {0, r.max.y}}};
    Poly2 rest = p;
    for (const HalfPlane& h : sides) {
      Poly2 in, cut;
      split_convex(rest, h, in, cut);
      outside += area(cut);
      rest = in;
    }
    ASSERT_NEAR(area(out) + outside, area(p), 1e-12) << k;
  }
  // A polygon on the border from outside, and one inside.
  Poly2 out;
  clip_to_rect(Poly2{{1.9, 1}, {3, 1}, {3, 2}}, r, out);
  EXPECT_TRUE(out.empty());
  clip_to_rect(Poly2{{1, 1}, {1.5, 1}, {1.5, 1.5}}, r, out);
  EXPECT_EQ(out, (Poly2{{1, 1}, {1.5, 1}, {1.5, 1.5}}));
  // A non-convex U clipped across both arms: weakly simple, with the right area.
  const Poly2 notched{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  clip_to_rect(notched, Rect{{-1, 2}, {4, 4}}, out);
  EXPECT_NEAR(area(out), 2.0, 1e-15);
}

TEST(Clip2d, ConvexDifferenceBasics) {
  PolygonList2d out;
  // A hole in the middle: four pieces around it.
  convex_difference(kSquare, Poly2{{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}}, out);
  EXPECT_EQ(out.size(), 4u);
  double sum = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    sum += area(out[i]);
    EXPECT_GT(signed_area(out[i]), 0);  // wound like a
    EXPECT_TRUE(is_convex(out[i]));
  }
  EXPECT_NEAR(sum, 3.0, 1e-15);
  // Disjoint or only touching: a itself. Within: nothing.
  out.clear();
  convex_difference(kSquare, Poly2{{2, 0}, {3, 0}, {3, 2}}, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(Poly2(out[0].begin(), out[0].end()), kSquare);
  out.clear();
  convex_difference(kSquare, Poly2{{-1, -1}, {3, -1}, {3, 3}, {-1, 3}}, out);
  EXPECT_TRUE(out.empty());
  // Equal: nothing left.
  convex_difference(kSquare, reversed(kSquare), out);
  EXPECT_TRUE(out.empty());
  // Sharing an edge and overlapping: one piece.
  convex_difference(kSquare, Poly2{{1, 0}, {2, 0}, {2, 2}, {1, 2}}, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(area(out[0]), 2.0, 1e-15);
}

// A polygon minus two polygons that share an edge and together cover it: the first difference
// leaves pieces whose corners on the shared edge's line are rounded, a hair to either side of it;
// the second must leave nothing, not slivers of that hair's width.
TEST(Clip2d, DifferencesLeaveNoRoundingSlivers) {
  std::mt19937_64 rng(53);
  std::uniform_real_distribution<double> u(0, 1);
  int cut = 0;
  for (int k = 0; k < 2000; ++k) {
    // A big triangle split along a slanted line through a random point of its base; a smaller
    // triangle inside it, crossing the line.
    const glm::dvec2 p0(-10 * u(rng), -10 * u(rng)), p1(20 + 10 * u(rng), -10 * u(rng)),
        p2(5 + 5 * u(rng), 20 + 10 * u(rng));
    const glm::dvec2 m = p0 + (p1 - p0) * (0.2 + 0.6 * u(rng));
    const Poly2 left{p0, m, p2}, right{m, p1, p2};
    const glm::dvec2 c = m + (p2 - m) * (0.2 + 0.3 * u(rng));
    const Poly2 small{c + glm::dvec2(-3 * u(rng) - 1, -u(rng)),
                      c + glm::dvec2(3 * u(rng) + 1, -u(rng)),
                      c + glm::dvec2(u(rng), 2 * u(rng) + 1)};
    const Poly2 big{p0, p1, p2};
    if (!std::all_of(small.begin(), small.end(), [&](const glm::dvec2& q) {
          return point_in_polygon(q, big) == Containment::kInside;
        })) {
      continue;
    }
    PolygonList2d once, twice;
    convex_difference(small, left, once);
    for (size_t i = 0; i < once.size(); ++i) convex_difference(once[i], right, twice);
    cut += once.size() > 0;
    ASSERT_EQ(twice.size(), 0u) << k << ": a sliver of area " << area(twice[0]);
  }
  EXPECT_GT(cut, 1000);
}

// Random convex polygons, on the degenerate grid and in general position: the pieces of a \ b
// are convex (up to rounding), wound like a, pairwise disjoint and disjoint from b (up to the
// rounding of their new corners), their areas plus a ∩ b's add up to a's, and sampled points of a
// lie in a piece exactly when they are not inside b.
TEST(Clip2d, RandomConvexDifferences) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0, 10);
  int split = 0;
  for (int k = 0; k < 4000; ++k) {
    Poly2 a, b;
    if (k % 2) {
      a = test::random_grid_convex(rng, 4);
      b = test::random_grid_convex(rng, 4);
    } else {
      Poly2 pa, pb;
      for (int i = 0; i < 7; ++i) pa.push_back({u(rng), u(rng)}), pb.push_back({u(rng), u(rng)});
      a = test::convex_hull(pa);
      b = test::reversed(test::convex_hull(pb));
    }
    PolygonList2d pieces;
    convex_difference(a, b, pieces);
    const double scale = 100;  // squared extent of the coordinates
    const double tol = 1e-13 * scale;
    double sum = 0;
    for (size_t i = 0; i < pieces.size(); ++i) {
      const std::span<const glm::dvec2> p = pieces[i];
      sum += area(p);
      ASSERT_TRUE(nearly_convex(p, tol));
      ASSERT_TRUE(signed_area(p) * signed_area(a) >= 0);
      ASSERT_LE(intersection_area(p, b), tol);
      for (size_t j = 0; j < i; ++j) ASSERT_LE(intersection_area(p, pieces[j]), tol);
    }
    split += pieces.size() > 1;
    ASSERT_NEAR(sum + intersection_area(a, b), area(a), tol) << k;
    // Sampling (points on any boundary skipped): a point is inside one piece iff it is inside a
    // and outside b.
    std::uniform_real_distribution<double> s(-1, 11);
    for (int t = 0; t < 50; ++t) {
      const glm::dvec2 q(s(rng), s(rng));
      const Containment in_a = point_in_polygon(q, a), in_b = point_in_polygon(q, b);
      if (in_a == Containment::kBoundary || in_b == Containment::kBoundary) continue;
      int in_pieces = 0;
      bool on_piece_boundary = false;
      for (size_t i = 0; i < pieces.size(); ++i) {
        const Containment c = point_in_polygon(q, pieces[i]);
        in_pieces += c == Containment::kInside;
        on_piece_boundary |= c == Containment::kBoundary;
      }
      if (on_piece_boundary) continue;
      const bool expected = in_a == Containment::kInside && in_b == Containment::kOutside;
      ASSERT_EQ(in_pieces, expected ? 1 : 0) << k;
    }
  }
  EXPECT_GT(split, 500);
}

}  // namespace
}  // namespace vsd
