// See raster/resolve_simd.hpp. Compiled, like the whole project, without floating-point
// contraction: every product and sum here is resolve_pixels', in its order.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/resolve_simd.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target

#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>
#include <limits>

#include "raster/resolve_simd.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DD = hn::ScalableTag<double>;
using DL = hn::Rebind<int64_t, DD>;
using DF = hn::Rebind<float, DD>;
using DI = hn::Rebind<int32_t, DD>;

size_t ResolveRow(const RowRays& rays, std::span<const WorldPlane> planes,
                  std::span<const ResolvePrimitive> prims, int x0, int x1, const int32_t* winner,
                  int32_t* face, float* depth, bool fill_empty) {
  static_assert(sizeof(WorldPlane) == 4 * sizeof(double) &&
                sizeof(ResolvePrimitive) == 4 * sizeof(float) &&
                offsetof(ResolvePrimitive, face) == 2 * sizeof(float));
  if (prims.empty()) {  // nothing won a pixel (a tile's empty winner table): all background
    if (fill_empty) {
      std::fill(face + x0, face + x1, -1);
      std::fill(depth + x0, depth + x1, std::numeric_limits<float>::infinity());
    }
    return 0;
  }
  const DD dd;
  const DL dl;
  const DF df;
  const DI di;
  const int n = int(hn::Lanes(dd));
  const double* plane = &planes.data()->n.x;     // n.x, n.y, n.z, d per primitive
  const float* bounds = &prims.data()->range.x;  // lo, hi, face per 4 lanes of a record
  const int32_t* face_of = &prims.data()->face;
  // glm's dot, (a.x b.x + a.y b.y) + a.z b.z, lane by lane.
  const auto dot = [&](auto nx, auto ny, auto nz, const glm::dvec3& v) {
    return hn::Add(hn::Add(hn::Mul(nx, hn::Set(dd, v.x)), hn::Mul(ny, hn::Set(dd, v.y))),
                   hn::Mul(nz, hn::Set(dd, v.z)));
  };
  size_t covered = 0;
  int x = x0;
  for (; x + n <= x1; x += n) {
    const auto prim = hn::LoadU(di, winner + (x - x0));
    const auto valid = hn::Gt(prim, hn::Set(di, -1));
    if (hn::AllFalse(di, valid)) {
      if (fill_empty) {
        hn::StoreU(hn::Set(di, -1), di, face + x);
        hn::StoreU(hn::Set(df, std::numeric_limits<float>::infinity()), df, depth + x);
      }
      continue;
    }
    covered += hn::CountTrue(di, valid);
    const auto safe = hn::IfThenElseZero(valid, prim);  // background lanes gather primitive 0
    const auto i4 = hn::ShiftLeft<2>(hn::PromoteTo(dl, safe));
    const auto nx = hn::GatherIndex(dd, plane, i4);
    const auto ny = hn::GatherIndex(dd, plane + 1, i4);
    const auto nz = hn::GatherIndex(dd, plane + 2, i4);
    const auto pd = hn::GatherIndex(dd, plane + 3, i4);
    const auto num0 = hn::Sub(pd, dot(nx, ny, nz, rays.origin));
    const auto num_x = hn::Neg(dot(nx, ny, nz, rays.origin_x));
    const auto den0 = dot(nx, ny, nz, rays.direction);
    const auto den_x = dot(nx, ny, nz, rays.direction_x);
    const auto px = hn::Add(hn::Set(dd, double(x)), hn::Iota(dd, 0.0));
    const auto q = hn::Div(hn::Add(num0, hn::Mul(num_x, px)), hn::Add(den0, hn::Mul(den_x, px)));
    const auto i4_32 = hn::ShiftLeft<2>(safe);
    const auto lo = hn::GatherIndex(df, bounds, i4_32);
    const auto hi = hn::GatherIndex(df, bounds + 1, i4_32);
    // Clamped in double, then rounded: the same float as resolve_pixels' clamp of the rounded
    // value (rounding keeps order, and the bounds are floats), without a value beyond the float
    // range to round. Not finite (a ray in or along the plane): the far end.
    const auto lo_d = hn::PromoteTo(dd, lo), hi_d = hn::PromoteTo(dd, hi);
    const auto kept = hn::IfThenElse(hn::IsFinite(q), hn::Min(hn::Max(q, lo_d), hi_d), hi_d);
    auto d = hn::DemoteTo(df, kept);
    auto id = hn::GatherIndex(di, face_of, i4_32);
    const auto valid_f = hn::RebindMask(df, valid);
    if (fill_empty) {
      d = hn::IfThenElse(valid_f, d, hn::Set(df, std::numeric_limits<float>::infinity()));
      id = hn::IfThenElse(valid, id, hn::Set(di, -1));
      hn::StoreU(d, df, depth + x);
      hn::StoreU(id, di, face + x);
    } else {
      hn::BlendedStore(d, valid_f, df, depth + x);
      hn::BlendedStore(id, valid, di, face + x);
    }
  }
  // The last pixels, fewer than a vector: resolve_pixels itself.
  return covered +
         resolve_pixels(rays, planes, prims, x, x1, winner + (x - x0), face, depth, [&](int px) {
           if (fill_empty) {
             face[px] = -1;
             depth[px] = std::numeric_limits<float>::infinity();
           }
         });
}

}  // namespace vsd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsd {

HWY_EXPORT(ResolveRow);

size_t resolve_row_simd(const RowRays& rays, std::span<const WorldPlane> planes,
                        std::span<const ResolvePrimitive> prims, int x0, int x1,
                        const int32_t* winner, int32_t* face, float* depth, bool fill_empty) {
  return HWY_DYNAMIC_DISPATCH(ResolveRow)(rays, planes, prims, x0, x1, winner, face, depth,
                                          fill_empty);
}

}  // namespace vsd
#endif
