#include "raster/triangle_input.hpp"

#include <tbb/parallel_for.h>

#include "core/backface.hpp"

namespace vsd {

void RasterScene::build(const Scene& scene, FlatScene flat) {
  triangles = triangulate(std::move(flat));
  faces = face_table(scene, triangles.flat);
  planes.resize(triangles.triangles.size());
  tbb::parallel_for(size_t{0}, planes.size(), [&](size_t t) {
    const glm::uvec3& tri = triangles.triangles[t];
    const glm::dvec3 a(triangles.flat.positions[tri.x]), b(triangles.flat.positions[tri.y]),
        c(triangles.flat.positions[tri.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    planes[t] = {n, glm::dot(n, a)};
  });
  static_assert(sizeof(glm::uvec3) == 3 * sizeof(uint32_t));
  input = {};
  input.positions = triangles.flat.positions;
  input.corners = {&triangles.triangles.data()->x, 3 * triangles.triangles.size()};
  input.face = triangles.tri_face;
}

RasterInput RasterScene::culled_input(const Camera& camera, CullMode mode,
                                      std::vector<uint8_t>& drawn, size_t& culled) const {
  RasterInput in = input;
  culled = 0;
  drawn.clear();
  if (mode != CullMode::kNone) {
    drawn = cull_faces(faces, camera, mode, culled);
    in.drawn = drawn;
  }
  return in;
}

}  // namespace vsd
