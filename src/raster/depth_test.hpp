// The z-buffer's inner loop, shared by every algorithm that depth-tests triangles into a buffer:
// the z-buffer itself, the A-buffer's pixel centres, and the BSP's dynamic objects drawn into the
// depth its environment left (the Quake engine's split). Depth is the rasteriser's depth key, the
// triangle's plane evaluated at each pixel, stored as the DepthTraits format encodes it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "raster/depth_format.hpp"
#include "raster/rasterizer.hpp"
#include "raster/resolve_simd.hpp"
#include "vsd/frame.hpp"

namespace vsd {

struct DepthTestCounts {
  uint64_t tested = 0;   // fragments depth-tested
  uint64_t written = 0;  // fragments that won their test
};

// The buffers a tile is depth-tested into: a tile's own (origin its corner, stride its width) or
// the whole picture's (origin 0, 0, stride its width). Pixel (x, y) is element
// (y - y0) * stride + (x - x0) of each; `size` is how many each holds.
template <class Stored>
struct DepthBuffers {
  Stored* depth;     // holding the starting values
  int32_t* winner;   // the primitive index of each closer fragment is stored here
  uint32_t* tested;  // with it, the fragments tested per pixel are counted (null: not)
  int x0, y0, stride;
  size_t size;
  size_t at(int x, int y) const { return size_t(y - y0) * size_t(stride) + size_t(x - x0); }
};

// A tile's own depth-test buffers, which stay in the cache while it is tested and are kept from
// tile to tile (one set per thread), so a sequence of frames allocates nothing.
template <class Stored>
struct TileDepthBuffers {
  std::vector<Stored> depth;
  std::vector<int32_t> winner;
  std::vector<uint32_t> tested;

  // Clears them for tile r: depth to `clear`, no winner (without `winners`, DepthBuffers::winner
  // is null: a depth-only test) and, with `count`, no fragment counted (without,
  // DepthBuffers::tested is null).
  DepthBuffers<Stored> reset(const TileRect& r, Stored clear, bool count, bool winners = true) {
    const int w = r.x1 - r.x0;
    const size_t n = size_t(w) * size_t(r.y1 - r.y0);
    depth.assign(n, clear);
    if (winners) winner.assign(n, -1);
    tested.assign(count ? n : 0, 0u);
    return {depth.data(),
            winners ? winner.data() : nullptr,
            count ? tested.data() : nullptr,
            r.x0,
            r.y0,
            w,
            n};
  }
};

// Depth-tests every triangle of tile `t` of `raster`, in drawing order: where a fragment is
// closer than the buffer's value it stores its depth and its primitive index.
template <class Traits>
void depth_test_tile(const Rasterizer& raster, int t, const TileRect& r,
                     const DepthBuffers<typename Traits::Stored>& b, DepthTestCounts& counts) {
  raster.for_each_triangle(t, [&](const RasterTriangle& tri) {
    Rasterizer::for_each_span(tri, r, [&](int y, int x0, int x1) {
      const size_t row = b.at(x0, y);
      typename Traits::Stored* d = b.depth + row;
      int32_t* win = b.winner + row;
      if (b.tested) {
        for (int x = 0; x <= x1 - x0; ++x) ++b.tested[row + size_t(x)];
      }
      // Each pixel's depth straight from the plane (not stepped from the span's first), so that
      // SIMD lanes (raster/depth_test_simd) compute the same values.
      for (int x = x0; x <= x1; ++x) {
        const typename Traits::Stored v = Traits::encode(tri.z_at(x, y));
        if (Traits::closer(v, d[x - x0])) {
          d[x - x0] = v;
          win[x - x0] = int32_t(tri.prim);
          ++counts.written;
        }
      }
      counts.tested += uint64_t(x1 - x0 + 1);
    });
  });
}

// A depth-only frame's resolve of tile r from its depth buffer: frame.depth is the view-axis depth
// each stored value stands for (Viewport::depth_of_key: the plane of the triangle as snapped to
// 1/256 pixel, rounded to the format's step, where the full resolve meets the winner's own plane),
// +inf where the buffer is still clear, and frame.face is -1 everywhere (no winners were kept).
// Returns the pixels covered.
template <class Traits>
size_t resolve_depth_only(const Viewport& vp, const TileRect& r,
                          const DepthBuffers<typename Traits::Stored>& b, Frame& frame) {
  size_t covered = 0;
  for (int y = r.y0; y < r.y1; ++y) {
    const typename Traits::Stored* d = b.depth + b.at(r.x0, y);
    float* out = frame.depth.data() + frame.pixel(r.x0, y);
    std::fill_n(frame.face.data() + frame.pixel(r.x0, y), r.x1 - r.x0, -1);
    if constexpr (std::is_same_v<typename Traits::Stored, float>) {
      covered += depth_of_keys_simd(vp, d, Traits::kClear, size_t(r.x1 - r.x0), out);
    } else {
      for (int x = 0; x < r.x1 - r.x0; ++x) {
        const bool hit = d[x] != Traits::kClear;
        covered += hit;
        out[x] = hit ? float(vp.depth_of_key(Traits::decode(d[x])))
                     : std::numeric_limits<float>::infinity();
      }
    }
  }
  return covered;
}

}  // namespace vsd
