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
    TriangulateScratch scratch;
    for (size_t p = begin, end = std::min(polygons, begin + kBlock); p < end; ++p) {
      size_t out = flat.offsets[p] - 2 * p;
      triangulate_indexed(flat.positions, flat.polygon(p), scratch,
                          [&](uint32_t a, uint32_t b, uint32_t c) {
                            ts.triangles[out] = {a, b, c};
                            ts.tri_face[out++] = flat.face[p];
                          });
    }
  });
  return ts;
}

}  // namespace vsd
