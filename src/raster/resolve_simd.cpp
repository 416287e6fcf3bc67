// See raster/resolve_simd.hpp. Compiled, like the whole project, without floating-point
// contraction: every product and sum here is resolve_pixels', in its order.

// GCC 12 warns of the undefined lanes its own AVX-512 intrinsics start from (GCC bug 105593,
// fixed in 13): not a use of an uninitialised value here.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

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

// What the resolve reads of the lanes' primitives `prim`: their planes (n.x, n.y, n.z, d), depth
// ranges (lo, hi) and face ids, a component a vector.
struct LaneSources {
  hn::Vec<DD> nx, ny, nz, pd;
  hn::Vec<DF> lo, hi;
  hn::Vec<DI> face;
};

// The lanes' sources from their indices. Each lane's plane (32 bytes) and range and face (16) are
// loaded whole and the lanes transposed where the target has whole vectors of doubles to do it
// with: 16 loads and 24 shuffles (AVX-512) where 7 gathers took 56 loads, and were most of the
// resolve's time (400k random triangles, 1 thread: 37.5 -> 34.9 ms). Gathers elsewhere.
HWY_INLINE LaneSources load_sources(const double* plane, const float* bounds, hn::Vec<DI> prim) {
  const DD dd;
  const DF df;
  const DI di;
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2
  constexpr size_t kLanes = hn::MaxLanes(DD());
  HWY_ALIGN int32_t at[kLanes];
  hn::Store(prim, di, at);
  const auto plane_of = [&](size_t lane) { return _mm256_loadu_pd(plane + 4 * size_t(at[lane])); };
  const auto record_of = [&](size_t lane) {  // lo, hi, face, -
    return _mm_loadu_ps(bounds + 4 * size_t(at[lane]));
  };
#endif
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  static_assert(kLanes == 8);
  // Planes lo and hi, one in each half, paired so that the interleaves and block shuffles below
  // leave the lanes in order.
  const auto planes = [&](size_t lo, size_t hi) {
    return _mm512_insertf64x4(_mm512_zextpd256_pd512(plane_of(lo)), plane_of(hi), 1);
  };
  const __m512d z0 = planes(0, 2), z1 = planes(1, 3), z2 = planes(4, 6), z3 = planes(5, 7);
  const __m512d xz01 = _mm512_unpacklo_pd(z0, z1), yw01 = _mm512_unpackhi_pd(z0, z1);
  const __m512d xz45 = _mm512_unpacklo_pd(z2, z3), yw45 = _mm512_unpackhi_pd(z2, z3);
  // Records of lanes first .. first + 3 as 64-bit pairs, (lo hi) (face -), then the (lo hi)
  // pairs of all eight in order and the (face -) pairs.
  const auto records = [&](size_t first) {
    const __m256 low =
        _mm256_insertf128_ps(_mm256_castps128_ps256(record_of(first)), record_of(first + 1), 1);
    const __m256 high =
        _mm256_insertf128_ps(_mm256_castps128_ps256(record_of(first + 2)), record_of(first + 3), 1);
    return _mm512_inserti64x4(_mm512_castsi256_si512(_mm256_castps_si256(low)),
                              _mm256_castps_si256(high), 1);
  };
  const __m512i r0 = records(0), r4 = records(4);
  const __m512i range =
      _mm512_permutex2var_epi64(r0, _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), r4);
  const __m512i ids =
      _mm512_permutex2var_epi64(r0, _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15), r4);
  return {hn::Vec<DD>{_mm512_shuffle_f64x2(xz01, xz45, 0x88)},  // blocks 0, 2 of each
          hn::Vec<DD>{_mm512_shuffle_f64x2(yw01, yw45, 0x88)},
          hn::Vec<DD>{_mm512_shuffle_f64x2(xz01, xz45, 0xdd)},  // blocks 1, 3 of each
          hn::Vec<DD>{_mm512_shuffle_f64x2(yw01, yw45, 0xdd)},
          hn::Vec<DF>{_mm256_castsi256_ps(_mm512_cvtepi64_epi32(range))},
          hn::Vec<DF>{_mm256_castsi256_ps(_mm512_cvtepi64_epi32(_mm512_srli_epi64(range, 32)))},
          hn::Vec<DI>{_mm512_cvtepi64_epi32(ids)}};
#elif HWY_TARGET == HWY_AVX2
  static_assert(kLanes == 4);
  const __m256d p0 = plane_of(0), p1 = plane_of(1), p2 = plane_of(2), p3 = plane_of(3);
  const __m256d xz01 = _mm256_unpacklo_pd(p0, p1), yw01 = _mm256_unpackhi_pd(p0, p1);
  const __m256d xz23 = _mm256_unpacklo_pd(p2, p3), yw23 = _mm256_unpackhi_pd(p2, p3);
  __m128 r0 = record_of(0), r1 = record_of(1), r2 = record_of(2), r3 = record_of(3);
  _MM_TRANSPOSE4_PS(r0, r1, r2, r3);  // rows: lo, hi, face, -
  return {hn::Vec<DD>{_mm256_permute2f128_pd(xz01, xz23, 0x20)},
          hn::Vec<DD>{_mm256_permute2f128_pd(yw01, yw23, 0x20)},
          hn::Vec<DD>{_mm256_permute2f128_pd(xz01, xz23, 0x31)},
          hn::Vec<DD>{_mm256_permute2f128_pd(yw01, yw23, 0x31)},
          hn::Vec<DF>{r0},
          hn::Vec<DF>{r1},
          hn::Vec<DI>{_mm_castps_si128(r2)}};
#else
  const DL dl;
  const auto i4 = hn::ShiftLeft<2>(hn::PromoteTo(dl, prim));
  const auto i4_32 = hn::ShiftLeft<2>(prim);
  return {hn::GatherIndex(dd, plane, i4),
          hn::GatherIndex(dd, plane + 1, i4),
          hn::GatherIndex(dd, plane + 2, i4),
          hn::GatherIndex(dd, plane + 3, i4),
          hn::GatherIndex(df, bounds, i4_32),
          hn::GatherIndex(df, bounds + 1, i4_32),
          hn::GatherIndex(di, reinterpret_cast<const int32_t*>(bounds) + 2, i4_32)};
#endif
}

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
  const DF df;
  const DI di;
  const int n = int(hn::Lanes(dd));
  const double* plane = &planes.data()->n.x;     // n.x, n.y, n.z, d per primitive
  const float* bounds = &prims.data()->range.x;  // lo, hi, face per 4 lanes of a record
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
    const LaneSources src = load_sources(plane, bounds, safe);
    const auto &nx = src.nx, &ny = src.ny, &nz = src.nz;
    const auto num0 = hn::Sub(src.pd, dot(nx, ny, nz, rays.origin));
    const auto num_x = hn::Neg(dot(nx, ny, nz, rays.origin_x));
    const auto den0 = dot(nx, ny, nz, rays.direction);
    const auto den_x = dot(nx, ny, nz, rays.direction_x);
    const auto px = hn::Add(hn::Set(dd, double(x)), hn::Iota(dd, 0.0));
    const auto q = hn::Div(hn::Add(num0, hn::Mul(num_x, px)), hn::Add(den0, hn::Mul(den_x, px)));
    // Clamped in double, then rounded: the same float as resolve_pixels' clamp of the rounded
    // value (rounding keeps order, and the bounds are floats), without a value beyond the float
    // range to round. Not finite (a ray in or along the plane): the far end.
    const auto lo_d = hn::PromoteTo(dd, src.lo), hi_d = hn::PromoteTo(dd, src.hi);
    const auto kept = hn::IfThenElse(hn::IsFinite(q), hn::Min(hn::Max(q, lo_d), hi_d), hi_d);
    auto d = hn::DemoteTo(df, kept);
    auto id = src.face;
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

// Viewport::depth_of_key of each stored float key that is not `clear`, in its order of operations
// (so bit for bit), +inf for the others; a depth-only frame's row.
size_t DepthOfKeys(const Viewport& vp, const float* key, float clear, size_t n, float* depth) {
  const DD dd;
  const DF df;
  const size_t lanes = hn::Lanes(dd);
  const auto near = hn::Set(dd, vp.near), span = hn::Set(dd, vp.far - vp.near);
  const auto near_far = hn::Set(dd, vp.near * vp.far), far = hn::Set(dd, vp.far);
  const auto one = hn::Set(dd, 1.0);
  const auto inf = hn::Set(df, std::numeric_limits<float>::infinity());
  size_t covered = 0, x = 0;
  for (; x + lanes <= n; x += lanes) {
    const auto stored = hn::LoadU(df, key + x);
    const auto hit = hn::Ne(stored, hn::Set(df, clear));
    covered += hn::CountTrue(df, hit);
    const auto k = hn::PromoteTo(dd, stored);
    hn::Vec<DD> d;
    if (!vp.perspective) {
      d = hn::Add(near, hn::Mul(vp.reversed ? hn::Sub(one, k) : k, span));
    } else {
      const auto ks = hn::Mul(k, span);
      d = hn::Div(near_far, vp.reversed ? hn::Add(near, ks) : hn::Sub(far, ks));
    }
    hn::StoreU(hn::IfThenElse(hit, hn::DemoteTo(df, d), inf), df, depth + x);
  }
  for (; x < n; ++x) {
    const bool hit = key[x] != clear;
    covered += hit;
    depth[x] = hit ? float(vp.depth_of_key(key[x])) : std::numeric_limits<float>::infinity();
  }
  return covered;
}

}  // namespace vsd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsd {

HWY_EXPORT(ResolveRow);
HWY_EXPORT(DepthOfKeys);

size_t depth_of_keys_simd(const Viewport& vp, const float* key, float clear, size_t n,
                          float* depth) {
  return HWY_DYNAMIC_DISPATCH(DepthOfKeys)(vp, key, clear, n, depth);
}

size_t resolve_row_simd(const RowRays& rays, std::span<const WorldPlane> planes,
                        std::span<const ResolvePrimitive> prims, int x0, int x1,
                        const int32_t* winner, int32_t* face, float* depth, bool fill_empty) {
  return HWY_DYNAMIC_DISPATCH(ResolveRow)(rays, planes, prims, x0, x1, winner, face, depth,
                                          fill_empty);
}

}  // namespace vsd
#endif
