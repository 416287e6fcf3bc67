// Ray/primitive tests for the ray caster: the watertight ray/triangle test, an analytic sphere test
// and the ray/box slab test of the BVH traversal.
//
// This work is based on: S. Woop, C. Benthin, I. Wald, "Watertight Ray/Triangle Intersection",
// Journal of Computer Graphics Techniques 2(1), 2013 — the ray is translated to the origin, its
// direction permuted so the largest component is z, and the triangle sheared so the ray becomes
// the z axis; the 2-D edge functions then depend on each vertex alone, so triangles sharing an edge
// compute it bit-identically (negated). Edge functions that come out exactly 0 in float are
// recomputed in double (where the products of floats are exact), as the paper does — but edge by
// edge, so an edge's value never depends on its triangle's other edges.
//
// The paper counts a ray exactly on a shared edge as a hit on both triangles. We add a tie rule so
// a ray through a shared edge or vertex of a consistently oriented mesh hits exactly one triangle:
// a zero edge function is decided as if the ray were moved by the infinitesimal (+e, -e^2) in the
// sheared plane (symbolic perturbation: the same for every triangle of one ray, so neighbours on
// either side of an edge always decide oppositely, and a fan around a vertex has exactly one
// winner).
//
// Spheres: the quadratic in the numerically stable form of E. Haines, J. Guenther,
// T. Akenine-Möller, "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems, 2019,
// evaluated in double in the sphere's object space, so any affine transform (non-uniform scaling,
// i.e. ellipsoids, included) is exact.
//
// Slab test: T. Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013 — the far distance is widened by
// 1 + 2 gamma(3) so rounding can never make a box the ray touches look missed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include <glm/glm.hpp>

namespace vsd::raycast {

enum class Cull : int8_t { kNone = 0, kBack = 1, kFront = -1 };

// A ray prepared for the watertight test and the slab test. Built once per ray.
struct Ray {
  glm::vec3 org{0.0f}, dir{0.0f};
  glm::vec3 inv{0.0f};  // 1 / dir, zero components replaced by a huge value of the same sign
  // Per axis, the index of the near and the far slab in a box (min x, y, z, max x, y, z).
  int near[3] = {0, 1, 2}, far[3] = {3, 4, 5};
  int kx = 0, ky = 1, kz = 2;
  float sx = 0, sy = 0, sz = 0;
  float tnear = 0;
  // The sign of Woop's determinant that a front face (counter-clockwise as seen, normal . dir < 0)
  // has; a culled ray keeps only determinants of this sign (kBack) or of the other one (kFront).
  int8_t keep_sign = 0;
  bool valid = false;  // false for a zero or non-finite direction: such a ray hits nothing
};

// Woop's determinant U + V + W is twice the signed area of the triangle projected along the ray
// (with U = Cx By - Cy Bx, ...): positive exactly when the geometric normal (b - a) x (c - a)
// points against the ray, i.e. for a front face.
constexpr int8_t kFrontSign = 1;

inline Ray make_ray(const glm::vec3& org, const glm::vec3& dir, float tnear, Cull cull) {
  Ray r;
  r.org = org;
  r.dir = dir;
  r.tnear = tnear;
  const glm::vec3 a = glm::abs(dir);
  r.valid = std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z) &&
            std::isfinite(org.x) && std::isfinite(org.y) && std::isfinite(org.z) &&
            (a.x > 0 || a.y > 0 || a.z > 0);
  if (!r.valid) return r;
  r.kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  r.kx = (r.kz + 1) % 3;
  r.ky = (r.kx + 1) % 3;
  if (dir[r.kz] < 0) std::swap(r.kx, r.ky);  // keeps the winding
  r.sx = dir[r.kx] / dir[r.kz];
  r.sy = dir[r.ky] / dir[r.kz];
  r.sz = 1.0f / dir[r.kz];
  for (int i = 0; i < 3; ++i) {
    // A zero component would make (bound - origin) * inf a NaN when the origin lies on a slab.
    const float d = std::fabs(dir[i]) > 1e-30f ? dir[i] : std::copysign(1e-30f, dir[i]);
    r.inv[i] = 1.0f / d;
    r.near[i] = r.inv[i] < 0 ? 3 + i : i;
    r.far[i] = r.inv[i] < 0 ? i : 3 + i;
  }
  r.keep_sign = static_cast<int8_t>(static_cast<int>(cull) * kFrontSign);
  return r;
}

// The kinds of primitive other than triangles; each is kept in a side list of its own.
enum class Shape : uint32_t { kSphere = 1, kCsg = 2 };
// A primitive's shape reference: kTriangle, or the kind in the top 4 bits and the index into that
// kind's list below them.
constexpr uint32_t kTriangle = 0xffffffffu;
constexpr uint32_t shape_ref(Shape kind, uint32_t index) {
  return (static_cast<uint32_t>(kind) << 28) | index;
}
constexpr Shape shape_kind(uint32_t ref) { return static_cast<Shape>(ref >> 28); }
constexpr uint32_t shape_index(uint32_t ref) { return ref & 0x0fffffffu; }

// A primitive in leaf order. A triangle keeps its corners exactly as the scene has them (the test
// needs the corners, not edges, for watertightness); another shape only its reference.
struct alignas(16) Prim {
  glm::vec3 a;
  int32_t face;
  glm::vec3 b;
  uint32_t shape;  // kTriangle or shape_ref(kind, index)
  glm::vec3 c;
  uint32_t pad = 0;
};
static_assert(sizeof(Prim) == 48);

// A sphere: world to object transform (rows of a 3x4 affine matrix) and its object-space centre
// and radius.
struct SpherePrim {
  glm::dvec4 row[3];
  glm::dvec3 center;
  double radius;
};

struct Hit {
  float t = std::numeric_limits<float>::infinity();
  uint32_t prim = kTriangle;  // index in leaf order; kTriangle: no hit
  float u = 0, v = 0;         // barycentrics of corners b and c (triangles)
  uint32_t sub = 0;           // CSG: the surface hit within the solid (csg.hpp)
};

namespace detail {

// The tie rule for an edge function that is exactly 0: the edge from p to q, as the triangle runs
// with positive orientation (s = the determinant's sign), against the perturbation (+e, -e^2).
inline bool accept_zero_edge(float px, float py, float qx, float qy, float s) {
  const float ey = s * (qy - py), ex = s * (qx - px);
  return ey > 0 || (ey == 0 && ex > 0);
}

// Edge functions that are exactly 0 in float are recomputed in double, where products of floats
// are exact, so their signs are exact; edges still 0 go to the tie rule. Each edge's value thus
// depends on that edge alone (never on whether another edge of the triangle was 0), so the two
// triangles sharing it always see opposite values. Rare, so kept out of line. False for a miss.
[[gnu::noinline]] inline bool exact_edges(float ax, float ay, float bx, float by, float cx,
                                          float cy, float& u, float& v, float& w) {
  auto exact = [](float e, float p, float q, float r, float t) {
    if (e != 0.0f) return e;
    const double d = double(p) * double(q) - double(r) * double(t);
    const auto f = static_cast<float>(d);  // keeps a nonzero sign from underflowing to 0
    return f == 0.0f && d != 0.0 ? std::copysign(std::numeric_limits<float>::denorm_min(), f) : f;
  };
  u = exact(u, cx, by, cy, bx);
  v = exact(v, ax, cy, ay, cx);
  w = exact(w, bx, ay, by, ax);
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
  if (u + v + w == 0.0f) return false;  // degenerate, or seen exactly edge-on
  const float s = u + v + w > 0 ? 1.0f : -1.0f;
  if (u == 0.0f && !accept_zero_edge(bx, by, cx, cy, s)) return false;
  if (v == 0.0f && !accept_zero_edge(cx, cy, ax, ay, s)) return false;
  if (w == 0.0f && !accept_zero_edge(ax, ay, bx, by, s)) return false;
  return true;
}

}  // namespace detail

// Watertight test with the ray's axis permutation (KX, KY, KZ) fixed at compile time; on a hit
// nearer than hit.t (and not nearer than ray.tnear) updates hit.
template <int KX, int KY, int KZ>
inline bool intersect_triangle(const Ray& ray, const Prim& p, uint32_t index, Hit& hit) {
  const glm::vec3 A = p.a - ray.org, B = p.b - ray.org, C = p.c - ray.org;
  const float ax = A[KX] - ray.sx * A[KZ], ay = A[KY] - ray.sy * A[KZ];
  const float bx = B[KX] - ray.sx * B[KZ], by = B[KY] - ray.sy * B[KZ];
  const float cx = C[KX] - ray.sx * C[KZ], cy = C[KY] - ray.sy * C[KZ];
  float u = cx * by - cy * bx;
  float v = ax * cy - ay * cx;
  float w = bx * ay - by * ax;
  if (u == 0.0f || v == 0.0f || w == 0.0f) {
    if (!detail::exact_edges(ax, ay, bx, by, cx, cy, u, v, w)) return false;
  } else if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) {
    return false;
  }
  const float det = u + v + w;
  if (ray.keep_sign != 0 && (det > 0) != (ray.keep_sign > 0)) return false;
  const float az = ray.sz * A[KZ], bz = ray.sz * B[KZ], cz = ray.sz * C[KZ];
  const float T = u * az + v * bz + w * cz;
  const float rcp = 1.0f / det;
  const float t = T * rcp;
  if (!(t >= ray.tnear && t < hit.t)) return false;
  hit.t = t;
  hit.prim = index;
  hit.u = v * rcp;
  hit.v = w * rcp;
  return true;
}

// Calls f.template operator()<KX, KY, KZ>() for the ray's permutation (one of six).
template <class F>
inline decltype(auto) with_permutation(const Ray& ray, F&& f) {
  switch (ray.kz * 2 + (ray.kx == (ray.kz + 1) % 3 ? 0 : 1)) {
    case 0:
      return f.template operator()<1, 2, 0>();
    case 1:
      return f.template operator()<2, 1, 0>();
    case 2:
      return f.template operator()<2, 0, 1>();
    case 3:
      return f.template operator()<0, 2, 1>();
    case 4:
      return f.template operator()<0, 1, 2>();
    default:
      return f.template operator()<1, 0, 2>();
  }
}

inline bool intersect_triangle(const Ray& ray, const Prim& p, uint32_t index, Hit& hit) {
  return with_permutation(ray, [&]<int KX, int KY, int KZ>() {
    return intersect_triangle<KX, KY, KZ>(ray, p, index, hit);
  });
}

// Where the ray's line meets the sphere, t0 <= t1 (equal for a tangent line); false if it
// misses.
inline bool sphere_roots(const Ray& ray, const SpherePrim& s, double& t0, double& t1) {
  const glm::dvec4 o4(glm::dvec3(ray.org), 1.0), d4(glm::dvec3(ray.dir), 0.0);
  const glm::dvec3 o(glm::dot(s.row[0], o4), glm::dot(s.row[1], o4), glm::dot(s.row[2], o4));
  const glm::dvec3 d(glm::dot(s.row[0], d4), glm::dot(s.row[1], d4), glm::dot(s.row[2], d4));
  const glm::dvec3 f = o - s.center;
  const double a = glm::dot(d, d);
  if (!(a > 0)) return false;
  const double b = -glm::dot(f, d);
  const double c = glm::dot(f, f) - s.radius * s.radius;
  const glm::dvec3 l = f + (b / a) * d;  // the closest point of the line, relative to the centre
  const double disc = s.radius * s.radius - glm::dot(l, l);
  if (disc < 0) return false;
  const double q = b + std::copysign(std::sqrt(a * disc), b);
  t0 = c / q, t1 = q / a;
  if (q == 0) t0 = t1 = 0;  // the line touches the sphere exactly at the ray origin
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

// The nearest root of the sphere in [ray.tnear, hit.t), honouring culling (the entering root is the
// front face).
inline bool intersect_sphere(const Ray& ray, const SpherePrim& s, uint32_t index, Hit& hit) {
  double t0, t1;
  if (!sphere_roots(ray, s, t0, t1)) return false;
  const double roots[2] = {t0, t1};
  for (int i = 0; i < 2; ++i) {
    const int8_t sign = i == 0 ? kFrontSign : static_cast<int8_t>(-kFrontSign);
    if (ray.keep_sign != 0 && sign != ray.keep_sign) continue;
    const auto t = static_cast<float>(roots[i]);
    if (t >= ray.tnear && t < hit.t) {
      hit.t = t;
      hit.prim = index;
      hit.u = hit.v = 0;
      return true;
    }
  }
  return false;
}

// Slab test (Ize 2013): true when the box (min x, y, z, max x, y, z) is entered before tmax and
// left after ray.tnear; `enter` gets the entry distance. The near and far slab of each axis are
// picked by the ray's direction signs (no min/max per axis); the far distance is widened by
// 1 + 2 gamma(3), so rounding never loses a box the ray touches.
inline bool hit_box(const float* box, const Ray& r, float tmax, float& enter) {
  constexpr float kGamma3 = (3.0f * std::numeric_limits<float>::epsilon() * 0.5f) /
                            (1.0f - 3.0f * std::numeric_limits<float>::epsilon() * 0.5f);
  constexpr float kWiden = 1.0f + 2.0f * kGamma3;
  const float nx = (box[r.near[0]] - r.org.x) * r.inv.x, fx = (box[r.far[0]] - r.org.x) * r.inv.x;
  const float ny = (box[r.near[1]] - r.org.y) * r.inv.y, fy = (box[r.far[1]] - r.org.y) * r.inv.y;
  const float nz = (box[r.near[2]] - r.org.z) * r.inv.z, fz = (box[r.far[2]] - r.org.z) * r.inv.z;
  enter = std::max(std::max(nx, ny), std::max(nz, r.tnear));
  const float leave = std::min(std::min(fx, fy), fz) * kWiden;
  return enter <= std::min(leave, tmax);
}

}  // namespace vsd::raycast
