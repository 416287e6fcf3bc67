// The scene as the ray caster sees it: every triangle, planar polygon and sphere in one BVH, the
// primitives stored in leaf order next to each other (the traversal is in traverse.hpp); infinite
// planes, which no finite box holds, in a short list every ray tests besides the BVH.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "algorithms/raycast/csg.hpp"
#include "algorithms/raycast/intersect.hpp"
#include "algorithms/raycast/ray_space.hpp"
#include "algorithms/raycast/traverse.hpp"
#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"
#include "core/ray_generator.hpp"
#include "vsd/camera.hpp"
#include "vsd/scene.hpp"

namespace vsd::raycast {

// Pixel-centre rays of a view (core/ray_generator), which are affine in the pixel coordinates: set
// up once, then stepped per pixel, in double, rounded to float for the tests; origins in the ray
// space of a RayScene (RaySpace: their t is view-axis depth times the space's scale).
class PixelRays {
 public:
  // origin(x, y) = org + ox x + oy y, direction(x, y) = dir + dx x + dy y, evaluated in that order.
  struct Steps {
    glm::dvec3 org, dir, ox, oy, dx, dy;
  };

  PixelRays(const View& view, const RaySpace& space) {
    const RayGenerator rays(view);
    const PixelRay r00 = rays.at(0.5, 0.5), r10 = rays.at(1.5, 0.5), r01 = rays.at(0.5, 1.5);
    s_.org = space.to_ray(r00.origin), s_.dir = r00.direction;
    s_.ox = (r10.origin - r00.origin) * space.scale,
    s_.oy = (r01.origin - r00.origin) * space.scale;
    s_.dx = r10.direction - r00.direction, s_.dy = r01.direction - r00.direction;
  }
  // The ray through the centre of pixel (x, y); any real x, y (pixel units, 0 = the first centre).
  glm::dvec3 origin(double x, double y) const { return s_.org + s_.ox * x + s_.oy * y; }
  glm::dvec3 direction(double x, double y) const { return s_.dir + s_.dx * x + s_.dy * y; }
  Ray ray(int x, int y, float tnear, Cull cull) const {
    return make_ray(glm::vec3(origin(x, y)), glm::vec3(direction(x, y)), tnear, cull);
  }
  const Steps& steps() const { return s_; }

 private:
  Steps s_;
};

// A polygon is one primitive when it is planar: no corner farther from its Newell plane than
// kPlanarity x its radius (the largest distance of a corner from the centroid) plus kRounding x its
// largest coordinate (what rounding to float can move a corner), and not degenerate: a Newell
// normal longer than kDegenerate x radius^2 (as the loaders' degenerate-face count measures it).
constexpr double kPlanarity = 1e-6;
constexpr double kRounding = 0x1p-22;  // 4 half-ulps of float
constexpr double kDegenerate = 1e-12;
// ... and has at most this many corners: a ray that meets a polygon's box tests every corner, so a
// face of 10^5 corners filling the picture took minutes; larger ones become triangles.
constexpr size_t kMaxPolygonPrimCorners = 64;

// The plane of a polygon with these corners (count, first left 0) when it is planar and not
// degenerate by the rule above; nullopt otherwise (non-finite corners too).
std::optional<PolygonPrim> polygon_plane(std::span<const glm::vec3> corners);

// The primitives other than triangles, each kind in a list of its own that Prim::shape indexes.
struct Shapes {
  std::vector<PolygonPrim> polygons;
  HugeVector<glm::vec3> corners;  // the polygons' corners
  std::vector<SpherePrim> spheres;
  CsgSolids csg;

  // The test of primitive p (leaf-order index i), which is not a triangle.
  template <int KX, int KY, int KZ>
  bool intersect(const Ray& ray, const Prim& p, uint32_t i, Hit& hit) const {
    switch (shape_kind(p.shape)) {
      case Shape::kSphere:
        return intersect_sphere(ray, spheres[shape_index(p.shape)], i, hit);
      case Shape::kPolygon:
        return intersect_polygon<KX, KY, KZ>(ray, polygons[shape_index(p.shape)], corners.data(), i,
                                             hit);
      case Shape::kCsg:
        return csg.intersect(ray, shape_index(p.shape), i, hit);
      case Shape::kPlane:  // never in a leaf: RayScene tests the planes beside the BVH
        break;
    }
    return false;
  }

  // Every hit of primitive p (not a triangle) with ray.tnear <= t < tmax, appended to `out`.
  template <int KX, int KY, int KZ>
  void intersect_all(const Ray& ray, const Prim& p, uint32_t i, float tmax,
                     std::vector<Hit>& out) const {
    switch (shape_kind(p.shape)) {
      case Shape::kSphere:
        return intersect_sphere_all(ray, spheres[shape_index(p.shape)], i, tmax, out);
      case Shape::kPolygon: {
        Hit h;
        h.t = tmax;
        if (intersect_polygon<KX, KY, KZ>(ray, polygons[shape_index(p.shape)], corners.data(), i,
                                          h)) {
          out.push_back(h);
        }
        return;
      }
      case Shape::kCsg:
        return csg.intersect_all(ray, shape_index(p.shape), i, tmax, out);
      case Shape::kPlane:
        break;
    }
  }
};

// The test of leaf primitive i of the tree, whatever its kind.
template <int KX, int KY, int KZ>
inline bool intersect_prim(const PrimTree& tree, const Ray& ray, uint32_t i, Hit& hit) {
  const Prim& p = tree.prims[i];
  if (p.shape == kTriangle) return intersect_triangle<KX, KY, KZ>(ray, p, i, hit);
  return tree.shapes->intersect<KX, KY, KZ>(ray, p, i, hit);
}

// Where a ray hit, for rays that leave the surface there: the point on the surface in double, a
// bound per coordinate on how far from it the tests may find that surface (the point's own error
// and the rounding of the test itself, which pbrt's tests take care of by rejecting t below
// their error bound, and ours do not), and the unit geometric normal (RayScene::normal).
struct SurfacePoint {
  glm::dvec3 point, error, normal;
};

// The origin of a ray leaving `s` in direction w (M. Pharr, W. Jakob, G. Humphreys, "Physically
// Based Rendering", 4th ed., 2023, section 6.8.6; C. Waechter, N. Binder, "A Fast and Robust
// Method for Avoiding Self-Intersection", Ray Tracing Gems, 2019): the point moved along the
// normal, to w's side, by its error bound projected on the normal, then rounded to float away
// from the surface coordinate by coordinate, so the float origin is never back inside the bound.
// Where the bound is 0 (a surface in an axis plane through 0, computed exactly) the origin stays
// on the surface, which its tests then meet at t = 0 exactly: rays leaving a surface count hits
// from t > 0.
glm::vec3 offset_origin(const SurfacePoint& s, const glm::dvec3& w);

// The ray caster works in a ray space (ray_space.hpp): the world moved and scaled exactly, so it
// sees the corners every algorithm sees (core/flat_scene) at the precision of the scene's own
// size, not of its distance from the world's origin, and with products inside float's range at
// any scale. Rays go in, and points and distances come out, through space().
class RayScene {
 public:
  // Takes the flattened scene's triangles as they are, each planar polygon of 4 to
  // kMaxPolygonPrimCorners corners as one primitive, and triangulates the other polygons
  // (polygon_plane() and the corner count say which) as
  // core/triangle_scene does; adds its spheres and CSG solids (one primitive each), builds the
  // BVH; keeps its planes apart. Primitives with non-finite coordinates (and spheres with radius
  // <= 0, planes with a zero normal) cannot be hit and are left out; they are counted in
  // skipped().
  void build(const Scene& scene);
  const RaySpace& space() const { return space_; }

  // The nearest hit in [ray.tnear, hit.t) (kAnyHit: any hit there, and stop). Leaves hit.prim as
  // kTriangle when there is none.
  // `start` is the node to begin at: the root (0), or a tile_entry() for a bundle the ray is
  // in (bvh::kNoNode: none; the planes are tested all the same).
  template <bool kAnyHit>
  bool intersect(const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start = 0) const {
    if (!ray.valid) return false;
    const bool on_plane = !planes_.empty() && intersect_planes<kAnyHit>(ray, hit, counts);
    if ((kAnyHit && on_plane) || wide_.nodes.empty() || start == bvh::kNoNode) return on_plane;
    return traverse(tree(), ray, hit, counts, start, kAnyHit) || on_plane;
  }

  // Many rays that do not go together, each as intersect<false> (any_hit: intersect<true>)
  // finds it, starting at the root: the nearest (any) hit in [tnear, hits[i].t) into hits[i].
  // On a tree and primitives of more than kInterleaveBytes their walks down the tree are
  // interleaved (traverse_many), which hides one ray's cache misses behind the others' work
  // (random rays in the 3.2-million-triangle city: 1.7-2x as fast); on smaller ones, which the
  // caches hold, that gains nothing and the rays go one by one. A ray whose any-hit is an
  // infinite plane is marked invalid in `rays` (which is why they are not const) and not
  // traversed.
  static constexpr size_t kInterleaveBytes = size_t(32) << 20;
  void intersect_many(std::span<Ray> rays, std::span<Hit> hits, bool any_hit) const;

  // Up to kPacket rays at once (packet.size, in the first lanes), each as intersect<false> would
  // find it: the nearest hit in [tnear, hit.t). Rays that share a direction permutation and a
  // culling mode (a block of pixel-centre rays nearly always does) go down the binary tree
  // together, eight box or triangle tests in one SIMD pass; otherwise each ray goes alone. False
  // when they went alone.
  bool intersect(Packet& packet, const bvh::Entry& start) const;
  // The same for a packet made ready (pixel_packet): its rays always go down together.
  void intersect(PacketRays& packet, const bvh::Entry& start) const;
  // The same for several such packets of one axis permutation, their walks interleaved.
  void intersect(std::span<PacketRays* const> packets, const bvh::Entry& start) const;
  // Whether the packet's rays are close enough to go down the tree together faster than one at a
  // time: valid, tnear >= 0, directions within about 2.5 degrees of the first's (cosine >=
  // kCoherentCos) and origins within coherent_spread() of each other, so that their frustum
  // stays tight.
  static constexpr double kCoherentCos = 0.999;
  bool coherent(const Packet& packet) const;
  // 1/64 of the scene's extent (the diagonal of its box), in the ray space.
  double coherent_spread() const {
    return glm::length(glm::dvec3(wide_.root_box.hi) - glm::dvec3(wide_.root_box.lo)) / 64;
  }
  // Any hit of each of the packet's rays, as intersect<true> finds it (packet.hit[l].prim is not
  // kTriangle for a ray with one), when they can go down the wide tree together: valid rays with
  // one axis permutation, culling mode and sign per direction component, tnear >= 0, and no
  // infinite planes in the scene. False (nothing done) otherwise.
  bool occluded(Packet& packet) const;

  // Every hit with ray.tnear <= t < tmax (traverse_all's, and the planes'), appended to `out` in
  // no particular order.
  void intersect_all(const Ray& ray, float tmax, std::vector<Hit>& out, RayCounts& counts) const;

  int32_t face_of(const Hit& hit) const {
    const Prim& p = prims_[hit.prim];
    if (p.shape != kTriangle && shape_kind(p.shape) == Shape::kCsg) {
      return shapes_.csg.face_of(shape_index(p.shape), hit.sub);
    }
    return p.face;
  }
  // The index in Scene::objects of the object face id `face` belongs to.
  int32_t object_of(int32_t face) const {
    const auto it = std::upper_bound(first_face_.begin(), first_face_.end(), face);
    return int32_t(it - first_face_.begin()) - 1;
  }
  // The unit geometric normal at `point` on the primitive `hit` found: a triangle's
  // (b - a) x (c - a), a polygon's Newell normal, a sphere's outward normal (its object-space
  // normal carried to world space by the inverse transpose), a plane's normal, a CSG solid's
  // outward normal there (a subtracted solid's surface turned inside out). Zero for a degenerate
  // triangle.
  glm::dvec3 normal(const Hit& hit, const glm::dvec3& point) const;
  // The surface point of `hit`, found by `ray`. On a triangle the corners weighted by the
  // barycentrics, in double, and a bound of gamma(16) x the sum of the corners' distances from it
  // in every coordinate (the watertight test's rounding grows with the corners' coordinates
  // relative to the ray's origin, in the ray's sheared frame). Elsewhere the tests are in double
  // and the bound is pbrt's for a computed point, gamma(7) |p|: on a polygon or a plane the point
  // at t projected onto the plane, on a sphere the point at the double root, on a CSG solid the
  // point at t (its bound adding the rounding of t to float, and on a mesh leaf the triangle's).
  // Every bound scales with the coordinates, so offsets do not depend on the scene's scale.
  SurfacePoint surface_point(const Ray& ray, const Hit& hit) const;
  const Prim& prim(uint32_t leaf_index) const { return prims_[leaf_index]; }
  const bvh::Bvh& bvh() const { return bvh_; }
  const bvh::WideBvh& wide_bvh() const { return wide_; }
  const Prim* prims() const { return prims_.data(); }
  // The trees and primitives, as the traversals read them.
  PrimTree tree() const {
    return {bvh_.nodes.data(), wide_.nodes.empty() ? nullptr : wide_.nodes.data(), prims_.data(),
            &shapes_};
  }
  size_t triangles() const { return triangles_; }
  size_t polygons() const { return shapes_.polygons.size(); }
  size_t spheres() const { return shapes_.spheres.size(); }
  size_t planes() const { return planes_.size(); }
  const CsgSolids& csg() const { return shapes_.csg; }
  size_t skipped() const { return skipped_; }

 private:
  // The planes, for one ray: before the traversal, since a hit there shortens it (a ground plane
  // hides all below it).
  template <bool kAnyHit>
  bool intersect_planes(const Ray& ray, Hit& hit, RayCounts& counts) const {
    bool found = false;
    counts.tests += uint32_t(planes_.size());
    for (uint32_t k = 0; k < planes_.size(); ++k) {
      if (intersect_plane(ray, planes_[k], planes_begin_ + k, hit)) {
        found = true;
        if constexpr (kAnyHit) return true;
      }
    }
    return found;
  }

  HugeVector<Prim> prims_;  // leaf order, then the planes (from index planes_begin_)
  Shapes shapes_;
  std::vector<PlanePrim> planes_;
  uint32_t planes_begin_ = 0;
  bvh::Bvh bvh_;
  bvh::WideBvh wide_;
  std::vector<int32_t> first_face_;  // per object, Scene::first_face_ids()
  RaySpace space_;
  size_t triangles_ = 0, skipped_ = 0;
  bool interleave_ = false;  // intersect_many's choice
};

}  // namespace vsd::raycast
