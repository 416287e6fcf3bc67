// The z-buffer's inner loop in SIMD, compiled for every target Highway knows and dispatched at run
// time (raster/depth_test_simd.hpp). Each lane is a pixel:
//  - small triangles (every edge shorter than kSmallExtent pixels in x and y): their edge functions
//    relative to the row's first pixel fit 32-bit lanes, so the bounding box is tested a chunk of
//    lanes at a time with no edge walk at all;
//  - larger ones: the exact span walker (raster/scan.hpp) gives each row's covered run, filled a
//    chunk at a time.
// Depth is computed per pixel exactly as RasterTriangle::z_at does, in double, then stored as the
// format's float: this file is compiled without floating-point contraction (CMakeLists.txt), so
// every target, the emulated one included, gives the scalar depth_test_tile's frame bit for bit.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/depth_test_simd.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target

#include <hwy/highway.h>

#include <algorithm>
#include <cstdlib>

#include "raster/depth_test_simd.hpp"
#include "raster/scan.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lanes of double for depth, and as many float / int32 lanes (half a vector) for the rest.
using DD = hn::ScalableTag<double>;
using DF = hn::Rebind<float, DD>;
using DI = hn::Rebind<int32_t, DD>;
using DU = hn::Rebind<uint32_t, DD>;

// c + a (x - xmin) per lane from pixel x on: the part of z_at that does not change down a column.
HWY_INLINE hn::Vec<DD> across(const RasterTriangle& t, int x) {
  const DD dd;
  const auto dx = hn::Add(hn::Set(dd, double(x - t.xmin)), hn::Iota(dd, 0.0));
  return hn::Add(hn::Set(dd, t.z.c), hn::Mul(hn::Set(dd, t.z.a), dx));
}

// What the winner buffer gets where a fragment wins its pixel: nothing (depth alone); `id` where
// it is strictly nearer, so that of equal depths the one drawn first keeps the pixel; or `id`
// where it is nearer, or as near with a lower id, so that of equal depths the lowest id keeps it
// whatever the drawing order (the hierarchical z-buffer draws front to back, and gets the frame
// the z-buffer gets drawing in id order).
enum class Ids { kNone, kFirstDrawn, kLowest };

// Depth-tests the pixels x .. x + lanes - 1 of row y where `inside` holds: z = c + a (x - xmin)
// + b (y - ymin) per lane, as z_at evaluates it, with c + a (x - xmin) given (across(t, x)).
template <bool kReversed, Ids kIds>
HWY_INLINE void test_lanes(const RasterTriangle& t, int32_t id, int y, int x, hn::Mask<DI> inside,
                           hn::Vec<DD> row_z, const DepthBuffers<float>& b,
                           DepthTestCounts& counts) {
  const DD dd;
  const DF df;
  const DI di;
  const DU du;
  const size_t n = hn::Lanes(dd);
  const size_t at = b.at(x, y);
  counts.tested += hn::CountTrue(di, inside);
  if (at + n > b.size) {  // the buffers' last pixels: lane by lane, no vector past their end
    int32_t in[HWY_MAX_BYTES / sizeof(double)];  // a lane each, whatever the vector width
    hn::StoreU(hn::VecFromMask(di, inside), di, in);
    for (size_t i = 0; i < n; ++i) {
      if (!in[i]) continue;
      const float v = float(t.z_at(x + int(i), y));
      if (b.tested) ++b.tested[at + i];
      bool tie = false;
      if constexpr (kIds == Ids::kLowest) tie = v == b.depth[at + i] && id < b.winner[at + i];
      if ((kReversed ? v > b.depth[at + i] : v < b.depth[at + i]) || tie) {
        b.depth[at + i] = v;
        if constexpr (kIds != Ids::kNone) b.winner[at + i] = id;
        ++counts.written;
      }
    }
    return;
  }
  const auto z = hn::Add(row_z, hn::Set(dd, t.z.b * double(y - t.ymin)));
  const auto key = hn::DemoteTo(df, z);
  const auto in_f = hn::RebindMask(df, inside);
  const auto old = hn::MaskedLoad(in_f, df, b.depth + at);
  auto closer = hn::And(in_f, kReversed ? hn::Gt(key, old) : hn::Lt(key, old));
  if constexpr (kIds == Ids::kLowest) {
    const auto old_id = hn::MaskedLoad(inside, di, b.winner + at);
    const auto lower = hn::RebindMask(df, hn::Lt(hn::Set(di, id), old_id));
    closer = hn::Or(closer, hn::And(in_f, hn::And(hn::Eq(key, old), lower)));
  }
  if (b.tested) {
    const auto in_u = hn::RebindMask(du, inside);
    const auto c = hn::MaskedLoad(in_u, du, b.tested + at);
    hn::BlendedStore(hn::Add(c, hn::Set(du, 1u)), in_u, du, b.tested + at);
  }
  // No early exit where no lane is closer: whether one is follows no pattern the branch
  // predictor learns, and a store under an empty mask costs less than its mispredictions (a
  // close armadillo 11.8 -> 10 ms).
  counts.written += hn::CountTrue(df, closer);
  hn::BlendedStore(key, closer, df, b.depth + at);
  if constexpr (kIds != Ids::kNone)
    hn::BlendedStore(hn::Set(di, id), hn::RebindMask(di, closer), di, b.winner + at);
}

// A small triangle: every lane of its bounding box (within the tile) tested by its three edge
// functions, E >= 0 inside with the top-left bias folded in, as the span walker decides.
template <bool kReversed, Ids kIds>
HWY_INLINE void test_small(const RasterTriangle& t, int32_t id, const TileRect& r,
                           const DepthBuffers<float>& b, DepthTestCounts& counts) {
  const DI di;
  const int n = int(hn::Lanes(di));
  const int x0 = std::max<int>(t.xmin, r.x0), x1 = std::min<int>(t.xmax, r.x1 - 1);
  const int y0 = std::max<int>(t.ymin, r.y0), y1 = std::min<int>(t.ymax, r.y1 - 1);
  if (x0 > x1 || y0 > y1) return;
  // E_i at the centre of pixel (x0, y) and its steps: kSubpixel * ea per pixel, * eb per row.
  int64_t row[3];
  int32_t step_x[3], step_y[3];
  hn::Vec<DI> lane_step[3];
  for (int i = 0; i < 3; ++i) {
    row[i] = t.edge_at(i, x0, y0);
    step_x[i] = int32_t(t.ea[i] * kSubpixel);
    step_y[i] = int32_t(t.eb[i] * kSubpixel);
    lane_step[i] = hn::Mul(hn::Set(di, step_x[i]), hn::Iota(di, 0));
  }
  const auto minus_one = hn::Set(di, -1);  // E >= 0 as E > -1: integers have no >= here
  if (x1 - x0 < n) {  // a chunk of lanes a row (most): what is the same down the rows is kept
    const auto width = hn::FirstN(di, size_t(x1 - x0 + 1));
    const auto row_z = across(t, x0);
    hn::Vec<DI> e[3], down[3];
    for (int i = 0; i < 3; ++i) {  // stepped in 32 bits: the same bits as truncating row[i]
      e[i] = hn::Add(hn::Set(di, int32_t(row[i])), lane_step[i]);
      down[i] = hn::Set(di, step_y[i]);
    }
    for (int y = y0; y <= y1; ++y) {
      const auto inside = hn::And(hn::And(width, hn::Gt(e[0], minus_one)),
                                  hn::And(hn::Gt(e[1], minus_one), hn::Gt(e[2], minus_one)));
      test_lanes<kReversed, kIds>(t, id, y, x0, inside, row_z, b, counts);
      for (int i = 0; i < 3; ++i) e[i] = hn::Add(e[i], down[i]);
    }
    return;
  }
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; x += n) {
      const int32_t dx = (x - x0);
      auto inside = hn::FirstN(di, size_t(x1 - x + 1));
      for (int i = 0; i < 3; ++i) {
        const auto e =
            hn::Add(hn::Set(di, int32_t(row[i] + int64_t(step_x[i]) * dx)), lane_step[i]);
        inside = hn::And(inside, hn::Gt(e, minus_one));
      }
      test_lanes<kReversed, kIds>(t, id, y, x, inside, across(t, x), b, counts);  // even empty
    }
    for (int i = 0; i < 3; ++i) row[i] += step_y[i];
  }
}

// A triangle that can cover one pixel centre only (its bounds are one pixel, inside the tile),
// as most are in a mesh seen whole: that centre tested alone, without vectors. The same edge
// functions and depth as test_small's lane would compute. Without branches too: whether the
// centre is inside, and nearer, is a coin toss to the branch predictor.
template <bool kReversed, Ids kIds>
HWY_INLINE void test_pixel(const RasterTriangle& t, int32_t id, const DepthBuffers<float>& b,
                           DepthTestCounts& counts) {
  const int x = t.xmin, y = t.ymin;
  const bool inside =
      (t.edge_at(0, x, y) >= 0) & (t.edge_at(1, x, y) >= 0) & (t.edge_at(2, x, y) >= 0);
  const size_t at = b.at(x, y);
  counts.tested += inside;
  if (b.tested) b.tested[at] += inside;
  const float v = float(t.z_at(x, y)), old = b.depth[at];
  bool tie = false;
  if constexpr (kIds == Ids::kLowest) tie = (v == old) & (id < b.winner[at]);
  const bool closer = inside & ((kReversed ? v > old : v < old) | tie);
  b.depth[at] = closer ? v : old;
  if constexpr (kIds != Ids::kNone) b.winner[at] = closer ? id : b.winner[at];
  counts.written += closer;
}

// A lambda inlined where it is called (GCC's attribute; others decide alone).
#if defined(__GNUC__)
#define VSD_INLINE_LAMBDA __attribute__((always_inline))
#else
#define VSD_INLINE_LAMBDA
#endif

// Ids::kNone: depth alone (b.winner and `winners` unused), for a depth-only frame; kLowest: the
// winner buffer holds primitives (`winners` unused).
template <bool kReversed, Ids kIds>
void depth_test(const Rasterizer& raster, int tile, const TileRect& r, const DepthBuffers<float>& b,
                DepthTestCounts& counts, WinnerTable* winners) {
  const DI di;
  const int n = int(hn::Lanes(di));
  const auto test = [&](const RasterTriangle& t) VSD_INLINE_LAMBDA {
    const uint64_t written = counts.written;
    // What the winner buffer holds: the triangle's slot in the table, or its primitive.
    const int32_t id = kIds == Ids::kNone                    ? 0
                       : kIds == Ids::kFirstDrawn && winners ? winners->next()
                                                             : int32_t(t.prim);
    if (t.xmin == t.xmax && t.ymin == t.ymax) {
      if (t.xmin >= r.x0 && t.xmin < r.x1 && t.ymin >= r.y0 && t.ymin < r.y1)
        test_pixel<kReversed, kIds>(t, id, b, counts);
    } else if (is_small(t)) {
      test_small<kReversed, kIds>(t, id, r, b, counts);
    } else {
      Rasterizer::for_each_span(t, r, [&](int y, int x0, int x1) {
        for (int x = x0; x <= x1; x += n) {
          test_lanes<kReversed, kIds>(t, id, y, x, hn::FirstN(di, size_t(x1 - x + 1)), across(t, x),
                                      b, counts);
        }
      });
    }
    if (kIds == Ids::kFirstDrawn && winners) winners->claim(t.prim, counts.written != written);
  };
  // Rasterizer::for_each_triangle by hand, so that `test` is inlined (TileRun).
  for (size_t c = 0; c < raster.chunks(); ++c) {
    const Rasterizer::TileRun run = raster.tile_run(c, tile);
    for (uint32_t i = run.begin; i < run.end; ++i) test(run.at(i));
  }
}

void DepthTestReversed(const Rasterizer& raster, int tile, const TileRect& r,
                       const DepthBuffers<float>& b, DepthTestCounts& counts,
                       WinnerTable* winners) {
  depth_test<true, Ids::kFirstDrawn>(raster, tile, r, b, counts, winners);
}
void DepthTestFloat(const Rasterizer& raster, int tile, const TileRect& r,
                    const DepthBuffers<float>& b, DepthTestCounts& counts, WinnerTable* winners) {
  depth_test<false, Ids::kFirstDrawn>(raster, tile, r, b, counts, winners);
}
void DepthOnlyReversed(const Rasterizer& raster, int tile, const TileRect& r,
                       const DepthBuffers<float>& b, DepthTestCounts& counts) {
  depth_test<true, Ids::kNone>(raster, tile, r, b, counts, nullptr);
}
void DepthOnlyFloat(const Rasterizer& raster, int tile, const TileRect& r,
                    const DepthBuffers<float>& b, DepthTestCounts& counts) {
  depth_test<false, Ids::kNone>(raster, tile, r, b, counts, nullptr);
}
void DepthLowestIdReversed(const Rasterizer& raster, int tile, const TileRect& r,
                           const DepthBuffers<float>& b, DepthTestCounts& counts) {
  depth_test<true, Ids::kLowest>(raster, tile, r, b, counts, nullptr);
}

}  // namespace vsd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsd {

HWY_EXPORT(DepthTestReversed);
HWY_EXPORT(DepthTestFloat);
HWY_EXPORT(DepthOnlyReversed);
HWY_EXPORT(DepthOnlyFloat);
HWY_EXPORT(DepthLowestIdReversed);

void depth_test_tile_simd(bool reversed, const Rasterizer& raster, int tile, const TileRect& r,
                          const DepthBuffers<float>& b, DepthTestCounts& counts,
                          WinnerTable* winners) {
  if (reversed) {
    HWY_DYNAMIC_DISPATCH(DepthTestReversed)(raster, tile, r, b, counts, winners);
  } else {
    HWY_DYNAMIC_DISPATCH(DepthTestFloat)(raster, tile, r, b, counts, winners);
  }
}

void depth_only_test_tile_simd(bool reversed, const Rasterizer& raster, int tile, const TileRect& r,
                               const DepthBuffers<float>& b, DepthTestCounts& counts) {
  if (raster.tile_triangles(tile) == 0) return;
  if (reversed) {
    HWY_DYNAMIC_DISPATCH(DepthOnlyReversed)(raster, tile, r, b, counts);
  } else {
    HWY_DYNAMIC_DISPATCH(DepthOnlyFloat)(raster, tile, r, b, counts);
  }
}

void depth_test_lowest_id_tile_simd(const Rasterizer& raster, int tile, const TileRect& r,
                                    const DepthBuffers<float>& b, DepthTestCounts& counts) {
  if (raster.tile_triangles(tile) == 0) return;
  HWY_DYNAMIC_DISPATCH(DepthLowestIdReversed)(raster, tile, r, b, counts);
}

size_t depth_test_and_resolve_simd(bool reversed, const Rasterizer& raster, int t,
                                   const TileRect& r, const DepthBuffers<float>& b,
                                   DepthTestCounts& counts, WinnerTable& winners, const View& view,
                                   std::span<const WorldPlane> planes, Frame& frame) {
  const size_t triangles = raster.tile_triangles(t);
  winners.reset(triangles);
  if (triangles > 0) depth_test_tile_simd(reversed, raster, t, r, b, counts, &winners);
  raster.gather_winners(planes, winners);
  return raster.resolve(view, winners, r, b.winner, size_t(b.stride), frame);
}

}  // namespace vsd
#endif
