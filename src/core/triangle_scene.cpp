#include "core/triangle_scene.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/polygon.hpp"

namespace vsd {

TriangleScene triangulate(const Scene& scene) { return triangulate(flatten(scene)); }

TriangleScene triangulate(FlatScene flat_scene) {
  TriangleScene ts;
  ts.flat = std::move(flat_scene);
  const FlatScene& flat = ts.flat;
  const size_t polygons = flat.polygons();
  // n - 2 triangles per polygon of n corners: polygon p's first is offsets[p] - 2p.
  const size_t triangles = flat.corners.size() - 2 * polygons;
  ts.triangles.resize(triangles);
  ts.tri_face.resize(triangles);
  constexpr size_t kBlock = 8192;
  tbb::parallel_for(size_t{0}, polygons, kBlock, [&](size_t begin) {
    std::vector<glm::dvec3> corners;
    std::vector<glm::uvec3> local;
    for (size_t p = begin, end = std::min(polygons, begin + kBlock); p < end; ++p) {
      const std::span<const uint32_t> c = flat.polygon(p);
      size_t out = flat.offsets[p] - 2 * p;
      if (c.size() == 3) {
        ts.triangles[out] = {c[0], c[1], c[2]};
        ts.tri_face[out] = flat.face[p];
        continue;
      }
      corners.clear();
      for (uint32_t v : c) corners.emplace_back(flat.positions[v]);
      local.clear();
      triangulate_polygon(corners, local);
      for (const glm::uvec3& t : local) {
        ts.triangles[out] = {c[t.x], c[t.y], c[t.z]};
        ts.tri_face[out++] = flat.face[p];
      }
    }
  });
  return ts;
}

}  // namespace vsd
