// Polygon triangulation (core/polygon2d, core/polygon): on many random and adversarial simple
// polygons (random polygons untangled on a small grid, stars, combs, spirals, histograms, long
// collinear runs, repeated corners, coordinates scaled to 2^±900, both windings) the triangles are
// n - 2, none is wound backwards, their signed areas add up exactly to the polygon's, and every
// sample point of a grid strictly inside the polygon is inside exactly one triangle, or on the
// boundary of two or more and inside none (exact tests). A polygon that is not simple gets the fan
// of its distinct corners. The 3-D triangulation keeps its contract (n - 2 triangles, the fan for
// convex polygons), and a face of 10^5 corners loads and renders quickly with the same face ids
// in the z-buffer and the ray caster as the exact point-in-polygon truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/polygon.hpp"
#include "core/polygon2d.hpp"
#include "core/predicates.hpp"
#include "geometry_test_util.hpp"
#include "test_util.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

using test::Poly2;

// The corners without consecutive repeats (nor a last corner repeating the first), as
// triangulate_polygon counts them.
size_t distinct(const Poly2& p) {
  Poly2 q;
  for (const glm::dvec2& c : p) {
    if (q.empty() || q.back() != c) q.push_back(c);
  }
  while (q.size() > 1 && q.back() == q.front()) q.pop_back();
  return q.size();
}

// Exactly whether the boundary neither crosses nor touches itself (consecutive repeats aside).
bool simple(const Poly2& p) {
  Poly2 q;
  for (const glm::dvec2& c : p) {
    if (q.empty() || q.back() != c) q.push_back(c);
  }
  while (q.size() > 1 && q.back() == q.front()) q.pop_back();
  const size_t n = q.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec2 &a = q[i], &b = q[(i + 1) % n], &c = q[(i + 2) % n];
    const glm::dvec2 u = a - b, w = c - b;
    if (orient2d(a, b, c) == 0 && u.x * w.x + u.y * w.y > 0) return false;  // doubles back
    for (size_t j = i + 2; j < n; ++j) {
      if ((j + 1) % n == i) continue;
      if (segments_meet(q[i], q[(i + 1) % n], q[j], q[(j + 1) % n])) return false;
    }
  }
  return true;
}

// Twice the signed area of the triangle or polygon, exact for corners on an integer grid below
// 2^26 (the products fit 2^53, the sums 127 bits).
__extension__ using Wide = __int128;

Wide twice_area(const Poly2& p, std::initializer_list<uint32_t> idx) {
  const std::vector<uint32_t> k(idx);
  Wide sum = 0;
  for (size_t i = 0; i < k.size(); ++i) {
    const glm::dvec2 &a = p[k[i]], &b = p[k[(i + 1) % k.size()]];
    sum += Wide(int64_t(a.x)) * int64_t(b.y) - Wide(int64_t(a.y)) * int64_t(b.x);
  }
  return sum;
}

Wide twice_area(const Poly2& p) {
  Wide sum = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const glm::dvec2 &a = p[i], &b = p[(i + 1) % p.size()];
    sum += Wide(int64_t(a.x)) * int64_t(b.y) - Wide(int64_t(a.y)) * int64_t(b.x);
  }
  return sum;
}

bool on_grid(const Poly2& p) {
  return std::all_of(p.begin(), p.end(), [](const glm::dvec2& c) {
    return c == glm::round(c) && std::abs(c.x) < 0x1p26 && std::abs(c.y) < 0x1p26;
  });
}

// The exact winding of a simple polygon: the turn at its lowest-leftmost corner.
int winding(const Poly2& p) {
  size_t lo = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    if (p[i].y < p[lo].y || (p[i].y == p[lo].y && p[i].x < p[lo].x)) lo = i;
  }
  const size_t n = p.size();
  size_t a = (lo + n - 1) % n, b = (lo + 1) % n;
  while (p[a] == p[lo]) a = (a + n - 1) % n;
  while (p[b] == p[lo]) b = (b + 1) % n;
  return orient2d(p[a], p[lo], p[b]);
}

// The triangulation of a simple polygon covers it exactly (see the file comment); `samples` per
// axis over its bounding box.
void expect_covers(const Poly2& p, const std::vector<glm::uvec3>& tris, int samples) {
  const size_t m = distinct(p);
  ASSERT_EQ(tris.size(), m - 2);
  const int s = winding(p);
  for (const glm::uvec3& t : tris) {
    ASSERT_TRUE(t.x < p.size() && t.y < p.size() && t.z < p.size());
    ASSERT_GE(s * orient2d(p[t.x], p[t.y], p[t.z]), 0) << "wound backwards";
  }
  if (on_grid(p)) {
    Wide sum = 0;
    for (const glm::uvec3& t : tris) sum += twice_area(p, {t.x, t.y, t.z});
    ASSERT_TRUE(sum == twice_area(p)) << "the areas do not add up";
  }
  // Sample points off the grid's lines, counted per triangle over its own bounding box.
  const Rect box = bounds_of(p);
  const glm::dvec2 step = (box.max - box.min) / double(samples);
  auto sample = [&](int i, int j) {
    return box.min + step * glm::dvec2(i + 0.3183098861837907, j + 0.7071067811865476);
  };
  std::vector<int> open(size_t(samples) * samples, 0), closed(open.size(), 0);
  for (const glm::uvec3& t : tris) {
    const glm::dvec2 &a = p[t.x], &b = p[t.y], &c = p[t.z];
    if (orient2d(a, b, c) == 0) continue;
    const glm::dvec2 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
    const int i0 = std::max(0, int((lo.x - box.min.x) / step.x) - 1);
    const int i1 = std::min(samples - 1, int((hi.x - box.min.x) / step.x) + 1);
    const int j0 = std::max(0, int((lo.y - box.min.y) / step.y) - 1);
    const int j1 = std::min(samples - 1, int((hi.y - box.min.y) / step.y) + 1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const glm::dvec2 q = sample(i, j);
        const int o1 = s * orient2d(a, b, q), o2 = s * orient2d(b, c, q),
                  o3 = s * orient2d(c, a, q);
        if (o1 < 0 || o2 < 0 || o3 < 0) continue;
        ++closed[size_t(j) * samples + i];
        open[size_t(j) * samples + i] += o1 > 0 && o2 > 0 && o3 > 0;
      }
    }
  }
  for (int j = 0; j < samples; ++j) {
    for (int i = 0; i < samples; ++i) {
      const size_t k = size_t(j) * samples + i;
      switch (point_in_polygon(sample(i, j), p)) {
        case Containment::kInside:
          ASSERT_TRUE((open[k] == 1 && closed[k] == 1) || (open[k] == 0 && closed[k] >= 2))
              << "sample (" << i << ", " << j << ") in " << open[k] << " triangles, on "
              << closed[k] - open[k] << " more";
          break;
        case Containment::kOutside:
          ASSERT_EQ(closed[k], 0) << "sample (" << i << ", " << j << ") outside";
          break;
        case Containment::kBoundary:
          ASSERT_EQ(open[k], 0);
          break;
      }
    }
  }
}

// The fan of the distinct corners: what a polygon that is not simple gets.
std::vector<glm::uvec3> distinct_fan(const Poly2& p) {
  std::vector<uint32_t> ring;
  for (uint32_t i = 0; i < p.size(); ++i) {
    if (ring.empty() || p[ring.back()] != p[i]) ring.push_back(i);
  }
  while (ring.size() > 1 && p[ring.back()] == p[ring.front()]) ring.pop_back();
  std::vector<glm::uvec3> fan;
  for (size_t k = 1; k + 1 < ring.size(); ++k) fan.emplace_back(ring[0], ring[k], ring[k + 1]);
  return fan;
}

std::string describe(const Poly2& p) {
  std::ostringstream s;
  s << "polygon";
  for (const glm::dvec2& c : p) s << " (" << c.x << ", " << c.y << ")";
  return s.str();
}

// Any polygon: a simple one is covered exactly, any other gets the fan. `simple_known` skips the
// quadratic test of simplicity for big polygons made simple.
void check(const Poly2& p, int samples, bool simple_known) {
  std::vector<glm::uvec3> tris;
  triangulate_polygon(p, tris);
  if (simple_known || simple(p)) {
    expect_covers(p, tris, samples);
  } else {
    ASSERT_EQ(tris, distinct_fan(p)) << describe(p);
  }
}

// Both windings, and turned by a quarter (x, y) -> (-y, x) so that the sweep meets the shape
// sideways.
void check_all_ways(const Poly2& p, int samples = 48, bool simple_known = false) {
  Poly2 turned;
  for (const glm::dvec2& c : p) turned.push_back({-c.y, c.x});
  for (const Poly2& q : {p, turned}) {
    ASSERT_NO_FATAL_FAILURE(check(q, samples, simple_known));
    ASSERT_NO_FATAL_FAILURE(check(test::reversed(q), samples, simple_known));
  }
}

// Random corners on a small grid in random order, with crossings undone by 2-opt moves (reverse
// the path between two crossing edges) a bounded number of times: mostly simple, full of
// collinear corners and corners on edges, sometimes still crossing.
Poly2 random_untangled(std::mt19937_64& rng, int n, int cells) {
  std::uniform_int_distribution<int> coord(0, cells);
  Poly2 p;
  for (int i = 0; i < n; ++i) p.push_back({coord(rng), coord(rng)});
  for (int moves = 0; moves < 20 * n; ++moves) {
    bool crossed = false;
    for (int i = 0; i < n && !crossed; ++i) {
      for (int j = i + 2; j < n && !crossed; ++j) {
        if ((j + 1) % n == i) continue;
        const glm::dvec2 &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
        if (orient2d(a, b, c) * orient2d(a, b, d) < 0 &&
            orient2d(c, d, a) * orient2d(c, d, b) < 0) {
          std::reverse(p.begin() + i + 1, p.begin() + j + 1);
          crossed = true;
        }
      }
    }
    if (!crossed) break;
  }
  return p;
}

// A random star-shaped (so simple) polygon around the origin on an even integer grid, with the
// midpoints of some edges added as collinear corners. The angles are spread enough that rounding
// to the grid keeps their order.
Poly2 random_star(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> jitter(-0.25, 0.25), radius(0.2, 1.0);
  std::bernoulli_distribution midpoint(0.3);
  Poly2 p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * (k + jitter(rng)) / n, r = 128 * radius(rng);
    p.push_back(2.0 * glm::round(glm::dvec2(r * std::cos(a), r * std::sin(a)) / 2.0));
  }
  Poly2 q;
  for (int k = 0; k < n; ++k) {
    q.push_back(p[k]);
    if (midpoint(rng)) q.push_back((p[k] + p[(k + 1) % n]) / 2.0);
  }
  return q;
}

// An x-monotone histogram: bars of random heights on a flat base, many corners level with each
// other; turned, every bar's end is a split or merge corner of the sweep.
Poly2 histogram(std::mt19937_64& rng, int bars, int height) {
  std::uniform_int_distribution<int> h(1, height);
  Poly2 p{{0, 0}, {bars, 0}};
  for (int x = bars; x > 0; --x) {
    const int y = h(rng);
    p.push_back({x, y});
    p.push_back({x - 1, y});
  }
  return p;
}

// Every edge cut into `pieces` collinear parts (exact: the corners stay on the grid when `pieces`
// divides the edge's steps, else the edge is kept).
Poly2 with_collinear_runs(const Poly2& p, int pieces) {
  Poly2 q;
  for (size_t i = 0; i < p.size(); ++i) {
    const glm::dvec2 a = p[i], d = p[(i + 1) % p.size()] - a;
    q.push_back(a);
    if (std::fmod(d.x, pieces) != 0 || std::fmod(d.y, pieces) != 0) continue;
    for (int k = 1; k < pieces; ++k) q.push_back(a + d * (double(k) / pieces));
  }
  return q;
}

// Some corners repeated, one to three times in a row, and the first repeated at the end.
Poly2 with_repeats(std::mt19937_64& rng, const Poly2& p) {
  std::uniform_int_distribution<int> times(0, 3);
  Poly2 q;
  for (const glm::dvec2& c : p)
    q.insert(q.end(), size_t(1 + (times(rng) == 3 ? times(rng) : 0)), c);
  q.push_back(p.front());
  return q;
}

TEST(Triangulate, SmallCases) {
  std::vector<glm::uvec3> tris;
  triangulate_polygon(Poly2{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, tris);
  EXPECT_EQ(tris, (std::vector<glm::uvec3>{{0, 1, 2}, {0, 2, 3}}));  // a fan
  tris.clear();
  triangulate_polygon(Poly2{{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 0}}, tris);  // repeats dropped
  EXPECT_EQ(tris, (std::vector<glm::uvec3>{{0, 1, 3}}));
  tris.clear();
  triangulate_polygon(Poly2{{0, 0}, {1, 1}}, tris);
  EXPECT_TRUE(tris.empty());
  const Poly2 u{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  check_all_ways(u);
  // A reflex corner exactly on a would-be diagonal, with and without collinear corners.
  check_all_ways(Poly2{{0, 0}, {4, 0}, {4, 4}, {2, 2}, {0, 4}});
  check_all_ways(Poly2{{0, 0}, {2, 0}, {4, 0}, {4, 4}, {2, 2}, {0, 4}, {0, 2}});
  // Split and merge corners level with each other and with their helpers.
  check_all_ways(Poly2{{0, 0}, {6, 0}, {6, 4}, {5, 4}, {4, 2}, {3, 4}, {2, 2}, {1, 4}, {0, 4}});
  check_all_ways(Poly2{{0, 2}, {1, 0}, {2, 2}, {3, 0}, {4, 2}, {4, 4}, {0, 4}});
}

TEST(Triangulate, PolygonsThatAreNotSimpleGetTheFan) {
  std::vector<Poly2> bad = {
      {{0, 0}, {2, 2}, {2, 0}, {0, 2}},                          // a bow tie
      {{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}},                  // a corner on an edge
      {{0, 0}, {4, 0}, {2, 2}, {4, 4}, {0, 4}, {2, 2}},          // a corner visited twice
      {{0, 0}, {4, 0}, {4, 2}, {6, 2}, {4, 2}, {4, 4}, {0, 4}},  // a spike out
      {{0, 0}, {4, 0}, {4, 4}, {2, 4}, {2, 1}, {2, 4}, {0, 4}},  // a slit in
      {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}, {1, 1}, {3, 1}, {3, 3}, {1, 3}, {1, 1}},  // a hole
  };
  Poly2 pentagram;
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * std::numbers::pi * (2 * k % 5) / 5;
    pentagram.push_back(glm::round(1000.0 * glm::dvec2(std::cos(a), std::sin(a))));
  }
  bad.push_back(pentagram);
  for (const Poly2& p : bad) {
    ASSERT_FALSE(simple(p));
    check_all_ways(p);
  }
}

TEST(Triangulate, RandomPolygonsOnASmallGrid) {
  std::mt19937_64 rng(8);
  int simple_ones = 0, others = 0;
  for (int k = 0; k < 3000; ++k) {
    const Poly2 p = random_untangled(rng, 4 + k % 17, k % 3 == 0 ? 4 : 12);
    (simple(p) ? simple_ones : others)++;
    ASSERT_NO_FATAL_FAILURE(check_all_ways(p, 24)) << "polygon " << k;
  }
  EXPECT_GT(simple_ones, 1000);  // both kinds were tried
  EXPECT_GT(others, 100);
}

TEST(Triangulate, RandomStarsHistogramsWithRunsAndRepeats) {
  std::mt19937_64 rng(9);
  for (int k = 0; k < 300; ++k) {
    const Poly2 star = test::random_grid_star(rng, 8, 6), round = random_star(rng, 4 + k % 40);
    const Poly2 bars = histogram(rng, 3 + k % 30, 1 + k % 7);
    for (const Poly2& p : {star, round, bars, with_collinear_runs(bars, 1 + k % 4)}) {
      ASSERT_NO_FATAL_FAILURE(check_all_ways(p, 24));
      ASSERT_NO_FATAL_FAILURE(check_all_ways(with_repeats(rng, p), 24));
    }
  }
}

TEST(Triangulate, CombsSpiralsAndStars) {
  for (const int n : {8, 12, 100, 1000, 3000}) {
    for (const Poly2& p : {test::comb(n), test::spiral(n), test::star(n)}) {
      ASSERT_GT(signed_area(p), 0);
      if (n <= 100) {
        ASSERT_TRUE(simple(p));
      }
      ASSERT_NO_FATAL_FAILURE(check_all_ways(p, n <= 100 ? 64 : 32, true));
    }
  }
  // A comb whose spine and teeth are long collinear runs (2000 corners on its bottom edge alone).
  Poly2 comb = test::comb(40);
  for (glm::dvec2& c : comb) c *= glm::dvec2(2000, 1);
  ASSERT_NO_FATAL_FAILURE(check_all_ways(with_collinear_runs(comb, 1000), 100, true));
}

TEST(Triangulate, HugeAndTinyCoordinatesGiveTheSameTriangles) {
  // Scaling by a power of two changes no orientation, so the triangles are the same; the exact
  // tests then check them at the scaled coordinates.
  std::mt19937_64 rng(10);
  for (int k = 0; k < 40; ++k) {
    const Poly2 p = k % 2 == 0 ? test::comb(4 + 4 * k) : random_untangled(rng, 12, 10);
    std::vector<glm::uvec3> reference;
    triangulate_polygon(p, reference);
    for (const int e : {-900, -300, 300, 900}) {
      Poly2 scaled = p;
      for (glm::dvec2& c : scaled) c = glm::dvec2(std::ldexp(c.x, e), std::ldexp(c.y, e));
      std::vector<glm::uvec3> tris;
      triangulate_polygon(scaled, tris);
      ASSERT_EQ(tris, reference) << "scale 2^" << e;
      if (simple(scaled)) {
        ASSERT_NO_FATAL_FAILURE(expect_covers(scaled, tris, 24));
      }
    }
  }
}

// The 3-D triangulation: n - 2 triangles always, the fan (0, i, i + 1) for a convex polygon, and
// for a non-convex one in a tilted plane the 2-D triangulation of its projection (checked there).
TEST(Triangulate, ThreeDimensionalPolygonsKeepTheirContract) {
  auto lift = [](const Poly2& p) {  // onto the plane z = x / 2 + y / 4 (exact for small grids)
    std::vector<glm::dvec3> c;
    for (const glm::dvec2& q : p) c.push_back({q.x, q.y, q.x / 2 + q.y / 4});
    return c;
  };
  std::vector<glm::uvec3> tris;
  const Poly2 hexagon{{0, 0}, {2, 0}, {3, 1}, {3, 2}, {2, 3}, {0, 2}};
  for (const Poly2& p : {hexagon, test::reversed(hexagon)}) {
    tris.clear();
    triangulate_polygon(lift(p), tris);
    EXPECT_EQ(tris, (std::vector<glm::uvec3>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}));
  }
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200; ++k) {
    Poly2 p = k % 2 ? histogram(rng, 3 + k % 20, 5) : test::comb(4 + 4 * (k % 9));
    if (k % 4 >= 2) p = test::reversed(p);
    if (k % 3 == 0) p = with_repeats(rng, p);
    tris.clear();
    triangulate_polygon(lift(p), tris);
    ASSERT_EQ(tris.size(), p.size() - 2);
    // The repeated corners' triangles have no area; the others are the 2-D triangulation.
    std::vector<glm::uvec3> flat;
    for (const glm::uvec3& t : tris) {
      if (p[t.x] != p[t.y] && p[t.y] != p[t.z] && p[t.z] != p[t.x]) flat.push_back(t);
    }
    ASSERT_NO_FATAL_FAILURE(expect_covers(p, flat, 24));
  }
  // A face not simple in its plane still gets n - 2 triangles of its corners.
  for (const Poly2& p : {Poly2{{0, 0}, {2, 2}, {2, 0}, {0, 2}}, test::reversed(test::comb(40))}) {
    Poly2 q = p;
    if (q.size() > 4) std::swap(q[3], q[20]);
    tris.clear();
    triangulate_polygon(lift(q), tris);
    ASSERT_EQ(tris.size(), q.size() - 2);
    for (const glm::uvec3& t : tris)
      EXPECT_TRUE(t.x < q.size() && t.y < q.size() && t.z < q.size());
  }
}

// A comb of 10^5 corners as one face of an OFF file, in pixel coordinates of test::pixel_view:
// 25000 teeth (test::comb) in row 1, the spine in row 2, each edge on the rasteriser's 1/256-pixel
// grid (so snapping moves nothing) and never through a pixel centre, so every pixel has one right
// answer: the exact point in polygon.
class HugePolygon : public test::ScratchDirTest {};

TEST_F(HugePolygon, LoadsAndRendersWithTheZBufferAndTheRayCaster) {
  constexpr int kCorners = 100000, kWidth = 600, kHeight = 4;
  Poly2 pixels;  // x right, y down
  for (const glm::dvec2& c : test::comb(kCorners)) {
    const int x = 3 * int(c.x), column = x % 256 == 128 ? x + 1 : x;  // off the pixel centres
    pixels.push_back({4 + column / 256.0, (c.y == 0 ? 3 : (c.y == 1 ? 2 : 1)) + 1 / 256.0});
  }
  std::ostringstream off;
  off << "OFF\n" << kCorners << " 1 0\n" << std::setprecision(17);
  for (const glm::dvec2& c : pixels) off << c.x << ' ' << -c.y << " 0\n";  // world y is up
  off << kCorners;
  for (int i = 0; i < kCorners; ++i) off << ' ' << i;
  const std::string path = write("comb.off", off.str() + "\n");

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Scene scene = load_scene(path);
  ASSERT_EQ(scene.meshes.at(0).face_size(0), size_t(kCorners));
  const View view = test::pixel_view(kWidth, kHeight);
  const auto t1 = Clock::now();
  const Frame zbuffer = test::render_with("zbuffer", scene, view);
  const auto t2 = Clock::now();
  const Frame raycast = test::render_with("raycast", scene, view);
  const auto t3 = Clock::now();
  const auto ms = [](auto a, auto b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::printf("[ info ] a face of %d corners: load %.0f ms, zbuffer %.0f ms, raycast %.0f ms\n",
              kCorners, ms(t0, t1), ms(t1, t2), ms(t2, t3));
  size_t covered = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      // Rows 0 and 3 lie above and below every corner.
      const Containment c =
          y == 0 || y == 3 ? Containment::kOutside : point_in_polygon({x + 0.5, y + 0.5}, pixels);
      ASSERT_NE(c, Containment::kBoundary);
      const int32_t want = c == Containment::kInside ? 0 : -1;
      covered += want == 0;
      const size_t i = size_t(y) * kWidth + x;
      ASSERT_EQ(zbuffer.face[i], want) << "z-buffer at pixel (" << x << ", " << y << ")";
      ASSERT_EQ(raycast.face[i], want) << "ray caster at pixel (" << x << ", " << y << ")";
    }
  }
  EXPECT_GT(covered, size_t(kWidth));  // the spine and some teeth
}

// docs/limits.md: a face has at most 2^24 corners; one more is refused in one line naming the
// file (a loaded mesh's name) and the face.
TEST(Limits, AFaceHasAtMost2To24Corners) {
  Scene scene;
  Mesh mesh;
  mesh.name = "big.off";
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.add_face({0, 1, 2});
  mesh.indices.resize(3 + size_t(kMaxFaceCorners) + 1);
  for (size_t i = 3; i < mesh.indices.size(); ++i) mesh.indices[i] = uint32_t(i % 3);
  mesh.face_offsets = {0, 3, uint32_t(mesh.indices.size())};
  mesh.face_material = {0, 0};
  scene.meshes.push_back(std::move(mesh));
  scene.objects.emplace_back();
  try {
    validate(scene);
    ADD_FAILURE() << "a face of 2^24 + 1 corners was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "mesh 0 'big.off': face 1 has 16777217 corners (at most 16777216, see "
                 "docs/limits.md)");
  }
  // One corner fewer is accepted.
  Mesh& big = scene.meshes[0];
  big.indices.pop_back();
  big.face_offsets.back() -= 1;
  EXPECT_NO_THROW(validate(scene));
}

// Mesh::triangle_indices, what the occlusion culler is fed: a concave face becomes n - 2
// triangles of its own corners covering exactly its area (a fan from the wrong corner would reach
// outside it), a triangle stays itself, and an index past the positions is an error naming it.
TEST(Triangulate, MeshTriangleIndicesKeepEachFaceWhole) {
  Mesh m;
  m.name = "l.off";
  // An L: concave at corner 3; a fan from corner 0 would cover the notch.
  for (const glm::vec3 p : {glm::vec3(2, 0, 0), glm::vec3(2, 2, 0), glm::vec3(1, 2, 0),
                            glm::vec3(1, 1, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 0)})
    m.positions.push_back(p);
  m.add_face({0, 1, 2, 3, 4, 5});
  m.add_face({0, 1, 5});
  const std::vector<uint32_t> t = m.triangle_indices();
  ASSERT_EQ(t.size(), 3u * (4 + 1));
  double area = 0;
  for (size_t i = 0; i < 12; i += 3) {
    const glm::dvec3 a = m.positions[t[i]], b = m.positions[t[i + 1]], c = m.positions[t[i + 2]];
    const double z = glm::cross(b - a, c - a).z;
    EXPECT_GE(z, 0) << "wound like the face";
    area += 0.5 * z;
  }
  EXPECT_DOUBLE_EQ(area, 3.0);
  EXPECT_EQ(std::vector<uint32_t>(t.end() - 3, t.end()), (std::vector<uint32_t>{0, 1, 5}));
  m.add_face({0, 1, 9});
  test::expect_contains(test::error_of([&] { (void)m.triangle_indices(); }),
                        "l.off: face 2: index 9 past the 6 positions");
}

}  // namespace
}  // namespace vsd
