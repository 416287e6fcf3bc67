// MaskedDepth::draw_tile (raster/masked_depth.hpp) in SIMD, compiled for every target Highway
// knows and dispatched at run time. A small triangle (every edge shorter than kSmallExtent
// pixels in x and y) gets its rows' coverage from its three edge functions evaluated at the pixel
// centres a vector at a time, 32-bit lanes, E >= 0 inside with the top-left bias folded in (the
// pixels the span walker gives, with no edge walk), and each cell's mask is cut from its rows'
// bits, as Masked Occlusion Culling builds a tile's masks a row at a time. A larger triangle
// takes the span walker's rows.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/masked_depth_simd.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target

#include <hwy/highway.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "core/float_step.hpp"
#include "raster/depth_test_simd.hpp"
#include "raster/masked_depth.hpp"
#include "raster/scan.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// At most 16 lanes: a tile's row of 64 pixels is 64 / kLanes vectors.
using DI = hn::CappedTag<int32_t, 16>;
constexpr int kLanes = int(hn::MaxLanes(DI()));

// The plane's smallest key over the pixels [px0, px1] x [py0, py1]: at the corner its slopes
// point away from (it is linear), evaluated as z_at evaluates it.
HWY_INLINE double farthest_key(const RasterTriangle& t, int px0, int py0, int px1, int py1) {
  return t.z_at(t.z.a > 0 ? px0 : px1, t.z.b > 0 ? py0 : py1);
}

// Merges the triangle's coverage `mask` of cell (cx, cy) at the plane's smallest key over the
// cell's pixels within the triangle's bounds, rounded down, but no smaller than its farthest
// corner's (where the plane runs on past the triangle, as beside a steep one's edge, MOC's
// clamp): no covered pixel's is smaller.
HWY_INLINE bool merge_cell(MaskedDepth& md, const RasterTriangle& t, int cx, int cy,
                           uint32_t mask) {
  constexpr int w = MaskedDepth::kCellWidth, h = MaskedDepth::kCellHeight;
  const int px0 = std::max(cx * w, t.xmin), px1 = std::min(cx * w + w - 1, t.xmax);
  const int py0 = std::max(cy * h, t.ymin), py1 = std::min(cy * h + h - 1, t.ymax);
  const float key = std::max(float_down(farthest_key(t, px0, py0, px1, py1)), t.z_min);
  const uint32_t full = md.full_mask(cx, cy);
  return md.merge(md.cell(cx, cy), mask & full, key, full);
}

// A small triangle: each of its rows' coverage (within the tile) as bits from its edge functions,
// kLanes pixels a vector, then each cell's mask cut from the bits of its four rows. The tile is
// 64 pixels wide and its cells 8-aligned, so a row's bits from the first cell's left edge fit 64.
HWY_INLINE void draw_small(MaskedDepth& md, const RasterTriangle& t, const TileRect& r,
                           MaskedDepth::Counts& counts, bool& used) {
  constexpr int kW = MaskedDepth::kCellWidth, kH = MaskedDepth::kCellHeight;
  const DI di;
  const int x0 = std::max<int>(t.xmin, r.x0), x1 = std::min<int>(t.xmax, r.x1 - 1);
  const int y0 = std::max<int>(t.ymin, r.y0), y1 = std::min<int>(t.ymax, r.y1 - 1);
  if (x0 > x1 || y0 > y1) return;
  const int width = x1 - x0 + 1, vectors = (width + kLanes - 1) / kLanes;
  const int shift = x0 & (kW - 1);  // x0's column in its cell
  // E_i at the centre of pixel (x0 + v kLanes + lane, y0) per vector v, stepped down the rows in
  // 32 bits (the same bits as truncating E: within 64 pixels of the triangle, |E| < 2^30).
  constexpr int kMaxVectors = 64 / kLanes;
  hn::Vec<DI> e[3][kMaxVectors];
  int32_t down[3];
  for (int i = 0; i < 3; ++i) {
    const int32_t across = int32_t(t.ea[i] * kSubpixel);
    down[i] = int32_t(t.eb[i] * kSubpixel);
    const auto lane = hn::Mul(hn::Set(di, across), hn::Iota(di, 0));
    for (int v = 0; v < vectors; ++v) {
      e[i][v] = hn::Add(hn::Set(di, int32_t(t.edge_at(i, x0 + v * kLanes, y0))), lane);
    }
  }
  const auto minus_one = hn::Set(di, -1);  // E >= 0 as E > -1
  uint64_t rows[64];                       // row y's bits, from the first cell's left edge
  for (int y = y0; y <= y1; ++y) {
    uint64_t bits = 0;
    for (int v = 0; v < vectors; ++v) {
      const auto inside =
          hn::And(hn::FirstN(di, size_t(width - v * kLanes)),
                  hn::And(hn::Gt(e[0][v], minus_one),
                          hn::And(hn::Gt(e[1][v], minus_one), hn::Gt(e[2][v], minus_one))));
      // Straight into an integer (a byte array copied into one stalled the store forwarding).
      uint32_t lanes = 0;
      hn::StoreMaskBits(di, inside, reinterpret_cast<uint8_t*>(&lanes));
      if constexpr (kLanes < 32) lanes &= (1u << kLanes) - 1;
      bits |= uint64_t(lanes) << (v * kLanes);
      for (int i = 0; i < 3; ++i) e[i][v] = hn::Add(e[i][v], hn::Set(di, down[i]));
    }
    rows[y - y0] = bits << shift;
  }
  const int cx0 = x0 >> MaskedDepth::kCellWidthLog, cx1 = x1 >> MaskedDepth::kCellWidthLog;
  for (int cy = y0 >> MaskedDepth::kCellHeightLog; cy <= y1 >> MaskedDepth::kCellHeightLog; ++cy) {
    const int ya = std::max(y0, cy * kH), yb = std::min(y1, cy * kH + kH - 1);
    for (int cx = cx0; cx <= cx1; ++cx) {
      const int at = kW * (cx - cx0);
      uint32_t mask = 0;
      for (int y = ya; y <= yb; ++y)
        mask |= uint32_t((rows[y - y0] >> at) & 0xFF) << (kW * (y & (kH - 1)));
      if (mask == 0) continue;
      ++counts.updates;
      used |= merge_cell(md, t, cx, cy, mask);
    }
  }
}

// A larger triangle: the span walker's rows, gathered into the tile's cells.
HWY_INLINE void draw_spans(MaskedDepth& md, const RasterTriangle& t, const TileRect& r,
                           MaskedDepth::Counts& counts, bool& used) {
  constexpr int kMaxTileCells = 128;  // a 64 x 64 tile's
  const int cx0 = r.x0 >> MaskedDepth::kCellWidthLog, cy0 = r.y0 >> MaskedDepth::kCellHeightLog;
  const int across = ((r.x1 - 1) >> MaskedDepth::kCellWidthLog) + 1 - cx0;
  uint32_t mask[kMaxTileCells] = {};
  uint16_t touched[kMaxTileCells];
  int n = 0;
  Rasterizer::for_each_span(t, r, [&](int y, int x0, int x1) {
    const int row = (y >> MaskedDepth::kCellHeightLog) - cy0;
    const int shift = MaskedDepth::kCellWidth * (y & (MaskedDepth::kCellHeight - 1));
    for (int cx = x0 >> MaskedDepth::kCellWidthLog; cx <= x1 >> MaskedDepth::kCellWidthLog; ++cx) {
      const int lo = std::max(x0 - cx * MaskedDepth::kCellWidth, 0);
      const int hi = std::min(x1 - cx * MaskedDepth::kCellWidth, MaskedDepth::kCellWidth - 1);
      const uint32_t bits = ((0xFFu >> (MaskedDepth::kCellWidth - 1 - hi)) & (0xFFu << lo))
                            << shift;
      const int i = row * across + (cx - cx0);
      if (mask[i] == 0) touched[n++] = uint16_t(i);
      mask[i] |= bits;
    }
  });
  counts.updates += uint64_t(n);
  for (int k = 0; k < n; ++k) {
    const int i = touched[k];
    used |= merge_cell(md, t, cx0 + i % across, cy0 + i / across, mask[i]);
  }
}

void MaskedDrawTile(MaskedDepth& md, const Rasterizer& raster, int tile, const TileRect& r,
                    MaskedDepth::Counts& counts) {
  const auto draw = [&](const RasterTriangle& t) {
    bool small = true;
    for (int i = 0; i < 3; ++i) {
      small &= std::abs(t.ea[i]) <= kSmallExtent * kSubpixel &&
               std::abs(t.eb[i]) <= kSmallExtent * kSubpixel;
    }
    bool used = false;
    if (small) {
      draw_small(md, t, r, counts, used);
    } else {
      draw_spans(md, t, r, counts, used);
    }
    counts.skipped += !used;
  };
  // Rasterizer::for_each_triangle by hand, so that `draw` is inlined (TileRun).
  for (size_t c = 0; c < raster.chunks(); ++c) {
    const Rasterizer::TileRun run = raster.tile_run(c, tile);
    for (uint32_t i = run.begin; i < run.end; ++i) draw(run.at(i));
  }
}

}  // namespace vsd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsd {

HWY_EXPORT(MaskedDrawTile);

void MaskedDepth::draw_tile(const Rasterizer& raster, int t, const TileRect& r, Counts& counts) {
  HWY_DYNAMIC_DISPATCH(MaskedDrawTile)(*this, raster, t, r, counts);
}

}  // namespace vsd
#endif
