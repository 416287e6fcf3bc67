// The z-buffer's inner loop, shared by every algorithm that depth-tests triangles into a buffer:
// the z-buffer itself, and the BSP's dynamic objects drawn into the depth its environment left
// (the Quake engine's split). Depth is the rasteriser's depth key, stepped incrementally along
// each span (z_{x+1} = z_x + dz/dx) and stored as the DepthTraits format encodes it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "raster/depth_format.hpp"
#include "raster/rasterizer.hpp"

namespace vsd {

struct DepthTestCounts {
  uint64_t tested = 0;   // fragments depth-tested
  uint64_t written = 0;  // fragments that won their test
};

// Depth-tests every triangle of tile `t` of `raster`, in drawing order, against `depth` (the
// whole picture's, `width` pixels a row, already holding the tile's starting values): where a
// fragment is closer it stores its depth and its primitive index in `winner`. With `tested`, it
// also counts the fragments tested per pixel (depth complexity).
template <class Traits>
void depth_test_tile(const Rasterizer& raster, int t, const TileRect& r, int width,
                     typename Traits::Stored* depth, int32_t* winner, uint32_t* tested,
                     DepthTestCounts& counts) {
  raster.for_each_triangle(t, [&](const RasterTriangle& tri) {
    Rasterizer::for_each_span(tri, r, [&](int y, int x0, int x1) {
      const size_t row = size_t(y) * size_t(width);
      typename Traits::Stored* d = depth + row;
      int32_t* win = winner + row;
      if (tested) {
        for (int x = x0; x <= x1; ++x) ++tested[row + size_t(x)];
      }
      double z = tri.z_at(x0, y);
      for (int x = x0; x <= x1; ++x, z += tri.z.a) {
        const typename Traits::Stored v = Traits::encode(z);
        if (Traits::closer(v, d[x])) {
          d[x] = v;
          win[x] = int32_t(tri.prim);
          ++counts.written;
        }
      }
      counts.tested += uint64_t(x1 - x0 + 1);
    });
  });
}

}  // namespace vsd
