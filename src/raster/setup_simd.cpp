// See raster/setup_simd.hpp. Compiled, like the whole project, without floating-point
// contraction: every product and sum of the depth-key plane is setup_screen_triangle's, in its
// order, and every integer is exact (the 64-bit products come from factors within 32 bits:
// coordinates below 2^26 in the guard band, differences below 2^27).

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/setup_simd.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target

#include <hwy/highway.h>

#include <cstddef>

#include "raster/setup_simd.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DL = hn::ScalableTag<int64_t>;
using DD = hn::Rebind<double, DL>;
using DI = hn::Rebind<int32_t, DL>;  // a 32-bit lane per triangle
using DF = hn::Rebind<float, DL>;
using VL = hn::Vec<DL>;
using VD = hn::Vec<DD>;
constexpr size_t kLanes = HWY_MAX_BYTES / sizeof(int64_t);  // the most any target has

// a * b for lanes whose values fit 32 bits: their low halves multiplied into 64.
HWY_INLINE VL mul32(VL a, VL b) {
#if HWY_TARGET == HWY_SCALAR  // one lane: no 32-bit halves to multiply, but a 64-bit product
  return hn::Mul(a, b);
#else
  const hn::Repartition<int32_t, DL> dw;  // the same bits as twice as many 32-bit lanes
  return hn::MulEven(hn::BitCast(dw, a), hn::BitCast(dw, b));
#endif
}

void SetupTriangles(const Viewport& vp, const ScreenVertex* screen, SetupBatch& batch,
                    RasterTriangles& out, SetupCounts& counts) {
  static_assert(sizeof(ScreenVertex) == 3 * sizeof(int64_t) && offsetof(ScreenVertex, z) == 8);
  const DL dl;
  const DD dd;
  const DI di;
  const size_t lanes = hn::Lanes(dl);
  // Per vertex 3 lanes of 8 bytes: x and y (32 bits each, x below), z, depth.
  const int64_t* xy = reinterpret_cast<const int64_t*>(screen);
  const double* zs = &screen->z;
  const VL zero = hn::Zero(dl), one = hn::Set(dl, 1), half = hn::Set(dl, kSubpixel / 2);
  const VL last_x = hn::Set(dl, vp.width - 1), last_y = hn::Set(dl, vp.height - 1);
  const size_t base = out.size();
  out.resize(base + batch.n);  // a record for every triangle; those dropped are cut off below
  RasterTriangle* records = out.data() + base;
  size_t kept = 0;
  for (size_t first = 0; first < batch.n; first += lanes) {
    const size_t count = std::min(lanes, batch.n - first);
    const auto active = hn::FirstN(dl, count);
    // The corners, gathered by vertex index (lanes past the batch read vertex 0).
    VL X[3], Y[3];
    VD Z[3];
    const uint32_t* corner[3] = {batch.a + first, batch.b + first, batch.c + first};
    for (int k = 0; k < 3; ++k) {
      const auto index = hn::IfThenElseZero(
          active, hn::PromoteTo(dl, hn::LoadU(di, reinterpret_cast<const int32_t*>(corner[k]))));
      const VL at = hn::Add(hn::ShiftLeft<1>(index), index);
      const VL packed = hn::GatherIndex(dl, xy, at);
      X[k] = hn::ShiftRight<32>(hn::ShiftLeft<32>(packed));  // sign-extended
      Y[k] = hn::ShiftRight<32>(packed);
      Z[k] = hn::GatherIndex(dd, zs, at);
    }
    // The pixels whose centre lies in the bounding box (or, with area bounds, whose square meets
    // its inside): ceil_div(n, 256) is -((-n) >> 8), floor_div(n, 256) is n >> 8.
    const VL min_x = hn::Min(hn::Min(X[0], X[1]), X[2]), max_x = hn::Max(hn::Max(X[0], X[1]), X[2]);
    const VL min_y = hn::Min(hn::Min(Y[0], Y[1]), Y[2]), max_y = hn::Max(hn::Max(Y[0], Y[1]), Y[2]);
    VL x0, x1, y0, y1;
    if (vp.area_bounds) {
      x0 = hn::ShiftRight<kSubpixelBits>(min_x);
      x1 = hn::ShiftRight<kSubpixelBits>(hn::Sub(max_x, one));
      y0 = hn::ShiftRight<kSubpixelBits>(min_y);
      y1 = hn::ShiftRight<kSubpixelBits>(hn::Sub(max_y, one));
    } else {
      x0 = hn::Neg(hn::ShiftRight<kSubpixelBits>(hn::Sub(half, min_x)));
      x1 = hn::ShiftRight<kSubpixelBits>(hn::Sub(max_x, half));
      y0 = hn::Neg(hn::ShiftRight<kSubpixelBits>(hn::Sub(half, min_y)));
      y1 = hn::ShiftRight<kSubpixelBits>(hn::Sub(max_y, half));
    }
    const VL xmin = hn::Max(x0, zero), xmax = hn::Min(x1, last_x);
    const VL ymin = hn::Max(y0, zero), ymax = hn::Min(y1, last_y);
    const VL area = hn::Sub(mul32(hn::Sub(X[1], X[0]), hn::Sub(Y[2], Y[0])),
                            mul32(hn::Sub(Y[1], Y[0]), hn::Sub(X[2], X[0])));
    const auto ok = hn::AndNot(hn::Or(hn::Gt(xmin, xmax), hn::Gt(ymin, ymax)),
                               hn::AndNot(hn::Eq(area, zero), active));
    // Wound so that the inside is E >= 0 for every edge.
    const auto flip = hn::Lt(area, zero);
    const auto flip_d = hn::RebindMask(dd, flip);
    const VL x1s = hn::IfThenElse(flip, X[2], X[1]), y1s = hn::IfThenElse(flip, Y[2], Y[1]);
    const VD z1s = hn::IfThenElse(flip_d, Z[2], Z[1]);
    X[2] = hn::IfThenElse(flip, X[1], X[2]), Y[2] = hn::IfThenElse(flip, Y[1], Y[2]);
    Z[2] = hn::IfThenElse(flip_d, Z[1], Z[2]);
    X[1] = x1s, Y[1] = y1s, Z[1] = z1s;

    const VL anchor_x = hn::Add(hn::ShiftLeft<kSubpixelBits>(xmin), half);
    const VL anchor_y = hn::Add(hn::ShiftLeft<kSubpixelBits>(ymin), half);
    const VD inv_area = hn::Div(hn::Set(dd, 1.0), hn::ConvertTo(dd, hn::Abs(area)));
    VD za = hn::Zero(dd), zb = hn::Zero(dd), zc = hn::Zero(dd);
    HWY_ALIGN int64_t ea[3][kLanes], eb[3][kLanes], ec[3][kLanes];
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const VL dx = hn::Sub(X[j], X[i]), dy = hn::Sub(Y[j], Y[i]);
      const VL e_a = hn::Neg(dy), e_b = dx;
      const VL e_c = hn::Sub(mul32(dy, X[i]), mul32(dx, Y[i]));
      const auto top_left = hn::Or(hn::Lt(dy, zero), hn::And(hn::Eq(dy, zero), hn::Gt(dx, zero)));
      hn::Store(e_a, dl, ea[i]);
      hn::Store(e_b, dl, eb[i]);
      hn::Store(hn::Sub(e_c, hn::IfThenZeroElse(top_left, one)), dl, ec[i]);
      // E_i / area is the weight of the corner opposite edge i.
      const VD z = hn::Mul(Z[k], inv_area);
      za = hn::Add(za, hn::Mul(hn::ConvertTo(dd, hn::ShiftLeft<kSubpixelBits>(e_a)), z));
      zb = hn::Add(zb, hn::Mul(hn::ConvertTo(dd, hn::ShiftLeft<kSubpixelBits>(e_b)), z));
      const VL at_anchor = hn::Add(hn::Add(mul32(e_a, anchor_x), mul32(e_b, anchor_y)), e_c);
      zc = hn::Add(zc, hn::Mul(hn::ConvertTo(dd, at_anchor), z));
    }
    HWY_ALIGN int64_t bounds[4][kLanes], keep[kLanes];
    HWY_ALIGN double plane[3][kLanes];
    HWY_ALIGN float z_min[kLanes];  // as corner_key_floor computes it, a lane per triangle
    const VD lowest = hn::Min(hn::Min(Z[0], Z[1]), Z[2]);
    const VD margin = hn::Add(hn::Mul(hn::Abs(lowest), hn::Set(dd, kKeyFloorRelative)),
                              hn::Set(dd, kKeyFloorAbsolute));
    hn::Store(hn::DemoteTo(DF(), hn::Sub(lowest, margin)), DF(), z_min);
    hn::Store(xmin, dl, bounds[0]), hn::Store(xmax, dl, bounds[1]);
    hn::Store(ymin, dl, bounds[2]), hn::Store(ymax, dl, bounds[3]);
    hn::Store(za, dd, plane[0]), hn::Store(zb, dd, plane[1]), hn::Store(zc, dd, plane[2]);
    hn::Store(hn::VecFromMask(dl, ok), dl, keep);
    const size_t rasterized = hn::CountTrue(dl, ok);
    counts.rasterized += rasterized;
    counts.degenerate += count - rasterized;
    // Every lane written to the next free record, which only a kept one claims: no branch on
    // which triangles are dropped.
    for (size_t l = 0; l < count; ++l) {
      RasterTriangle& t = records[kept];
      for (int i = 0; i < 3; ++i) {
        t.ec[i] = ec[i][l];
        t.ea[i] = int32_t(ea[i][l]);
        t.eb[i] = int32_t(eb[i][l]);
      }
      t.xmin = int32_t(bounds[0][l]), t.xmax = int32_t(bounds[1][l]);
      t.ymin = int32_t(bounds[2][l]), t.ymax = int32_t(bounds[3][l]);
      t.z = {plane[0][l], plane[1][l], plane[2][l]};
      t.prim = batch.prim[first + l];
      t.z_min = z_min[l];
      kept += size_t(keep[l] & 1);
    }
  }
  out.resize(base + kept);
  batch.n = 0;
}

}  // namespace vsd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsd {

HWY_EXPORT(SetupTriangles);

void setup_projected_triangles_simd(const Viewport& vp, const ScreenVertex* screen,
                                    SetupBatch& batch, RasterTriangles& out, SetupCounts& counts) {
  if (batch.n == 0) return;
  HWY_DYNAMIC_DISPATCH(SetupTriangles)(vp, screen, batch, out, counts);
}

}  // namespace vsd
#endif
