// The z-buffer's inner loop (raster/depth_test.hpp's depth_test_tile) in SIMD for the float depth
// formats (float32 window z and reversed-Z), dispatched at run time to the best target the CPU has
// (Highway): small triangles are tested lane by lane over their bounding box by 32-bit edge
// functions, larger ones fill the exact span walker's runs a chunk of lanes at a time. The frame
// is depth_test_tile's, bit for bit, on every target.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "raster/depth_test.hpp"
#include "raster/rasterizer.hpp"

namespace vsd {

// Triangles whose edges are all shorter than this many pixels in x and in y are "small": their
// edge functions relative to a pixel inside their bounds stay below 2^30, in 32-bit lanes.
inline constexpr int64_t kSmallExtent = 64;
// Whether triangle t is small (the 32-bit path of the z-buffer's and the masked depth's SIMD tests).
inline bool is_small(const RasterTriangle& t) {
  bool small = true;  // no early exit: the edges are three, and which fails is a coin toss
  for (int i = 0; i < 3; ++i) {
    small &= std::abs(t.ea[i]) <= kSmallExtent * kSubpixel &&
             std::abs(t.eb[i]) <= kSmallExtent * kSubpixel;
  }
  return small;
}

// depth_test_tile<DepthTraits<kReversedFloat32>> (reversed) or <kFloat32> (not) of tile `t`.
// With `winners` (reset for the tile's triangles) the winner buffer holds each primitive's slot
// in that table instead of the primitive itself (see WinnerTable).
void depth_test_tile_simd(bool reversed, const Rasterizer& raster, int t, const TileRect& r,
                          const DepthBuffers<float>& b, DepthTestCounts& counts,
                          WinnerTable* winners = nullptr);

// The same without winners (b.winner is not touched): the depth buffer alone, as a depth-only
// frame, a depth pre-pass or occluders want it.
void depth_only_test_tile_simd(bool reversed, const Rasterizer& raster, int t, const TileRect& r,
                               const DepthBuffers<float>& b, DepthTestCounts& counts);

// Reversed-Z with the primitive index in the winner buffer where a fragment is nearer, or as
// near with a lower index: the frame depth_test_tile_simd gives drawing in index order, whatever
// order raster's triangles were drawn in (the hierarchical z-buffer's front-to-back batches,
// each drawn into the same whole-picture buffers).
void depth_test_lowest_id_tile_simd(const Rasterizer& raster, int t, const TileRect& r,
                                    const DepthBuffers<float>& b, DepthTestCounts& counts);

// depth_test_tile_simd of tile r = raster.tile(t) with winners by slot in `winners` (reset here),
// then its resolve into `frame` from the table (Rasterizer::gather_winners, then resolve): what
// the z-buffer and the A-buffer's pixel centres do per tile. `view` and `planes` are those of
// raster's last setup(). Returns the pixels covered.
size_t depth_test_and_resolve_simd(bool reversed, const Rasterizer& raster, int t,
                                   const TileRect& r, const DepthBuffers<float>& b,
                                   DepthTestCounts& counts, WinnerTable& winners, const View& view,
                                   std::span<const WorldPlane> planes, Frame& frame);

}  // namespace vsd
