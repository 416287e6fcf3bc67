// Ray/primitive tests for the ray caster: the watertight ray/triangle test and its extension to
// planar polygons, analytic sphere and plane tests, and the ray/box slab test of the BVH traversal.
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
// Planar polygons of more than three corners: the same sheared space and the same edge functions,
// tie rule included, then the point-in-polygon question as a winding number counted by signed
// crossings of a half-line from the ray (K. Hormann, A. Agathos, "The point in polygon problem for
// arbitrary polygons", Computational Geometry 20(3), 2001), every decision taken exactly for the
// perturbed ray (symbolic perturbation in the sense of H. Edelsbrunner, E. P. Mücke, "Simulation of
// Simplicity", ACM TOG 9(1), 1990); t from the polygon's Newell plane in double. Infinite planes:
// t from the plane equation in double.
//
// Spheres: the quadratic in the numerically stable form of E. Haines, J. Guenther,
// T. Akenine-Möller, "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems, 2019,
// evaluated in double in the sphere's object space, so any affine transform (non-uniform scaling,
// i.e. ellipsoids, included) is exact.
//
// Slab test: T. Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013 — the far distance is widened by
// 1 + 2 gamma(3) (1 - 2 gamma(3) when it is negative) so rounding can never make a box the ray
// touches look missed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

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

// Whether a ray can hit anything: a finite origin, and a finite direction that is not zero.
inline bool ray_valid(const glm::vec3& org, const glm::vec3& dir) {
  const glm::vec3 a = glm::abs(dir);
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z) && std::isfinite(org.x) &&
         std::isfinite(org.y) && std::isfinite(org.z) && (a.x > 0 || a.y > 0 || a.z > 0);
}

// The watertight test's axis permutation of a direction: kz its largest component, kx and ky
// the next two, swapped where dir[kz] < 0 (which keeps the winding).
inline void ray_permutation(const glm::vec3& dir, int& kx, int& ky, int& kz) {
  const glm::vec3 a = glm::abs(dir);
  kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  kx = (kz + 1) % 3;
  ky = (kx + 1) % 3;
  if (dir[kz] < 0) std::swap(kx, ky);
}

inline Ray make_ray(const glm::vec3& org, const glm::vec3& dir, float tnear, Cull cull) {
  Ray r;
  r.org = org;
  r.dir = dir;
  r.tnear = tnear;
  r.valid = ray_valid(org, dir);
  if (!r.valid) return r;
  ray_permutation(dir, r.kx, r.ky, r.kz);
  r.sx = dir[r.kx] / dir[r.kz];
  r.sy = dir[r.ky] / dir[r.kz];
  r.sz = 1.0f / dir[r.kz];
  for (int i = 0; i < 3; ++i) {
    // A zero component would make (bound - origin) * inf a NaN when the origin lies on a slab. It
    // becomes a tiny one of the sign the tie rule moves the ray (+e along KX, -e^2 along KY), so a
    // ray exactly on a box side is in the box exactly when the moved ray is: the box of the face
    // the tie rule gives such a ray is never skipped.
    const float zero = i == r.ky ? -1e-30f : 1e-30f;
    const float d = std::fabs(dir[i]) > 1e-30f ? dir[i]
                    : dir[i] == 0.0f           ? zero
                                               : std::copysign(1e-30f, dir[i]);
    r.inv[i] = 1.0f / d;
    r.near[i] = r.inv[i] < 0 ? 3 + i : i;
    r.far[i] = r.inv[i] < 0 ? i : 3 + i;
  }
  r.keep_sign = static_cast<int8_t>(static_cast<int>(cull) * kFrontSign);
  return r;
}

// The kinds of primitive other than triangles; each is kept in a side list of its own.
enum class Shape : uint32_t { kSphere = 1, kPolygon = 2, kPlane = 3, kCsg = 4 };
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
  uint32_t pad;  // no initialiser: prims_.resize leaves the array for the parallel fill to touch
};
static_assert(sizeof(Prim) == 48);

// A sphere: world to object transform (rows of a 3x4 affine matrix) and its object-space centre
// and radius.
struct SpherePrim {
  glm::dvec4 row[3];
  glm::dvec3 center;
  double radius;
};

// A planar polygon of more than three corners: corners [first, first + count) of the RayScene's
// corner array (world space, in the face's order), and its plane, in double: the unit Newell
// normal through the corners' centroid.
struct PolygonPrim {
  uint32_t first, count;
  glm::dvec3 normal, center;
};

// An infinite plane, world space: a point on it and its unit normal, which points to the front.
struct PlanePrim {
  glm::dvec3 point, normal;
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

// The edge function e = p q - r t, given as computed in float, recomputed in double when it is 0.
inline float exact_edge(float e, float p, float q, float r, float t) {
  if (e != 0.0f) return e;
  const double d = double(p) * double(q) - double(r) * double(t);
  const auto f = static_cast<float>(d);  // keeps a nonzero sign from underflowing to 0
  return f == 0.0f && d != 0.0 ? std::copysign(std::numeric_limits<float>::denorm_min(), f) : f;
}

// Edge functions that are exactly 0 in float are recomputed in double, where products of floats
// are exact, so their signs are exact; edges still 0 go to the tie rule. Each edge's value thus
// depends on that edge alone (never on whether another edge of the triangle was 0), so the two
// triangles sharing it always see opposite values. Rare, so kept out of line. False for a miss.
[[gnu::noinline]] inline bool exact_edges(float ax, float ay, float bx, float by, float cx,
                                          float cy, float& u, float& v, float& w) {
  u = exact_edge(u, cx, by, cy, bx);
  v = exact_edge(v, ax, cy, ay, cx);
  w = exact_edge(w, bx, ay, by, ax);
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
  if (u + v + w == 0.0f) return false;  // degenerate, or seen exactly edge-on
  const float s = u + v + w > 0 ? 1.0f : -1.0f;
  if (u == 0.0f && !accept_zero_edge(bx, by, cx, cy, s)) return false;
  if (v == 0.0f && !accept_zero_edge(cx, cy, ax, ay, s)) return false;
  if (w == 0.0f && !accept_zero_edge(ax, ay, bx, by, s)) return false;
  return true;
}

// Whether the edge function qx py - qy px of the edge p -> q is positive for the perturbed ray: the
// float value's sign, else the exact double's, else the tie rule (with s = 1, accept_zero_edge is
// exactly "positive under the perturbation"). Never 0 for an edge of nonzero length.
inline bool edge_positive(float px, float py, float qx, float qy) {
  const float e = exact_edge(qx * py - qy * px, qx, py, qy, px);
  return e != 0.0f ? e > 0 : accept_zero_edge(px, py, qx, qy, 1.0f);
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

// The polygon test: the corners are sheared exactly as intersect_triangle shears a triangle's, and
// the ray is moved by the same infinitesimal (+e, -e^2), so it passes through no corner and along
// no edge. From the moved ray, the half-line to +x at height -e^2 has each corner strictly above it
// (y >= 0) or below it (y < 0), and an edge between the two sides crosses it to the right exactly
// when the edge's perturbed edge function is negative for an upward edge (+1 to the winding
// number) or positive for a downward one (-1). The edge function is the float expression
// intersect_triangle uses for the same two corners, its sign made exact (rounding of a nonzero
// float difference never flips a sign; a 0 is recomputed in double; a 0 there goes to the tie rule)
// — so the winding number is the exact winding number of the perturbed ray about the polygon of
// the sheared float corners, which a neighbour shares bit for bit:
//  - across an edge shared with a neighbour (polygon or triangle), the neighbour computes the same
//    value negated, so the moved ray is on one side of it for both and exactly one of the two
//    (consistently oriented, seen from the same side) claims a ray through the edge;
//  - at a shared vertex, the moved ray lies off the vertex, inside exactly one of the faces around
//    it (where they do not fold over each other as seen);
//  - for a triangle, winding number != 0 means all three perturbed edge functions share a sign,
//    which is what intersect_triangle accepts: a polygon and a triangle agree on any edge or
//    vertex.
// The polygon is hit where its winding number is nonzero (for a simple polygon: inside, convex or
// not). A clockwise winding in the sheared plane (winding number < 0) is a front face, the sign of
// the projected area Woop's determinant gives a triangle; culling uses it, exactly. t comes from
// the Newell plane in double (the same t as Woop's for a triangle, but not the same rounding).
template <int KX, int KY, int KZ>
inline bool intersect_polygon(const Ray& ray, const PolygonPrim& poly, const glm::vec3* corners,
                              uint32_t index, Hit& hit) {
  const glm::vec3* c = corners + poly.first;
  const auto shear = [&](const glm::vec3& p, float& x, float& y) {
    const glm::vec3 A = p - ray.org;
    x = A[KX] - ray.sx * A[KZ];
    y = A[KY] - ray.sy * A[KZ];
  };
  float px, py;
  shear(c[poly.count - 1], px, py);
  int winding = 0;
  for (uint32_t i = 0; i < poly.count; ++i) {
    float qx, qy;
    shear(c[i], qx, qy);
    const bool p_above = py >= 0, q_above = qy >= 0;
    if (p_above != q_above) {
      const bool positive = detail::edge_positive(px, py, qx, qy);
      if (q_above && !positive) ++winding;
      if (!q_above && positive) --winding;
    }
    px = qx;
    py = qy;
  }
  if (winding == 0) return false;
  if (ray.keep_sign != 0 && (winding < 0) != (ray.keep_sign > 0)) return false;
  const glm::dvec3 o(ray.org), d(ray.dir);
  const auto t =
      static_cast<float>(glm::dot(poly.normal, poly.center - o) / glm::dot(poly.normal, d));
  if (!(t >= ray.tnear && t < hit.t)) return false;
  hit.t = t;
  hit.prim = index;
  hit.u = hit.v = 0;
  return true;
}

// An infinite plane: the ray meets it once unless parallel (then t is infinite or NaN: a miss, also
// for a ray whose tnear is -inf). The front (normal . dir < 0) counts as a front face for culling.
inline bool intersect_plane(const Ray& ray, const PlanePrim& plane, uint32_t index, Hit& hit) {
  const double dn = glm::dot(plane.normal, glm::dvec3(ray.dir));
  if (ray.keep_sign != 0 && (dn < 0) != (ray.keep_sign > 0)) return false;
  const auto t = static_cast<float>(glm::dot(plane.normal, plane.point - glm::dvec3(ray.org)) / dn);
  if (!(t >= ray.tnear && t < hit.t) || std::isinf(t)) return false;
  hit.t = t;
  hit.prim = index;
  hit.u = hit.v = 0;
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

inline bool intersect_polygon(const Ray& ray, const PolygonPrim& poly, const glm::vec3* corners,
                              uint32_t index, Hit& hit) {
  return with_permutation(ray, [&]<int KX, int KY, int KZ>() {
    return intersect_polygon<KX, KY, KZ>(ray, poly, corners, index, hit);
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

// Both roots of the sphere in [ray.tnear, tmax), appended to `out` (one where the line is
// tangent), honouring culling as intersect_sphere does.
inline void intersect_sphere_all(const Ray& ray, const SpherePrim& s, uint32_t index, float tmax,
                                 std::vector<Hit>& out) {
  double t0, t1;
  if (!sphere_roots(ray, s, t0, t1)) return;
  const double roots[2] = {t0, t1};
  for (int i = 0; i < (t0 < t1 ? 2 : 1); ++i) {
    const int8_t sign = i == 0 ? kFrontSign : static_cast<int8_t>(-kFrontSign);
    if (ray.keep_sign != 0 && sign != ray.keep_sign) continue;
    const auto t = static_cast<float>(roots[i]);
    if (t >= ray.tnear && t < tmax) out.push_back({t, index, 0, 0, 0});
  }
}

// Ize (2013) widens the far distance of every slab test (hit_box and the SIMD traversals) by the
// factor 1 + 2 gamma(3), so rounding never loses a box the ray touches. That is for a far
// distance >= 0; a negative one (a box behind the origin, which a ray with tnear < 0 can still
// reach: a whole line has tnear = -inf) is widened towards +inf too, by 1 - 2 gamma(3).
constexpr float kGamma3 = (3.0f * std::numeric_limits<float>::epsilon() * 0.5f) /
                          (1.0f - 3.0f * std::numeric_limits<float>::epsilon() * 0.5f);
constexpr float kSlabWiden = 1.0f + 2.0f * kGamma3;
constexpr float kSlabWidenNegative = 1.0f - 2.0f * kGamma3;

// The far distance `leave` widened towards +inf, whatever its sign.
inline float widen_far(float leave) {
  return std::max(leave * kSlabWiden, leave * kSlabWidenNegative);
}

// Slab test (Ize 2013): true when the box (min x, y, z, max x, y, z) is entered before tmax and
// left after ray.tnear; `enter` gets the entry distance. The near and far slab of each axis are
// picked by the ray's direction signs (no min/max per axis); the far distance is widened
// (widen_far), so rounding never loses a box the ray touches.
inline bool hit_box(const float* box, const Ray& r, float tmax, float& enter) {
  const float nx = (box[r.near[0]] - r.org.x) * r.inv.x, fx = (box[r.far[0]] - r.org.x) * r.inv.x;
  const float ny = (box[r.near[1]] - r.org.y) * r.inv.y, fy = (box[r.far[1]] - r.org.y) * r.inv.y;
  const float nz = (box[r.near[2]] - r.org.z) * r.inv.z, fz = (box[r.far[2]] - r.org.z) * r.inv.z;
  enter = std::max(std::max(nx, ny), std::max(nz, r.tnear));
  const float leave = widen_far(std::min(std::min(fx, fy), fz));
  return enter <= std::min(leave, tmax);
}

}  // namespace vsd::raycast
