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
  // Not &data()->x: with no triangles data() is null, and a member access through it undefined.
  input.corners = {reinterpret_cast<const uint32_t*>(triangles.triangles.data()),
                   3 * triangles.triangles.size()};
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

void RasterScene::set_stats(Stats& s, size_t culled, const SetupCounts& setup) const {
  s.set("triangles", double(triangles.triangles.size()));
  s.set("faces_degenerate", double(faces.degenerate));
  s.set("faces_culled", double(culled));
  s.set("triangles_clipped", double(setup.clipped));
  s.set("triangles_rejected", double(setup.rejected));
  s.set("triangles_rasterized", double(setup.rasterized));
  s.set("triangles_degenerate", double(setup.degenerate));
}

}  // namespace vsd
