#include "core/polygon.hpp"

#include <cmath>

namespace vsd {

glm::dvec3 newell_normal(std::span<const glm::dvec3> c) {
  glm::dvec3 n(0.0);
  for (size_t i = 0, n_c = c.size(); i < n_c; ++i) {
    const glm::dvec3& a = c[i];
    const glm::dvec3& b = c[(i + 1) % n_c];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  return n;
}

namespace {

double cross2(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool inside_triangle(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b,
                     const glm::dvec2& c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

}  // namespace

void triangulate_polygon(std::span<const glm::dvec3> corners, std::vector<glm::uvec3>& out) {
  const uint32_t n = static_cast<uint32_t>(corners.size());
  if (n < 3) return;
  auto fan = [&] {
    for (uint32_t i = 1; i + 1 < n; ++i) out.emplace_back(0, i, i + 1);
  };
  if (n == 3) {
    out.emplace_back(0, 1, 2);
    return;
  }
  // Project onto the plane most facing the normal, keeping the winding counter-clockwise in 2-D.
  const glm::dvec3 normal = newell_normal(corners);
  const glm::dvec3 a = glm::abs(normal);
  const int drop = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  const double sign = normal[drop] >= 0 ? 1.0 : -1.0;
  std::vector<glm::dvec2> p(n);
  for (uint32_t i = 0; i < n; ++i) p[i] = {corners[i][u], corners[i][v] * sign};

  bool convex = true;
  for (uint32_t i = 0; i < n && convex; ++i) {
    convex = cross2(p[i], p[(i + 1) % n], p[(i + 2) % n]) >= 0;
  }
  if (convex) {
    fan();
    return;
  }
  // Ear clipping: repeatedly cut off a convex corner whose triangle holds no other corner.
  std::vector<uint32_t> ring(n);
  for (uint32_t i = 0; i < n; ++i) ring[i] = i;
  const size_t first = out.size();
  while (ring.size() > 3) {
    bool cut = false;
    for (size_t i = 0, m = ring.size(); i < m; ++i) {
      const uint32_t ia = ring[(i + m - 1) % m], ib = ring[i], ic = ring[(i + 1) % m];
      if (cross2(p[ia], p[ib], p[ic]) <= 0) continue;
      bool empty = true;
      for (uint32_t j : ring) {
        if (j != ia && j != ib && j != ic && inside_triangle(p[j], p[ia], p[ib], p[ic])) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.emplace_back(ia, ib, ic);
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      cut = true;
      break;
    }
    if (!cut) {  // not a simple polygon (or collinear corners): a fan at least covers it
      out.resize(first);
      fan();
      return;
    }
  }
  out.emplace_back(ring[0], ring[1], ring[2]);
}

}  // namespace vsd
