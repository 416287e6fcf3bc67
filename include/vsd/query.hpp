// Visibility queries on a scene, answered by the ray caster's BVH and watertight triangle test
// (see docs/algorithms/raycast.md). Paired as pbrt pairs them: a closest-hit query and a boolean
// one, each also over arrays of rays.
//
// Semantics:
//  - A ray is origin + t * direction; t is in units of the direction's length (no normalising).
//    Hits count for 0 <= t <= tmax. A zero or non-finite direction hits nothing.
//  - A ray through an edge or a vertex shared by faces of a consistently oriented mesh hits exactly
//    one of them (never none, never two); two faces exactly tied in t resolve either way.
//  - No culling: both sides of every face are hit.
//  - Results never depend on the number of threads.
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
};

struct RayHit {
  int32_t face = -1;  // -1: no hit
  double t = std::numeric_limits<double>::infinity();
  glm::dvec3 point{0.0};   // origin + t * direction
  glm::dvec3 normal{0.0};  // unit geometric normal: (b - a) x (c - a) of the triangle hit, the
                           // Newell normal of a polygon (so it faces the viewer of a
                           // counter-clockwise face), outward on a sphere, a plane's own normal
  // (u, v): point = (1 - u - v) a + u b + v c on the triangle hit; (0, 0) on a polygon of more than
  // three corners (which has no two-number barycentrics), a sphere or a plane.
  glm::dvec2 barycentric{0.0};
  bool hit() const { return face >= 0; }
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

  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  // The nearest hit with 0 <= t <= tmax.
  RayHit first_hit(const Ray& ray, double tmax = kInfinity) const;
  // Whether anything is hit with 0 <= t <= tmax (stops at the first hit found).
  bool occluded(const Ray& ray, double tmax = kInfinity) const;
  // Whether the open segment between p and q is clear: surfaces within 1e-4 of the segment's
  // length of either end do not block it, so points on surfaces can see each other.
  bool line_of_sight(const glm::dvec3& p, const glm::dvec3& q) const;
  // The faces seen through at least one pixel centre of the view (hits between the near and far
  // planes, as `vsd render --algo raycast` sees them), with their pixel counts, by face id.
  std::vector<FaceCount> visible_faces(const View& view, int threads = 0) const;

  // Batch versions, in parallel over `threads` workers (0: every core), results in ray order.
  std::vector<RayHit> first_hit(std::span<const Ray> rays, double tmax = kInfinity,
                                int threads = 0) const;
  std::vector<uint8_t> occluded(std::span<const Ray> rays, double tmax = kInfinity,
                                int threads = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsd
