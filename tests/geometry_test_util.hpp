// Random polygons and exact reference checks shared by the 2-D geometry tests.
#pragma once

#include <algorithm>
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

// Whether closed segments ab and cd meet (exact).
inline bool segments_meet(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c,
                          const glm::dvec2& d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  const int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  auto within = [](const glm::dvec2& p, const glm::dvec2& q, const glm::dvec2& r) {
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) ||
         (o3 == 0 && within(c, d, a)) || (o4 == 0 && within(c, d, b));
}

}  // namespace vsd::test
