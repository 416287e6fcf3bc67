// Random polygons and exact reference checks shared by the 2-D geometry tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "core/predicates.hpp"

namespace vsd::test {

using Poly2 = std::vector<glm::dvec2>;

inline Poly2 reversed(Poly2 p) {
  std::reverse(p.begin(), p.end());
  return p;
}

// The convex hull (Andrew's monotone chain, exact turns), counter-clockwise, no collinear corners.
inline Poly2 convex_hull(Poly2 pts) {
  std::sort(pts.begin(), pts.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Poly2 hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && orient2d(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && orient2d(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

// A random convex polygon on a small even integer grid [0, 2 cells]^2 (so that shared edges,
// collinear edges and corners on edges are common), of random winding, sometimes with an edge's
// midpoint added as a collinear corner, sometimes with no area (a segment or a point).
inline Poly2 random_grid_convex(std::mt19937_64& rng, int cells) {
  std::uniform_int_distribution<int> coord(0, cells), count(1, 6);
  Poly2 pts;
  for (int i = 0, n = count(rng); i < n; ++i) pts.push_back({2.0 * coord(rng), 2.0 * coord(rng)});
  Poly2 p = convex_hull(pts);
  if (p.size() >= 3 && std::bernoulli_distribution(0.3)(rng)) {
    const size_t e = std::uniform_int_distribution<size_t>(0, p.size() - 1)(rng);
    p.insert(p.begin() + e + 1, (p[e] + p[(e + 1) % p.size()]) / 2.0);
  }
  if (std::bernoulli_distribution(0.5)(rng)) p = reversed(p);
  return p;
}

// A random simple polygon on the even integer grid, often non-convex: eight corners around a
// grid point, each 1 to `reach` steps out along one of the eight compass directions (so it is
// star-shaped around that point), of random winding.
inline Poly2 random_grid_star(std::mt19937_64& rng, int cells, int reach = 3) {
  std::uniform_int_distribution<int> r(1, reach), centre(0, cells);
  const glm::dvec2 c(2 * centre(rng), 2 * centre(rng));
  const glm::dvec2 dirs[8] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  Poly2 p;
  for (const glm::dvec2& d : dirs) p.push_back(c + d * double(r(rng)));
  return std::bernoulli_distribution(0.5)(rng) ? reversed(p) : p;
}

// Simple polygons of n corners (n a multiple of 4), counter-clockwise, on an integer grid of at
// most 2^24 per axis, that are hard to triangulate quickly: each has n/2 reflex corners. They serve
// the triangulation's tests and its benchmark (bench/triangulate_bench.cpp).
//
// A comb: n/4 teeth of width 1 standing on a spine.
inline Poly2 comb(int n) {
  const int teeth = std::max(1, n / 4);
  Poly2 p{{0, 0}, {2 * teeth - 1, 0}};
  for (int t = teeth - 1; t >= 0; --t) {
    p.push_back({2 * t + 1, 1000});
    p.push_back({2 * t, 1000});
    if (t > 0) p.push_back({2 * t, 1}), p.push_back({2 * t - 1, 1});
  }
  return p;
}

// A star: corners alternately on two circles (radii 2^23 and 2^22).
inline Poly2 star(int n) {
  Poly2 p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n, r = k % 2 == 0 ? 0x1p23 : 0x1p22;
    p.push_back(glm::round(glm::dvec2(r * std::cos(a), r * std::sin(a))));
  }
  return p;
}

// A spiral: an arm of width pi wound round up to 20 times between the Archimedean spirals
// r = theta + 1 and r = theta + 1 + pi (1e5 grid steps to a unit), out along the outer one and back
// along the inner one.
inline Poly2 spiral(int n) {
  const int arm = std::max(2, n / 2);
  const double turns = std::clamp(n / 200, 1, 20), end = 2 * std::numbers::pi * turns;
  Poly2 p;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < arm; ++i) {
      const double t = end * (side == 0 ? i : arm - 1 - i) / (arm - 1);
      const double r = t + 1 + (side == 0 ? std::numbers::pi : 0.0);
      p.push_back(glm::round(1e5 * glm::dvec2(r * std::cos(t), r * std::sin(t))));
    }
  }
  return p;
}

}  // namespace vsd::test
