#include "raster/triangle_input.hpp"

#include <tbb/parallel_for.h>

namespace vsd {

RasterInput triangle_input(const TriangleScene& scene) {
  static_assert(sizeof(glm::uvec3) == 3 * sizeof(uint32_t));
  RasterInput input;
  input.positions = scene.flat.positions;
  input.corners = {&scene.triangles.data()->x, 3 * scene.triangles.size()};
  input.face = scene.tri_face;
  return input;
}

std::vector<WorldPlane> triangle_planes(const TriangleScene& scene) {
  std::vector<WorldPlane> planes(scene.triangles.size());
  tbb::parallel_for(size_t{0}, planes.size(), [&](size_t t) {
    const glm::uvec3& tri = scene.triangles[t];
    const glm::dvec3 a(scene.flat.positions[tri.x]), b(scene.flat.positions[tri.y]),
        c(scene.flat.positions[tri.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    planes[t] = {n, glm::dot(n, a)};
  });
  return planes;
}

}  // namespace vsd
