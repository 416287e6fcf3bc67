// Visible regions of a painter's list: hand cases (covering, equal polygons, shared edges,
// T-junctions, polygons with no area), and random lists checked sample by sample against a
// point-sampling painter (a sample strictly inside a piece of polygon i exactly when the last
// polygon containing it is i), pieces disjoint, areas adding up to the union's; the result does
// not depend on the thread count; and the time for 50 000 small triangles, printed.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/clip2d.hpp"
#include "core/visible_regions.hpp"
#include "geometry_test_util.hpp"

namespace vsd {
namespace {

using test::Poly2;

double area(std::span<const glm::dvec2> p) { return std::abs(signed_area(p)); }

PolygonList2d list_of(const std::vector<Poly2>& polys) {
  PolygonList2d list;
  for (const Poly2& p : polys) list.push_back(p);
  return list;
}

std::vector<int32_t> iota_tags(size_t n) {
  std::vector<int32_t> tags(n);
  for (size_t i = 0; i < n; ++i) tags[i] = int32_t(100 + i);
  return tags;
}

TEST(VisibleRegions, LaterPolygonsHideEarlierOnes) {
  const std::vector<Poly2> polys = {
      {{0, 0}, {4, 0}, {4, 4}, {0, 4}},  // half hidden by the next
      {{2, 0}, {6, 0}, {6, 4}, {2, 4}},  // wholly visible
      {{7, 0}, {8, 0}, {8, 1}},          // apart
  };
  const VisibleRegions v = visible_regions(list_of(polys), iota_tags(3));
  ASSERT_EQ(v.first_piece, (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(v.piece_tag, (std::vector<int32_t>{100, 101, 102}));
  EXPECT_NEAR(v.visible_area[0], 8.0, 1e-12);
  EXPECT_NEAR(v.visible_area[1], 16.0, 1e-12);
  EXPECT_NEAR(v.visible_area[2], 0.5, 1e-12);
  EXPECT_NEAR(area(v.pieces[0]), 8.0, 1e-12);
  EXPECT_EQ(Poly2(v.pieces[1].begin(), v.pieces[1].end()), polys[1]);  // untouched: as given
}

TEST(VisibleRegions, EqualAndCoveringPolygonsHideCompletely) {
  const Poly2 square{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  const VisibleRegions v = visible_regions(
      list_of(
          {square, test::reversed(square), {{1, 1}, {2, 1}, {2, 2}}, {{-1, -1}, {9, -1}, {-1, 9}}}),
      iota_tags(4));
  EXPECT_EQ(v.first_piece, (std::vector<uint32_t>{0, 0, 0, 0, 1}));
  EXPECT_EQ(v.visible_area[0], 0.0);
  EXPECT_NEAR(v.visible_area[3], 50.0, 1e-12);
}

TEST(VisibleRegions, NeighboursSharingEdgesOrTJunctionsAreNotCut) {
  // A triangulated grid of slanted quads, then a big triangle whose edge holds the corner the
  // two small ones share (a T-junction): nothing overlaps, nothing is cut.
  std::vector<Poly2> polys;
  auto vertex = [](int i, int j) { return glm::dvec2(i * 0.7 + j * 0.13, j * 0.61); };
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const glm::dvec2 a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                       d = vertex(i, j + 1);
      polys.push_back({a, b, c});
      polys.push_back({a, c, d});
    }
  }
  polys.push_back({{10, 0}, {12, 0}, {11, 2}});
  polys.push_back({{12, 0}, {14, 0}, {13, 2}});
  polys.push_back({{11, 2}, {13, 2}, {12, 0}});
  polys.push_back({{10, 0}, {14, 0}, {12, -3}});  // below all three, edge y = 0 holds (12, 0)
  const VisibleRegions v = visible_regions(list_of(polys), iota_tags(polys.size()));
  ASSERT_EQ(v.pieces.size(), polys.size());
  for (size_t i = 0; i < polys.size(); ++i) {
    EXPECT_EQ(Poly2(v.pieces[i].begin(), v.pieces[i].end()), polys[i]);
    EXPECT_NEAR(v.visible_area[i], area(polys[i]), 1e-15);
  }
}

TEST(VisibleRegions, DegenerateInputs) {
  const std::vector<Poly2> polys = {
      {{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{-1, 2}, {5, 2}, {6, 2}},  // no area: hides nothing
      {{1, 1}, {1, 1}, {2, 1}, {2, 2}},                             // a repeated corner
      {{3, 0}, {3, 0}, {3, 0}},                                     // a point
      {{2, 3}, {3, 3}, {4, 3}, {3, 4}},                             // a collinear corner
  };
  const VisibleRegions v = visible_regions(list_of(polys), iota_tags(polys.size()));
  EXPECT_NEAR(v.visible_area[0], 16.0 - 0.5 - 1.0, 1e-12);
  EXPECT_EQ(v.visible_area[1], 0.0);
  EXPECT_EQ(v.visible_area[3], 0.0);
  EXPECT_EQ(v.first_piece[2], v.first_piece[1]);  // the segment has no pieces
  EXPECT_NEAR(v.visible_area[2], 0.5, 1e-12);
  EXPECT_NEAR(v.visible_area[4], 1.0, 1e-12);
  EXPECT_THROW(visible_regions(list_of(polys), iota_tags(2)), std::invalid_argument);
  const VisibleRegions none = visible_regions(PolygonList2d{}, {});
  EXPECT_TRUE(none.pieces.empty());
  EXPECT_EQ(none.first_piece, (std::vector<uint32_t>{0}));
}

TEST(VisibleRegions, TakesADisplayListsArraysAndChecksThem) {
  const std::vector<glm::dvec2> points{{0, 0}, {2, 0}, {2, 2}, {1, 1}, {3, 1}, {3, 3}};
  const std::vector<uint32_t> offsets{0, 3, 6};
  const std::vector<int32_t> faces{7, 9};
  const VisibleRegions v = visible_regions(points, offsets, faces);
  EXPECT_NEAR(v.visible_area[0], 2.0 - 0.5, 1e-12);
  EXPECT_NEAR(v.visible_area[1], 2.0, 1e-12);
  EXPECT_EQ(v.piece_tag.back(), 9);
  const std::vector<int32_t> one{7};
  EXPECT_THROW(visible_regions(points, offsets, one), std::invalid_argument);
  EXPECT_THROW(visible_regions(points, std::vector<uint32_t>{0, 4, 3}, faces),
               std::invalid_argument);
  EXPECT_THROW(visible_regions(points, std::vector<uint32_t>{0, 3, 7}, faces),
               std::invalid_argument);
  EXPECT_THROW(visible_regions(points, std::vector<uint32_t>{1, 3, 6}, faces),
               std::invalid_argument);
}

// A point-sampling painter over [0, w) x [0, h) at spacing `step`. Per sample: the last polygon
// strictly containing it (-1 for none), how many pieces strictly contain it and whose the last
// was, and whether it lies on any polygon's or piece's boundary (there the exact regions and the
// rounded pieces may differ, so such samples are not compared).
struct Samples {
  int nx, ny;
  double step, offset;  // sample (x, y) is at ((x + 0.5) step + offset, (y + 0.5) step + offset)
  std::vector<int32_t> top, piece_owner;
  std::vector<uint8_t> pieces_inside, on_boundary;
};

template <class F>
void for_samples_in(const Samples& s, std::span<const glm::dvec2> p, F&& f) {
  glm::dvec2 lo = p[0], hi = p[0];
  for (const glm::dvec2& q : p) lo = glm::min(lo, q), hi = glm::max(hi, q);
  lo -= s.offset, hi -= s.offset;
  const int x0 = std::max(0, int(std::ceil(lo.x / s.step - 0.5)));
  const int x1 = std::min(s.nx - 1, int(std::floor(hi.x / s.step - 0.5)));
  const int y0 = std::max(0, int(std::ceil(lo.y / s.step - 0.5)));
  const int y1 = std::min(s.ny - 1, int(std::floor(hi.y / s.step - 0.5)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      f(size_t(y) * s.nx + x,
        glm::dvec2((x + 0.5) * s.step + s.offset, (y + 0.5) * s.step + s.offset));
    }
  }
}

Samples sample(const PolygonList2d& polys, const VisibleRegions& v, double w, double h, double step,
               double offset) {
  Samples s{int(w / step), int(h / step), step, offset, {}, {}, {}, {}};
  const size_t n = size_t(s.nx) * s.ny;
  s.top.assign(n, -1);
  s.piece_owner.assign(n, -1);
  s.pieces_inside.assign(n, 0);
  s.on_boundary.assign(n, 0);
  for (size_t i = 0; i < polys.size(); ++i) {
    if (polys[i].empty()) continue;
    for_samples_in(s, polys[i], [&](size_t k, const glm::dvec2& p) {
      const Containment c = point_in_polygon(p, polys[i]);
      s.on_boundary[k] |= c == Containment::kBoundary;
      if (c == Containment::kInside) s.top[k] = int32_t(i);
    });
  }
  for (size_t i = 0; i < polys.size(); ++i) {
    for (uint32_t j = v.first_piece[i]; j < v.first_piece[i + 1]; ++j) {
      for_samples_in(s, v.pieces[j], [&](size_t k, const glm::dvec2& p) {
        const Containment c = point_in_polygon(p, v.pieces[j]);
        s.on_boundary[k] |= c == Containment::kBoundary;
        if (c == Containment::kInside) {
          s.piece_owner[k] = int32_t(i);
          ++s.pieces_inside[k];
        }
      });
    }
  }
  return s;
}

// Checks the pieces against the sampling painter; returns the number of samples compared. A
// sample exactly on the line of a cut (an edge of a later polygon, extended) may fall in the
// sub-ulp gap between two pieces' independently rounded corners along it; `offset` keeps samples
// off such lines where the polygons' corners are on a grid.
size_t check_against_samples(const PolygonList2d& polys, const VisibleRegions& v, double w,
                             double h, double step, double offset = 0) {
  const Samples s = sample(polys, v, w, h, step, offset);
  size_t compared = 0, covered = 0, overlaps = 0, wrong = 0, first_wrong = 0;
  for (size_t k = 0; k < s.top.size(); ++k) {
    overlaps += s.pieces_inside[k] > 1;
    if (s.on_boundary[k]) continue;
    ++compared;
    covered += s.top[k] >= 0;
    if (s.piece_owner[k] != s.top[k] && wrong++ == 0) first_wrong = k;
  }
  EXPECT_EQ(overlaps, 0u) << "samples inside two pieces";
  EXPECT_EQ(wrong, 0u) << "first at sample " << first_wrong << ": piece of "
                       << s.piece_owner[first_wrong] << ", painted " << s.top[first_wrong];
  // The sum of the visible areas is the union's area, which the samples estimate to within
  // about the samples on the union's boundary (bounded by the sum of the perimeters).
  double visible = 0, perimeters = 0;
  for (size_t i = 0; i < polys.size(); ++i) {
    visible += v.visible_area[i];
    for (size_t c = 0, m = polys[i].size(); c < m; ++c) {
      perimeters += glm::length(polys[i][(c + 1) % m] - polys[i][c]);
    }
  }
  EXPECT_NEAR(visible, double(covered) * step * step, perimeters * step);
  return compared;
}

TEST(VisibleRegions, NonConvexPolygonsHideAndShowAsTheirTriangles) {
  const Poly2 u{{1, 1}, {4, 1}, {4, 4}, {3, 4}, {3, 2}, {2, 2}, {2, 4}, {1, 4}};  // area 7
  const Poly2 bar{{0, 3}, {5, 3}, {5, 3.5}, {0, 3.5}};                            // area 2.5
  // The bar under the U shows through the notch and beyond the arms; the U over it is whole.
  VisibleRegions v = visible_regions(list_of({bar, u}), iota_tags(2));
  EXPECT_NEAR(v.visible_area[0], 2.5 - 2 * 0.5, 1e-12);
  EXPECT_NEAR(v.visible_area[1], 7.0, 1e-12);
  for (uint32_t j = v.first_piece[1]; j < v.first_piece[2]; ++j) {
    EXPECT_TRUE(is_convex(v.pieces[j]));
    EXPECT_EQ(v.piece_tag[j], 101);
  }
  // The U under the bar loses the bar's strip across its arms.
  v = visible_regions(list_of({u, bar}), iota_tags(2));
  EXPECT_NEAR(v.visible_area[0], 7.0 - 2 * 0.5, 1e-12);
  EXPECT_NEAR(v.visible_area[1], 2.5, 1e-12);
  const PolygonList2d polys = list_of({u, bar});
  EXPECT_GT(check_against_samples(polys, v, 6, 6, 1.0 / 64, 0.001), 140000u);
}

// n random convex polygons (triangles and quads) of about `size` in [0, w) x [0, h).
PolygonList2d random_polygons(std::mt19937_64& rng, size_t n, double w, double h, double size) {
  std::uniform_real_distribution<double> x(0, w), y(0, h), d(-size, size);
  PolygonList2d list;
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec2 c(x(rng), y(rng));
    Poly2 pts;
    for (int k = 0, m = 3 + int(i % 2); k < m; ++k) pts.push_back(c + glm::dvec2(d(rng), d(rng)));
    Poly2 p = test::convex_hull(pts);
    if (i % 3 == 0) p = test::reversed(p);
    list.push_back(p);
  }
  return list;
}

TEST(VisibleRegions, RandomListsAgreeWithAPointSamplingPainter) {
  std::mt19937_64 rng(37);
  for (int trial = 0; trial < 6; ++trial) {
    const PolygonList2d polys = random_polygons(rng, 200 + 100 * trial, 64, 64, 3 + trial);
    const VisibleRegions v = visible_regions(polys, iota_tags(polys.size()));
    double pieces_area = 0;
    for (size_t i = 0; i < polys.size(); ++i) {
      double sum = 0;
      for (uint32_t j = v.first_piece[i]; j < v.first_piece[i + 1]; ++j) {
        EXPECT_EQ(v.piece_tag[j], int32_t(100 + i));
        EXPECT_GE(signed_area(v.pieces[j]) * signed_area(polys[i]), 0);  // wound like it
        sum += area(v.pieces[j]);
      }
      EXPECT_NEAR(sum, v.visible_area[i], 1e-9);
      EXPECT_LE(v.visible_area[i], area(polys[i]) + 1e-9);
      pieces_area += sum;
    }
    EXPECT_GT(v.pieces.size(), polys.size());  // plenty of cutting went on
    EXPECT_GT(check_against_samples(polys, v, 64, 64, 1.0 / 16), 900000u);
  }
}

// Random lists on the integer grid, where shared edges, collinear edges and corners on edges are
// the rule: the same checks (samples on any boundary are skipped).
TEST(VisibleRegions, RandomGridListsAgreeWithAPointSamplingPainter) {
  std::mt19937_64 rng(41);
  PolygonList2d polys;
  for (int i = 0; i < 300; ++i) {
    Poly2 p = test::random_grid_convex(rng, 4);
    const glm::dvec2 shift(2 * std::uniform_int_distribution<int>(0, 8)(rng),
                           2 * std::uniform_int_distribution<int>(0, 8)(rng));
    for (glm::dvec2& q : p) q += shift;
    polys.push_back(p);
  }
  const VisibleRegions v = visible_regions(polys, iota_tags(polys.size()));
  EXPECT_GT(check_against_samples(polys, v, 26, 26, 1.0 / 32, 0.0123456789 / 32), 300000u);
}

TEST(VisibleRegions, ResultDoesNotDependOnTheThreadCount) {
  std::mt19937_64 rng(43);
  const PolygonList2d polys = random_polygons(rng, 5000, 300, 300, 4);
  const VisibleRegions all = visible_regions(polys, iota_tags(polys.size()));
  tbb::task_arena one(1);
  VisibleRegions single;
  one.execute([&] { single = visible_regions(polys, iota_tags(polys.size())); });
  EXPECT_EQ(all.pieces.points, single.pieces.points);
  EXPECT_EQ(all.pieces.offsets, single.pieces.offsets);
  EXPECT_EQ(all.first_piece, single.first_piece);
  EXPECT_EQ(all.visible_area, single.visible_area);
}

double total_ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void print_timing(const char* what, const PolygonList2d& polys, const VisibleRegions& v,
                  double ms) {
  double visible = 0;
  for (double a : v.visible_area) visible += a;
  std::printf(
      "[ info ] visible_regions, %s: %zu polygons -> %zu pieces, visible area %.0f px^2, "
      "%.1f ms on %d threads\n",
      what, polys.size(), v.pieces.size(), visible, ms, tbb::this_task_arena::max_concurrency());
}

// 50 000 small random triangles in a 1000 x 1000 image, covering it about once over: checked
// against the sampling painter at every pixel centre, and timed (printed, not asserted).
TEST(VisibleRegions, FiftyThousandSmallRandomTriangles) {
  std::mt19937_64 rng(47);
  PolygonList2d polys;
  std::uniform_real_distribution<double> x(0, 1000), d(-7, 7);
  for (int i = 0; i < 50000; ++i) {
    const glm::dvec2 c(x(rng), x(rng));
    polys.push_back(Poly2{c + glm::dvec2(d(rng), d(rng)), c + glm::dvec2(d(rng), d(rng)),
                          c + glm::dvec2(d(rng), d(rng))});
  }
  const auto start = std::chrono::steady_clock::now();
  const VisibleRegions v = visible_regions(polys, iota_tags(polys.size()));
  print_timing("random triangles", polys, v, total_ms_since(start));
  EXPECT_GT(check_against_samples(polys, v, 1000, 1000, 1.0), 990000u);
}

// A closed mesh of 49 152 triangles (a tessellated sphere, as a real mesh projects), seen
// orthographically and drawn back to front: the back half is hidden exactly by the front half,
// whose triangles share their edges; visible area = the projected outline's.
TEST(VisibleRegions, SphereMeshDrawnBackToFront) {
  const int n = 64;
  std::vector<std::array<glm::dvec3, 3>> tris;
  auto at = [&](int a, int side, int i, int j) {
    glm::dvec3 l;
    l[a] = side, l[(a + 1) % 3] = i, l[(a + 2) % 3] = j;
    return glm::normalize(l * (2.0 / n) - 1.0);
  };
  for (int a = 0; a < 3; ++a) {
    for (int side : {0, n}) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          glm::dvec3 q[4] = {at(a, side, i, j), at(a, side, i + 1, j), at(a, side, i + 1, j + 1),
                             at(a, side, i, j + 1)};
          tris.push_back({q[0], q[1], q[2]});
          tris.push_back({q[0], q[2], q[3]});
        }
      }
    }
  }
  auto depth = [](const std::array<glm::dvec3, 3>& t) { return t[0].z + t[1].z + t[2].z; };
  std::sort(tris.begin(), tris.end(), [&](const auto& p, const auto& q) {
    return depth(p) < depth(q);  // the eye looks down -z: far (small z) first
  });
  PolygonList2d polys;
  for (const auto& t : tris) {
    Poly2 p;
    for (const glm::dvec3& c : t) p.push_back({500 + 450 * c.x, 500 - 450 * c.y});
    polys.push_back(p);
  }
  const auto start = std::chrono::steady_clock::now();
  const VisibleRegions v = visible_regions(polys, iota_tags(polys.size()));
  print_timing("sphere mesh", polys, v, total_ms_since(start));
  double hidden_half = 0, front_half = 0;
  for (size_t i = 0; i < tris.size(); ++i) {
    (depth(tris[i]) < 0 ? hidden_half : front_half) += v.visible_area[i];
  }
  EXPECT_EQ(hidden_half, 0.0);  // not even slivers of rounding along the shared edges
  EXPECT_EQ(v.pieces.size(), tris.size() / 2);  // the front half, uncut
  EXPECT_NEAR(front_half, std::numbers::pi * 450 * 450, 0.002 * std::numbers::pi * 450 * 450);
  EXPECT_GT(check_against_samples(polys, v, 1000, 1000, 1.0), 990000u);
}

}  // namespace
}  // namespace vsd
