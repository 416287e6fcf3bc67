#include "core/clip.hpp"

namespace vsd {

void clip_polygon(ClipPolygon& poly, const glm::dvec4& plane) {
  ClipPolygon out;
  for (int i = 0; i < poly.n; ++i) {
    const glm::dvec4& a = poly.v[i];
    const glm::dvec4& b = poly.v[(i + 1) % poly.n];
    const double da = glm::dot(plane, a), db = glm::dot(plane, b);
    if (da >= 0) out.v[out.n++] = a;
    if ((da >= 0) != (db >= 0)) {
      // Interpolate from the inside corner so the result does not depend on the edge's direction.
      const bool a_in = da >= 0;
      const glm::dvec4& in = a_in ? a : b;
      const glm::dvec4& outside = a_in ? b : a;
      const double din = a_in ? da : db, dout = a_in ? db : da;
      const double t = din / (din - dout);
      out.v[out.n++] = in + (outside - in) * t;
    }
  }
  poly = out;
}

std::array<glm::dvec4, 6> view_volume_planes(double gx, double gy) {
  return {{
      {0, 0, 1, 1},    // near: z >= -w
      {0, 0, -1, 1},   // far: z <= w
      {1, 0, 0, gx},   // left
      {-1, 0, 0, gx},  // right
      {0, 1, 0, gy},   // bottom
      {0, -1, 0, gy},  // top
  }};
}

unsigned outcode(const glm::dvec4& v, std::span<const glm::dvec4> planes) {
  unsigned code = 0;
  for (size_t i = 0; i < planes.size(); ++i) {
    if (glm::dot(planes[i], v) < 0) code |= 1u << i;
  }
  return code;
}

}  // namespace vsd
