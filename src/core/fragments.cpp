#include "core/fragments.hpp"

#include <algorithm>
#include <cmath>

#include "core/polygon.hpp"
#include "core/polygon2d.hpp"

namespace vsd {

void Fragments::add(int32_t face_id, const Plane& face_plane, std::span<const glm::dvec3> c) {
  points.insert(points.end(), c.begin(), c.end());
  offsets.push_back(static_cast<uint32_t>(points.size()));
  face.push_back(face_id);
  plane.push_back(face_plane);
}

void Fragments::clear() {
  points.clear();
  offsets.assign(1, 0);
  face.clear();
  plane.clear();
}

namespace {

// The polygon projected on the axis plane most facing its normal (dropping that axis).
void project_dominant(std::span<const glm::dvec3> corners, const glm::dvec3& n,
                      std::vector<glm::dvec2>& out) {
  const glm::dvec3 a = glm::abs(n);
  const int drop = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
  out.clear();
  for (const glm::dvec3& c : corners) {
    out.emplace_back(drop == 0 ? c.y : c.x, drop == 2 ? c.y : c.z);
  }
}

}  // namespace

Fragments convex_fragments(const FlatScene& flat, size_t& degenerate) {
  Fragments out;
  degenerate = 0;
  std::vector<glm::dvec3> corners, triangle(3);
  std::vector<glm::dvec2> projected;
  std::vector<glm::uvec3> triangles;
  for (size_t p = 0; p < flat.polygons(); ++p) {
    corners.clear();
    for (uint32_t v : flat.polygon(p)) corners.emplace_back(flat.positions[v]);
    const glm::dvec3 n = newell_normal(corners);
    if (!(glm::dot(n, n) > 0)) {
      ++degenerate;
      continue;
    }
    const Plane plane = supporting_plane(corners);
    project_dominant(corners, n, projected);
    if (is_convex(projected)) {
      out.add(flat.face[p], plane, corners);
      continue;
    }
    triangles.clear();
    triangulate_polygon(std::span<const glm::dvec3>(corners), triangles);
    for (const glm::uvec3& t : triangles) {
      triangle = {corners[t.x], corners[t.y], corners[t.z]};
      const glm::dvec3 tn = newell_normal(triangle);
      if (glm::dot(tn, tn) > 0) out.add(flat.face[p], plane, triangle);
    }
  }
  return out;
}

double coordinate_magnitude(const Fragments& fragments) {
  return coordinate_magnitude(std::span<const glm::dvec3>(fragments.points));
}

glm::dvec3 bounds_centre(const Fragments& fragments) {
  if (fragments.points.empty()) return glm::dvec3(0.0);
  glm::dvec3 lo = fragments.points[0], hi = lo;
  for (const glm::dvec3& p : fragments.points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  return (lo + hi) * 0.5;
}

void translate(Fragments& fragments, const glm::dvec3& offset) {
  for (glm::dvec3& p : fragments.points) p += offset;
  // dot(n, x - offset) + d = 0 is dot(n, x) + (d - dot(n, offset)) = 0.
  for (Plane& plane : fragments.plane) plane.offset -= glm::dot(plane.normal, offset);
}

}  // namespace vsd
