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
#include <cmath>
#include <cstdlib>

#include "raster/depth_test_simd.hpp"
#include "raster/masked_depth.hpp"
#include "raster/scan.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// At most 16 lanes: a tile's row of 64 pixels is 64 / kLanes vectors.
using DI = hn::CappedTag<int32_t, 16>;
constexpr int kLanes = int(hn::MaxLanes(DI()));

// Lanes for a row of cells, a lane per cell, four at most: a tile's row of eight is two vectors,
// each read from memory as it was written (a wider load over two narrower stores stalls the
// store forwarding, a sixth of the drawing's time).
using DF = hn::CappedTag<float, 4>;
using DU = hn::Rebind<uint32_t, DF>;
using DL = hn::Rebind<int32_t, DF>;

// Merges the triangle's coverage of a row of cells, the tile's eight from cell (cx0, cy) on:
// mask[k] of cell cx0 + k (its pixels within the triangle's bounds). Each cell's triangle key is
// the plane's smallest over those pixels (at the corner its slopes point away from: it is
// linear), rounded down and no smaller than the triangle's farthest corner's (MOC's clamp, where
// the plane runs on past a steep triangle's edge): no covered pixel's is smaller. Then, without
// branches (which case a cell is in follows no pattern), a lane per cell:
//  - a key no nearer than the reference changes nothing;
//  - a triangle alone over the whole cell makes its key the reference (the paper merges it into
//    the working layer, taking that layer's farther depth; this keeps the nearer bound), and the
//    working layer stays only if it is nearer still;
//  - else the paper's heuristic: a key much nearer than the working layer (by more than that
//    layer is nearer than the reference) starts a new working layer; the triangle is merged into
//    it (its farthest key, its pixels), and a working layer that fills the cell becomes the
//    reference.
// Only the vectors holding cells [first, last] (of the eight) are looked at.
HWY_INLINE void merge_row(MaskedDepth& md, const RasterTriangle& t, int cx0, int cy, int first,
                          int last, const uint32_t (&mask)[MaskedDepth::kTileCells],
                          const uint32_t (&full)[MaskedDepth::kTileCells],
                          MaskedDepth::Counts& counts, bool& used) {
  constexpr int kW = MaskedDepth::kCellWidth, kH = MaskedDepth::kCellHeight;
  const DF df;
  const DU du;
  const DL dl;
  const int n = int(hn::Lanes(df));
  const int py0 = std::max(cy * kH, t.ymin), py1 = std::min(cy * kH + kH - 1, t.ymax);
  const double row_z = t.z.b * double((t.z.b > 0 ? py0 : py1) - t.ymin);
  const auto empty = hn::Set(df, MaskedDepth::kEmpty);
  const auto none = hn::Zero(du);
  for (int g = first / n * n; g <= last; g += n) {
    const auto m = hn::And(hn::LoadU(du, mask + g), hn::LoadU(du, full + g));
    // No skipping a group without cells covered: whether one has any is a coin toss to the
    // branch predictor.
    const auto active = hn::Ne(m, none);
    // The pixels of each cell within the triangle's bounds, and the plane's smallest key there,
    // in float, less a bound on the float sum's error (four roundings of its terms, each within
    // 2^-24 of its size): below the double value the pixels take, within a few steps of it.
    const auto left = hn::Mul(hn::Iota(dl, cx0 + g), hn::Set(dl, kW));
    const auto px0 = hn::Max(left, hn::Set(dl, t.xmin));
    const auto px1 = hn::Min(hn::Add(left, hn::Set(dl, kW - 1)), hn::Set(dl, t.xmax));
    const auto dx = hn::ConvertTo(df, hn::Sub(t.z.a > 0 ? px0 : px1, hn::Set(dl, t.xmin)));
    const auto along = hn::Mul(hn::Set(df, float(t.z.a)), dx);
    const auto z = hn::Add(hn::Add(hn::Set(df, float(t.z.c)), along), hn::Set(df, float(row_z)));
    const auto size = hn::Add(hn::Add(hn::Set(df, std::abs(float(t.z.c))), hn::Abs(along)),
                              hn::Set(df, std::abs(float(row_z))));
    const auto error = hn::Add(hn::Mul(size, hn::Set(df, 0x1p-21f)), hn::Set(df, 0x1p-126f));
    const auto key = hn::Max(hn::Sub(z, error), hn::Set(df, t.z_min));

    const size_t at = md.cell(cx0 + g, cy);
    const auto reference = hn::LoadU(df, md.reference_data() + at);
    const auto depth = hn::LoadU(df, md.working_depth() + at);
    const auto covered = hn::LoadU(du, md.working_mask() + at);
    const auto nearer = hn::And(hn::RebindMask(df, active), hn::Gt(key, reference));
    const auto full_v = hn::LoadU(du, full + g);
    const auto alone = hn::RebindMask(df, hn::Eq(m, full_v));
    const auto stale = hn::Le(depth, key);
    const auto discard = hn::And(hn::RebindMask(df, hn::Ne(covered, none)),
                                 hn::Gt(hn::Sub(key, depth), hn::Sub(depth, reference)));
    const auto kept_depth = hn::IfThenElse(discard, empty, depth);
    const auto kept_mask = hn::IfThenElse(hn::RebindMask(du, discard), none, covered);
    const auto new_depth = hn::Min(kept_depth, key);
    const auto new_mask = hn::Or(kept_mask, m);
    const auto filled = hn::RebindMask(df, hn::Eq(new_mask, full_v));
    // The merged cell, then the alone case over it.
    auto out_ref = hn::IfThenElse(filled, hn::Max(reference, new_depth), reference);
    auto out_depth = hn::IfThenElse(filled, empty, new_depth);
    auto out_mask = hn::IfThenElse(hn::RebindMask(du, filled), none, new_mask);
    out_ref = hn::IfThenElse(alone, key, out_ref);
    out_depth = hn::IfThenElse(alone, hn::IfThenElse(stale, empty, depth), out_depth);
    out_mask = hn::IfThenElse(hn::RebindMask(du, alone),
                              hn::IfThenElse(hn::RebindMask(du, stale), none, covered), out_mask);
    // Lanes not nearer keep their cell (the tile owns its eight: storing them back is safe).
    hn::StoreU(hn::IfThenElse(nearer, out_ref, reference), df, md.reference_data() + at);
    hn::StoreU(hn::IfThenElse(nearer, out_depth, depth), df, md.working_depth() + at);
    hn::StoreU(hn::IfThenElse(hn::RebindMask(du, nearer), out_mask, covered), du,
               md.working_mask() + at);
    counts.updates += hn::CountTrue(du, active);
    used |= !hn::AllFalse(df, nearer);
  }
}

// Each cell's full mask along the tile's row of cells from (cx0, cy).
HWY_INLINE void full_masks(const MaskedDepth& md, int cx0, int cy,
                           uint32_t (&full)[MaskedDepth::kTileCells]) {
  if (md.full_mask(cx0 + MaskedDepth::kTileCells - 1, cy) == ~0u) {  // all eight inside: most
    const DU du;
    for (int k = 0; k < MaskedDepth::kTileCells; k += int(hn::Lanes(du)))
      hn::StoreU(hn::Set(du, ~0u), du, full + k);
    return;
  }
  for (int k = 0; k < MaskedDepth::kTileCells; ++k) full[k] = md.full_mask(cx0 + k, cy);
}

// A small triangle: each of its rows' coverage (within the tile) as bits from its edge functions,
// kLanes pixels a vector, then each cell's mask cut from the bits of its four rows. The tile is
// 64 pixels wide, so a row's bits from the tile's left edge fit 64.
HWY_INLINE void draw_small(MaskedDepth& md, const RasterTriangle& t, const TileRect& r,
                           MaskedDepth::Counts& counts, bool& used) {
  constexpr int kW = MaskedDepth::kCellWidth, kH = MaskedDepth::kCellHeight;
  const DI di;
  const int x0 = std::max<int>(t.xmin, r.x0), x1 = std::min<int>(t.xmax, r.x1 - 1);
  const int y0 = std::max<int>(t.ymin, r.y0), y1 = std::min<int>(t.ymax, r.y1 - 1);
  if (x0 > x1 || y0 > y1) return;
  const int width = x1 - x0 + 1, vectors = (width + kLanes - 1) / kLanes;
  const int shift = x0 - r.x0;  // x0's column in the tile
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
  // Row y's bits from the tile's left edge at rows[y - y0 + kH], zero beyond the triangle's rows
  // (a cell row's four may reach past them).
  uint64_t rows[64 + 2 * kH];
  std::fill_n(rows, kH, uint64_t{0});
  std::fill_n(rows + (y1 - y0 + 1 + kH), kH, uint64_t{0});
  // A row's lanes' bits (straight into an integer: a byte array copied into one stalled the store
  // forwarding).
  const auto bits_of = [&](hn::Mask<DI> inside) HWY_ATTR {
    uint32_t lanes = 0;
    hn::StoreMaskBits(di, inside, reinterpret_cast<uint8_t*>(&lanes));
    if constexpr (kLanes < 32) lanes &= (1u << kLanes) - 1;
    return uint64_t(lanes);
  };
  if (vectors == 1) {  // most: the three edges kept in registers down the rows
    const auto in_width = hn::FirstN(di, size_t(width));
    auto e0 = e[0][0], e1 = e[1][0], e2 = e[2][0];
    const auto d0 = hn::Set(di, down[0]), d1 = hn::Set(di, down[1]), d2 = hn::Set(di, down[2]);
    for (int y = y0; y <= y1; ++y) {
      const auto inside = hn::And(
          in_width,
          hn::And(hn::Gt(e0, minus_one), hn::And(hn::Gt(e1, minus_one), hn::Gt(e2, minus_one))));
      rows[y - y0 + kH] = bits_of(inside) << shift;
      e0 = hn::Add(e0, d0), e1 = hn::Add(e1, d1), e2 = hn::Add(e2, d2);
    }
  } else {
    for (int y = y0; y <= y1; ++y) {
      uint64_t bits = 0;
      for (int v = 0; v < vectors; ++v) {
        const auto inside =
            hn::And(hn::FirstN(di, size_t(width - v * kLanes)),
                    hn::And(hn::Gt(e[0][v], minus_one),
                            hn::And(hn::Gt(e[1][v], minus_one), hn::Gt(e[2][v], minus_one))));
        bits |= bits_of(inside) << (v * kLanes);
        for (int i = 0; i < 3; ++i) e[i][v] = hn::Add(e[i][v], hn::Set(di, down[i]));
      }
      rows[y - y0 + kH] = bits << shift;
    }
  }
  // The cells' masks, a row of the tile's cells at a time: byte k of the cell row's four rows of
  // bits, rows as bytes 0 to 3 of cell k's mask, is a 4 x 8 byte transpose.
  const int tile_cx = r.x0 >> MaskedDepth::kCellWidthLog;
  for (int cy = y0 >> MaskedDepth::kCellHeightLog; cy <= y1 >> MaskedDepth::kCellHeightLog; ++cy) {
    const uint64_t* four = rows + (cy * kH - y0 + kH);
    alignas(16) uint32_t mask[MaskedDepth::kTileCells], full[MaskedDepth::kTileCells];
#if HWY_TARGET == HWY_SCALAR
    for (int k = 0; k < MaskedDepth::kTileCells; ++k) {
      mask[k] = 0;
      for (int j = 0; j < kH; ++j) mask[k] |= uint32_t((four[j] >> (kW * k)) & 0xFF) << (kW * j);
    }
#else
    const hn::Full128<uint8_t> d8;
    const hn::Full128<uint16_t> d16;
    const hn::Full128<uint32_t> d32;
    const hn::Full128<uint64_t> d64;
    const auto bytes = [&](int j) { return hn::BitCast(d8, hn::Set(d64, four[j])); };
    // (row 0, row 1) and (row 2, row 3) byte pairs by cell, then the pairs paired.
    const auto pairs01 = hn::BitCast(d16, hn::InterleaveLower(bytes(0), bytes(1)));
    const auto pairs23 = hn::BitCast(d16, hn::InterleaveLower(bytes(2), bytes(3)));
    hn::Store(hn::BitCast(d32, hn::InterleaveLower(pairs01, pairs23)), d32, mask);
    hn::Store(hn::BitCast(d32, hn::InterleaveUpper(d16, pairs01, pairs23)), d32, mask + 4);
#endif
    full_masks(md, tile_cx, cy, full);
    merge_row(md, t, tile_cx, cy, (x0 - r.x0) / kW, (x1 - r.x0) / kW, mask, full, counts, used);
  }
}

// A triangle that can cover one pixel centre only (its bounds are one pixel), as most are in a
// mesh seen whole: that centre tested alone.
HWY_INLINE void draw_pixel(MaskedDepth& md, const RasterTriangle& t, const TileRect& r,
                           MaskedDepth::Counts& counts, bool& used) {
  const int x = t.xmin, y = t.ymin;
  if (x < r.x0 || x >= r.x1 || y < r.y0 || y >= r.y1) return;
  if (t.edge_at(0, x, y) < 0 || t.edge_at(1, x, y) < 0 || t.edge_at(2, x, y) < 0) return;
  const int column = (x - r.x0) >> MaskedDepth::kCellWidthLog;
  uint32_t mask[MaskedDepth::kTileCells] = {}, full[MaskedDepth::kTileCells];
  mask[column] = 1u << (MaskedDepth::kCellWidth * (y & (MaskedDepth::kCellHeight - 1)) +
                        (x & (MaskedDepth::kCellWidth - 1)));
  const int cx0 = r.x0 >> MaskedDepth::kCellWidthLog, cy = y >> MaskedDepth::kCellHeightLog;
  full_masks(md, cx0, cy, full);
  merge_row(md, t, cx0, cy, column, column, mask, full, counts, used);
}

// A larger triangle: the span walker's rows, gathered into the tile's cells.
HWY_INLINE void draw_spans(MaskedDepth& md, const RasterTriangle& t, const TileRect& r,
                           MaskedDepth::Counts& counts, bool& used) {
  constexpr int kW = MaskedDepth::kCellWidth, kAcross = MaskedDepth::kTileCells;
  const int cx0 = r.x0 >> MaskedDepth::kCellWidthLog, cy0 = r.y0 >> MaskedDepth::kCellHeightLog;
  const int down = ((r.y1 - 1) >> MaskedDepth::kCellHeightLog) + 1 - cy0;
  uint32_t mask[16][kAcross] = {};  // a 64-pixel tile's 16 rows of cells
  int first_row = down, last_row = -1;
  Rasterizer::for_each_span(t, r, [&](int y, int x0, int x1) {
    const int row = (y >> MaskedDepth::kCellHeightLog) - cy0;
    first_row = std::min(first_row, row), last_row = std::max(last_row, row);
    const int shift = kW * (y & (MaskedDepth::kCellHeight - 1));
    for (int cx = x0 >> MaskedDepth::kCellWidthLog; cx <= x1 >> MaskedDepth::kCellWidthLog; ++cx) {
      const int lo = std::max(x0 - cx * kW, 0), hi = std::min(x1 - cx * kW, kW - 1);
      mask[row][cx - cx0] |= ((0xFFu >> (kW - 1 - hi)) & (0xFFu << lo)) << shift;
    }
  });
  for (int row = first_row; row <= last_row; ++row) {
    uint32_t full[kAcross];
    full_masks(md, cx0, cy0 + row, full);
    merge_row(md, t, cx0, cy0 + row, 0, kAcross - 1, mask[row], full, counts, used);
  }
}

void MaskedDrawTile(MaskedDepth& md, const Rasterizer& raster, int tile, const TileRect& r,
                    MaskedDepth::Counts& counts) {
  const auto draw = [&](const RasterTriangle& t) {
    bool used = false;
    if (t.xmin == t.xmax && t.ymin == t.ymax) {
      draw_pixel(md, t, r, counts, used);
    } else if (is_small(t)) {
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
