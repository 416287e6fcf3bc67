#include "core/polygon2d.hpp"

#include <algorithm>
#include <cmath>

#include "core/predicates.hpp"

namespace vsd {

void PolygonList2d::push_back(std::span<const glm::dvec2> polygon) {
  points.insert(points.end(), polygon.begin(), polygon.end());
  offsets.push_back(static_cast<uint32_t>(points.size()));
}

void PolygonList2d::clear() {
  points.clear();
  offsets.assign(1, 0);
}

double signed_area(std::span<const glm::dvec2> p) {
  const size_t n = p.size();
  if (n < 3) return 0;
  // Relative to the first corner: far from the origin this keeps the products small.
  double twice = 0;
  for (size_t i = 1; i + 1 < n; ++i) {
    const glm::dvec2 u = p[i] - p[0], v = p[i + 1] - p[0];
    twice += u.x * v.y - u.y * v.x;
  }
  return 0.5 * twice;
}

int convex_orientation(std::span<const glm::dvec2> p) {
  // The exact turn of the fan triangle that is largest in rounded arithmetic: any non-degenerate
  // one would do for an exactly convex polygon, but a polygon convex only up to rounding (a
  // clipped piece) can turn the wrong way by a hair where corners are nearly collinear.
  size_t best = 0;
  double largest = 0;
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const glm::dvec2 u = p[i] - p[0], v = p[i + 1] - p[0];
    if (const double a = std::abs(u.x * v.y - u.y * v.x); a > largest) largest = a, best = i;
  }
  if (best != 0) return orient2d(p[0], p[best], p[best + 1]);
  for (size_t i = 1; i + 1 < p.size(); ++i) {  // all rounded to 0: tiny, or truly no area
    if (const int o = orient2d(p[0], p[i], p[i + 1]); o != 0) return o;
  }
  return 0;
}

namespace {

int sign(double v) { return (v > 0) - (v < 0); }

// The corners with consecutive repeats (and a last corner repeating the first) dropped.
void distinct_corners(std::span<const glm::dvec2> p, std::vector<uint32_t>& ring) {
  ring.clear();
  for (uint32_t i = 0; i < p.size(); ++i) {
    if (ring.empty() || p[ring.back()] != p[i]) ring.push_back(i);
  }
  while (ring.size() > 1 && p[ring.back()] == p[ring.front()]) ring.pop_back();
}

bool is_convex_ring(std::span<const glm::dvec2> p, const std::vector<uint32_t>& ring) {
  const size_t m = ring.size();
  if (m < 3) return true;
  int turn = 0, first_dx = 0, last_dx = 0, dx_changes = 0;
  bool reverses = false;
  for (size_t i = 0; i < m; ++i) {
    const glm::dvec2& a = p[ring[i]];
    const glm::dvec2& b = p[ring[(i + 1) % m]];
    const glm::dvec2& c = p[ring[(i + 2) % m]];
    const int t = orient2d(a, b, c);
    if (t == 0) {
      // Collinear: a turn back when the two steps point opposite ways (exact: compare signs of
      // the coordinate differences, which rounding never changes).
      const int sx1 = sign(b.x - a.x), sx2 = sign(c.x - b.x);
      const int sy1 = sign(b.y - a.y), sy2 = sign(c.y - b.y);
      reverses |= sx1 * sx2 < 0 || sy1 * sy2 < 0;
    } else if (turn == 0) {
      turn = t;
    } else if (t != turn) {
      return false;
    }
    // A convex polygon's edges change x direction twice; one winding twice changes it 4 times.
    if (const int dx = sign(b.x - a.x); dx != 0) {
      if (first_dx == 0) first_dx = dx;
      if (last_dx != 0 && dx != last_dx) ++dx_changes;
      last_dx = dx;
    }
  }
  if (turn == 0) return true;  // no area
  if (last_dx != first_dx) ++dx_changes;
  return !reverses && dx_changes <= 2;
}

bool in_closed_triangle(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b,
                        const glm::dvec2& c, int s) {
  return s * orient2d(a, b, p) >= 0 && s * orient2d(b, c, p) >= 0 && s * orient2d(c, a, p) >= 0;
}

}  // namespace

bool is_convex(std::span<const glm::dvec2> polygon) {
  std::vector<uint32_t> ring;
  distinct_corners(polygon, ring);
  return is_convex_ring(polygon, ring);
}

Containment point_in_polygon(const glm::dvec2& p, std::span<const glm::dvec2> polygon) {
  int winding = 0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec2& a = polygon[i];
    const glm::dvec2& b = polygon[i + 1 == n ? 0 : i + 1];
    if ((a.y <= p.y) != (b.y <= p.y)) {
      // The edge crosses the horizontal through p (half-open at its upper end): count it when p
      // is on its left going up, or on its right going down.
      const int o = orient2d(a, b, p);
      if (o == 0) return Containment::kBoundary;
      if (b.y > a.y) {
        winding += o > 0;
      } else {
        winding -= o < 0;
      }
    } else if ((a.y == p.y || b.y == p.y) && p.x >= std::min(a.x, b.x) &&
               p.x <= std::max(a.x, b.x) && orient2d(a, b, p) == 0) {
      return Containment::kBoundary;  // on a horizontal edge, or a corner at p's height
    }
  }
  return winding != 0 ? Containment::kInside : Containment::kOutside;
}

void triangulate_polygon(std::span<const glm::dvec2> polygon, std::vector<glm::uvec3>& out) {
  std::vector<uint32_t> ring;
  distinct_corners(polygon, ring);
  auto fan = [&] {
    for (size_t k = 1; k + 1 < ring.size(); ++k) out.emplace_back(ring[0], ring[k], ring[k + 1]);
  };
  if (ring.size() < 3) return;
  if (is_convex_ring(polygon, ring)) {
    fan();
    return;
  }
  // The winding is the turn at the lowest-leftmost corner, a corner of the convex hull.
  const size_t m = ring.size();
  size_t lo = 0;
  for (size_t i = 1; i < m; ++i) {
    const glm::dvec2 &q = polygon[ring[i]], &r = polygon[ring[lo]];
    if (q.y < r.y || (q.y == r.y && q.x < r.x)) lo = i;
  }
  const int s =
      orient2d(polygon[ring[(lo + m - 1) % m]], polygon[ring[lo]], polygon[ring[(lo + 1) % m]]);
  // Ear clipping (Meisters' two ears): cut a strictly convex corner whose closed triangle holds
  // no other corner, so the diagonal it leaves touches the boundary nowhere else.
  size_t i = 0, tries = 0;
  while (ring.size() > 3) {
    const size_t k = ring.size();
    if (tries == k) {  // not simple, or what is left has no area: a fan still uses every corner
      fan();
      return;
    }
    i %= k;
    const uint32_t ia = ring[(i + k - 1) % k], ib = ring[i], ic = ring[(i + 1) % k];
    const glm::dvec2 &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
    bool ear = s * orient2d(a, b, c) > 0;
    for (size_t j = 0; j < k && ear; ++j) {
      const uint32_t r = ring[j];
      ear = r == ia || r == ib || r == ic || !in_closed_triangle(polygon[r], a, b, c, s);
    }
    if (!ear) {
      ++i;
      ++tries;
      continue;
    }
    out.emplace_back(ia, ib, ic);
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));  // i is now the next corner
    tries = 0;
  }
  out.emplace_back(ring[0], ring[1], ring[2]);
}

Rect bounds_of(std::span<const glm::dvec2> p) {
  Rect r{p[0], p[0]};
  for (const glm::dvec2& q : p) {
    r.min = glm::min(r.min, q);
    r.max = glm::max(r.max, q);
  }
  return r;
}

}  // namespace vsd
