#include "core/polygon.hpp"

#include <cmath>

#include "core/polygon2d.hpp"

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

}  // namespace

void triangulate_polygon(std::span<const glm::dvec3> corners, std::vector<glm::uvec3>& out) {
  const uint32_t n = static_cast<uint32_t>(corners.size());
  if (n < 3) return;
  if (n == 3) {
    out.emplace_back(0, 1, 2);
    return;
  }
  // Project onto the plane most facing the normal, keeping the winding counter-clockwise in 2-D.
  // The projection copies coordinates, so the exact 2-D predicates decide on the corners as given.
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
    for (uint32_t i = 1; i + 1 < n; ++i) out.emplace_back(0, i, i + 1);
    return;
  }
  // Not convex, so at least three distinct corners: the exact 2-D triangulation (O(n log n)). It
  // skips corners repeating a neighbour in the projection; each gets a triangle of no area there
  // with its neighbours, so every polygon has n - 2 triangles (core/triangle_scene relies on it).
  const size_t first = out.size();
  triangulate_polygon(std::span<const glm::dvec2>(p), out);
  std::vector<bool> used(n, false);
  for (size_t t = first; t < out.size(); ++t)
    used[out[t].x] = used[out[t].y] = used[out[t].z] = true;
  for (uint32_t i = 0; i < n; ++i) {
    if (!used[i]) out.emplace_back(i == 0 ? n - 1 : i - 1, i, i + 1 == n ? 0 : i + 1);
  }
}

}  // namespace vsd
