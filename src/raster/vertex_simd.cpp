// See raster/vertex_simd.hpp. Compiled, like the whole project, without floating-point
// contraction: every product and sum here is project_vertex's (glm's matrix product and dot,
// to_screen and Viewport::depth_of), in its order.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/vertex_simd.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target

#include <hwy/highway.h>

#include <cstddef>

#include "raster/vertex_simd.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DD = hn::ScalableTag<double>;
using DL = hn::Rebind<int64_t, DD>;
using DF = hn::Rebind<float, DD>;
using DI = hn::Rebind<int32_t, DD>;
using DB = hn::Rebind<uint8_t, DD>;

// triangle_setup.cpp's round_to_int, lane by lane: clamped to +-2^62 (NaN to 0), then rounded
// half away from zero.
HWY_INLINE hn::Vec<DL> round_to_int(hn::Vec<DD> v) {
  const DD dd;
  const DL dl;
  const auto limit = hn::Set(dd, 0x1p62), low = hn::Set(dd, -0x1p62);
  const auto zero = hn::Zero(dd), half = hn::Set(dd, 0.5);
  v = hn::IfThenElse(hn::Ge(v, low), hn::IfThenElse(hn::Lt(limit, v), limit, v),
                     hn::IfThenElse(hn::Lt(v, low), low, zero));
  const auto up = hn::ConvertTo(dl, hn::Add(v, half));
  const auto down = hn::Neg(hn::ConvertTo(dl, hn::Sub(half, v)));
  return hn::IfThenElse(hn::RebindMask(dl, hn::Ge(v, zero)), up, down);
}

void ProjectVertices(const Viewport& vp, const glm::dmat4& mvp,
                     std::span<const glm::vec3> positions, glm::dvec4* clip, uint8_t* code,
                     ScreenVertex* screen) {
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float) && sizeof(glm::dvec4) == 4 * sizeof(double));
  static_assert(sizeof(ScreenVertex) == 3 * sizeof(int64_t) && offsetof(ScreenVertex, z) == 8);
  const DD dd;
  const DL dl;
  const DF df;
  const DI di;
  const DB db;
  const size_t n = hn::Lanes(dd);
  const auto zero = hn::Zero(dd), half = hn::Set(dd, 0.5), one = hn::Set(dd, 1.0);
  const auto subpixel = hn::Set(dd, double(kSubpixel));
  const auto width = hn::Set(dd, double(vp.width)), height = hn::Set(dd, double(vp.height));
  const auto near = hn::Set(dd, vp.near), far = hn::Set(dd, vp.far),
             depth = hn::Set(dd, vp.far - vp.near), far_near = hn::Set(dd, vp.far + vp.near);
  size_t i = 0;
  for (; i + n <= positions.size(); i += n) {
    hn::Vec<DF> fx, fy, fz;
    hn::LoadInterleaved3(df, &positions[i].x, fx, fy, fz);
    const auto x = hn::PromoteTo(dd, fx), y = hn::PromoteTo(dd, fy), z = hn::PromoteTo(dd, fz);
    // glm's matrix times (x, y, z, 1): (m0 x + m1 y) + (m2 z + m3 1), column k of each.
    hn::Vec<DD> c[4];
    for (int k = 0; k < 4; ++k) {
      const auto m = [&](int column) { return hn::Set(dd, mvp[column][k]); };
      c[k] = hn::Add(hn::Add(hn::Mul(m(0), x), hn::Mul(m(1), y)),
                     hn::Add(hn::Mul(m(2), z), hn::Mul(m(3), one)));
    }
    if (clip) hn::StoreInterleaved4(c[0], c[1], c[2], c[3], dd, &clip[i].x);
    // outcode: bit p where glm's dot(plane p, clip) = (a x + b y) + (c z + d w) is negative.
    auto bits = zero;
    for (size_t p = 0; p < vp.planes.size(); ++p) {
      const glm::dvec4& pl = vp.planes[p];
      const auto dot =
          hn::Add(hn::Add(hn::Mul(hn::Set(dd, pl.x), c[0]), hn::Mul(hn::Set(dd, pl.y), c[1])),
                  hn::Add(hn::Mul(hn::Set(dd, pl.z), c[2]), hn::Mul(hn::Set(dd, pl.w), c[3])));
      bits = hn::Add(bits, hn::IfThenElseZero(hn::Lt(dot, zero), hn::Set(dd, double(1u << p))));
    }
    hn::StoreU(hn::DemoteTo(db, hn::DemoteTo(di, bits)), db, code + i);
    // to_screen.
    const auto inv_w = hn::Div(one, c[3]);
    const auto sx = hn::Mul(hn::Add(hn::Mul(hn::Mul(c[0], inv_w), half), half), width);
    const auto sy = hn::Mul(hn::Sub(half, hn::Mul(hn::Mul(c[1], inv_w), half)), height);
    const auto zw = hn::Mul(hn::Mul(c[2], inv_w), half);
    auto key = !vp.reversed     ? hn::Add(zw, half)
               : vp.perspective ? hn::Div(hn::Mul(near, hn::Sub(far, c[3])), hn::Mul(depth, c[3]))
                                : hn::Sub(half, zw);
    key = hn::IfThenElse(hn::Lt(key, zero), zero, hn::IfThenElse(hn::Lt(one, key), one, key));
    // Viewport::depth_of.
    const auto view_depth =
        vp.perspective ? c[3] : hn::Mul(half, hn::Add(hn::Mul(c[2], depth), far_near));
    // x and y (within 32 bits inside the guard band) packed into one 64-bit lane, x below.
    const auto xy =
        hn::Or(hn::And(round_to_int(hn::Mul(sx, subpixel)), hn::Set(dl, int64_t{0xffffffff})),
               hn::ShiftLeft<32>(round_to_int(hn::Mul(sy, subpixel))));
    hn::StoreInterleaved3(xy, hn::BitCast(dl, key), hn::BitCast(dl, view_depth), dl,
                          reinterpret_cast<int64_t*>(&screen[i]));
  }
  for (; i < positions.size(); ++i) {
    glm::dvec4 c;
    project_vertex(vp, mvp, positions[i], clip ? clip[i] : c, code[i], screen[i]);
  }
}

}  // namespace vsd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsd {

HWY_EXPORT(ProjectVertices);

void project_vertices_simd(const Viewport& vp, const glm::dmat4& mvp,
                           std::span<const glm::vec3> positions, glm::dvec4* clip, uint8_t* code,
                           ScreenVertex* screen) {
  HWY_DYNAMIC_DISPATCH(ProjectVertices)(vp, mvp, positions, clip, code, screen);
}

}  // namespace vsd
#endif
