// Visibility queries on a scene, answered by the ray caster's BVH and watertight triangle test
// (see docs/algorithms/raycast.md). Paired as pbrt pairs them: a closest-hit query and a boolean
// one, each also over arrays of rays; and every hit along a ray.
//
// Semantics:
//  - A ray is origin + t * direction for tnear <= t <= tmax (both inclusive); t is in units of the
//    direction's length (no normalising). tnear may be negative, -inf included (the whole line).
//  - A ray through an edge or a vertex shared by faces of a consistently oriented mesh hits exactly
//    one of them (never none, never two); two faces exactly tied in t resolve either way.
//  - No culling: both sides of every face are hit.
//  - Results never depend on the number of threads.
//
// Precision: the tests are the ray caster's, in float on float corners.
//  - The scene's world positions are rounded to float once (as every algorithm sees them), and so
//    are the ray's origin and direction; tnear is rounded down and tmax up, so the bounds stay
//    inclusive. A point is therefore resolved to about 2^-24 of its largest coordinate: 6e-5 at
//    1000, which is what "at the same place" means for a scene far from the origin.
//  - t is computed in float: its error is a few ulps of the coordinates around the hit (relative
//    to the ray's origin), divided by the direction's length; RayHit::t holds that float value.
//  - RayHit::point is on the surface hit, computed in double (a triangle's float corners weighted
//    by the barycentrics; a point projected onto a polygon's plane, a sphere or an infinite
//    plane), not origin + t * direction, which carries the error of t times the ray's length.
//  - line_of_sight ignores surfaces only within the float rounding of its segment's ends (see
//    there), so it scales with the coordinates, not with the segment's length.
//
// Thread safety: a SceneQuery does not change after construction; its const methods may be called
// from any number of threads at once (batches too, inside oneTBB tasks or not).
//
// Errors (vsd::Error): the constructor, for a scene with more polygons, spheres, planes or CSG
// objects than it can index (2^28 of a kind); visible_faces, for an invalid view
// (vsd::validate(View)); a batch, for a non-empty output span whose size is not the number of
// rays, or a negative thread count. Everything else is simply "no hit" (not occluded, no hits):
// a zero or non-finite direction or origin, a NaN bound, tnear > tmax; and a scene primitive with
// non-finite coordinates is never hit.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "vsd/camera.hpp"
#include "vsd/export.hpp"
#include "vsd/scene.hpp"

namespace vsd {

struct Ray {
  glm::dvec3 origin{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};
  double tnear = 0;
  double tmax = std::numeric_limits<double>::infinity();
};

struct RayHit {
  int32_t face = -1;    // -1: no hit
  int32_t object = -1;  // the index in Scene::objects of the object the face belongs to
  double t = std::numeric_limits<double>::infinity();
  glm::dvec3 point{0.0};  // on the surface (see Precision above), within rounding of origin + t dir
  glm::dvec3 normal{0.0};  // unit geometric normal: (b - a) x (c - a) of the triangle hit, the
                           // Newell normal of a polygon (so it faces the viewer of a
                           // counter-clockwise face), outward on a sphere, a plane's own normal,
                           // on a CSG object the result's outward normal
  // (u, v): point = (1 - u - v) a + u b + v c on the triangle hit; (0, 0) on a polygon of more than
  // three corners (which has no two-number barycentrics), a sphere, a plane or a CSG object.
  glm::dvec2 barycentric{0.0};
  bool hit() const { return face >= 0; }
};

// Where a batch of first_hit queries writes, element i for ray i (structure of arrays; name the
// ones wanted: {.face = f, .t = t}). An empty span is neither written nor computed; any other must
// have one element per ray. Without a hit:
// face and object -1, t +inf, point, normal and barycentric 0.
struct RayHitSpans {
  std::span<int32_t> face = {};
  std::span<int32_t> object = {};
  std::span<double> t = {};
  std::span<glm::dvec3> point = {};
  std::span<glm::dvec3> normal = {};
  std::span<glm::dvec2> barycentric = {};
};

struct FaceCount {
  int32_t face;
  uint64_t pixels;
};

class VSD_API SceneQuery {
 public:
  // Builds the BVH (in parallel). The scene may be discarded afterwards.
  explicit SceneQuery(const Scene& scene);
  ~SceneQuery();
  SceneQuery(SceneQuery&&) noexcept;
  SceneQuery& operator=(SceneQuery&&) noexcept;

  // The nearest hit with tnear <= t <= tmax.
  RayHit first_hit(const Ray& ray) const;
  // Whether anything is hit with tnear <= t <= tmax (stops at the first hit found).
  bool occluded(const Ray& ray) const;
  // Every surface crossing with tnear <= t <= tmax, sorted by t (equal t by face id): an edge or a
  // vertex of a consistently oriented mesh counts once (the tie rule above), a sphere twice (once
  // where the ray is tangent), a CSG object at every boundary of its result. `out` is cleared
  // first; its capacity is reused from call to call.
  void all_hits(const Ray& ray, std::vector<RayHit>& out) const;
  // Whether the open segment between p and q is clear. Surfaces within the float rounding of an
  // end (4 ulps of its largest coordinate plus 4 of the segment's, measured along the segment)
  // do not block it, so points on surfaces see each other where the segment leaves the
  // surface steeply; one leaving at a grazing angle a may still meet its own surface up to that
  // distance / sin(a) away. A segment no longer than its ends' rounding, or with an end not
  // finite, is clear (nothing is hit).
  bool line_of_sight(const glm::dvec3& p, const glm::dvec3& q) const;
  // The faces seen through at least one pixel centre of the view (hits between the near and far
  // planes, as `vsd render --algo raycast` sees them), with their pixel counts, by face id.
  // `threads` as for the batches.
  std::vector<FaceCount> visible_faces(const View& view, int threads = 0) const;

  // Batches, in parallel: threads = 0 runs in the caller's oneTBB task arena (every core, unless
  // the caller runs inside an arena of its own); threads = N > 0 in an arena of N workers, which
  // the SceneQuery keeps for later calls with the same N. Element i is what the single query gives
  // for rays[i].
  void first_hit(std::span<const Ray> rays, const RayHitSpans& out, int threads = 0) const;
  void occluded(std::span<const Ray> rays, std::span<uint8_t> out, int threads = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsd
