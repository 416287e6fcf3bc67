// The rasteriser's triangle set-up (raster/triangle_setup's setup_projected_triangle) in SIMD,
// dispatched at run time (Highway): each lane a triangle whose corners are all inside the view
// volume, projected already. Bounds, area, winding, the three exact edge functions with the
// top-left bias and the plane of the depth key are computed as the scalar set-up computes them
// (the integer products in 64 bits from 32-bit factors, the doubles in its order), so the records
// are the same bit for bit on every target.
#pragma once

#include <cstddef>
#include <cstdint>

#include "raster/triangle_setup.hpp"

namespace vsd {

// Triangles waiting for the SIMD set-up: corner indices into the projected vertices and the
// primitive each belongs to, in drawing order. A multiple of every target's lanes, read a whole
// vector at a time (lanes past n are masked).
struct SetupBatch {
  static constexpr size_t kSize = 16;
  uint32_t a[kSize] = {}, b[kSize] = {}, c[kSize] = {}, prim[kSize] = {};
  size_t n = 0;

  bool full() const { return n == kSize; }
  void add(uint32_t ia, uint32_t ib, uint32_t ic, uint32_t p) {
    a[n] = ia, b[n] = ib, c[n] = ic, prim[n] = p;
    ++n;
  }
};

// setup_projected_triangle of triangle i = (screen[a[i]], screen[b[i]], screen[c[i]]) of
// primitive prim[i], for every i < batch.n in order: appends the records of those that cover a
// pixel centre to `out` and counts them all. The batch is left empty.
void setup_projected_triangles_simd(const Viewport& vp, const ScreenVertex* screen,
                                    SetupBatch& batch, RasterTriangles& out, SetupCounts& counts);

}  // namespace vsd
