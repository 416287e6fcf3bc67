// The scene as the ray caster sees it: every triangle (and sphere) in one BVH, the primitives
// stored in leaf order next to each other, and the ordered traversal.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "algorithms/raycast/bvh.hpp"
#include "algorithms/raycast/csg.hpp"
#include "algorithms/raycast/intersect.hpp"
#include "core/ray_generator.hpp"
#include "vsd/camera.hpp"
#include "vsd/scene.hpp"

namespace vsd::raycast {

// Traversal work of one ray.
struct RayCounts {
  uint32_t nodes = 0, tests = 0;
};

// The volume swept by a bundle of rays (a tile's pixel-centre rays): four planes, inside where
// dot(normal, p - point) >= 0.
struct Frustum {
  glm::dvec3 point[4], normal[4];
};

// The frustum around the rays origin(a) + t direction(a) for a in the corners, given in order
// around the bundle (each plane holds two neighbouring corner rays).
Frustum make_frustum(const glm::dvec3 (&origin)[4], const glm::dvec3 (&direction)[4]);

constexpr uint32_t kNoNode = 0xffffffffu;

// Pixel-centre rays of a view (core/ray_generator), which are affine in the pixel coordinates: set
// up once, then stepped per pixel, in double, rounded to float for the tests.
class PixelRays {
 public:
  explicit PixelRays(const View& view) {
    const RayGenerator rays(view);
    const PixelRay r00 = rays.at(0.5, 0.5), r10 = rays.at(1.5, 0.5), r01 = rays.at(0.5, 1.5);
    org_ = r00.origin, dir_ = r00.direction;
    ox_ = r10.origin - r00.origin, oy_ = r01.origin - r00.origin;
    dx_ = r10.direction - r00.direction, dy_ = r01.direction - r00.direction;
  }
  // The ray through the centre of pixel (x, y); any real x, y (pixel units, 0 = the first centre).
  glm::dvec3 origin(double x, double y) const { return org_ + ox_ * x + oy_ * y; }
  glm::dvec3 direction(double x, double y) const { return dir_ + dx_ * x + dy_ * y; }
  Ray ray(int x, int y, float tnear, Cull cull) const {
    return make_ray(glm::vec3(origin(x, y)), glm::vec3(direction(x, y)), tnear, cull);
  }

 private:
  glm::dvec3 org_, dir_, ox_, oy_, dx_, dy_;
};

class RayScene {
 public:
  // Triangulates the scene's polygons (core/triangle_scene), adds its spheres and CSG solids (one
  // primitive each), builds the BVH. Triangles, spheres or CSG solids with non-finite coordinates
  // (and spheres with radius <= 0) cannot be hit and are left out; they are counted in skipped().
  void build(const Scene& scene);

  // The nearest hit in [ray.tnear, hit.t) (kAnyHit: any hit there, and stop). Leaves hit.prim as
  // kTriangle when there is none.
  // `start` is the node to begin at: the root, or an entry_node() for a bundle the ray is in.
  template <bool kAnyHit>
  bool intersect(const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start = 0) const;

  // The deepest node whose subtree holds every primitive the frustum can reach (descending while
  // only one child's box meets the frustum), or kNoNode when it reaches none.
  uint32_t entry_node(const Frustum& frustum) const;

  int32_t face_of(const Hit& hit) const {
    const Prim& p = prims_[hit.prim];
    if (p.shape != kTriangle && shape_kind(p.shape) == Shape::kCsg) {
      return csg_.face_of(shape_index(p.shape), hit.sub);
    }
    return p.face;
  }
  // The unit geometric normal at `point` on the primitive `hit` found: a triangle's
  // (b - a) x (c - a), a sphere's outward normal (its object-space normal carried to world space
  // by the inverse transpose), a CSG solid's outward normal there (a subtracted solid's surface
  // turned inside out). Zero for a degenerate triangle.
  glm::dvec3 normal(const Hit& hit, const glm::dvec3& point) const;
  const Prim& prim(uint32_t leaf_index) const { return prims_[leaf_index]; }
  const Bvh& bvh() const { return bvh_; }
  size_t triangles() const { return triangles_; }
  size_t spheres() const { return spheres_.size(); }
  const CsgSolids& csg() const { return csg_; }
  size_t skipped() const { return skipped_; }

 private:
  template <bool kAnyHit, int KX, int KY, int KZ>
  bool traverse(const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start) const;
  // The test of one leaf primitive (leaf-order index i), whatever its kind.
  template <int KX, int KY, int KZ>
  bool intersect_prim(const Ray& ray, const Prim& p, uint32_t i, Hit& hit) const {
    if (p.shape == kTriangle) return intersect_triangle<KX, KY, KZ>(ray, p, i, hit);
    switch (shape_kind(p.shape)) {
      case Shape::kSphere:
        return intersect_sphere(ray, spheres_[shape_index(p.shape)], i, hit);
      case Shape::kCsg:
        return csg_.intersect(ray, shape_index(p.shape), i, hit);
    }
    return false;
  }

  HugeVector<Prim> prims_;  // leaf order
  std::vector<SpherePrim> spheres_;
  CsgSolids csg_;
  Bvh bvh_;
  size_t triangles_ = 0, skipped_ = 0;
};

template <bool kAnyHit>
bool RayScene::intersect(const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start) const {
  if (!ray.valid || start >= bvh_.nodes.size()) return false;
  return with_permutation(ray, [&]<int KX, int KY, int KZ>() {
    return traverse<kAnyHit, KX, KY, KZ>(ray, hit, counts, start);
  });
}

// Ordered traversal: both children's boxes are tested at their parent; when both are hit, the
// nearer (by the ray's direction on the split axis) is visited first and the other is pushed with
// its entry distance, so a popped node farther than the hit found meanwhile is dropped untouched.
template <bool kAnyHit, int KX, int KY, int KZ>
bool RayScene::traverse(const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start) const {
  const Node* nodes = bvh_.nodes.data();
  const Prim* prims = prims_.data();
  const bool neg[3] = {ray.dir.x < 0, ray.dir.y < 0, ray.dir.z < 0};
  struct Entry {
    uint32_t node;
    float t;
  };
  Entry stack[kMaxDepth];
  int sp = 0;
  bool found = false;
  float t_root;
  ++counts.nodes;
  if (!hit_box(nodes[start].box, ray, hit.t, t_root)) return false;
  uint32_t index = start;
  for (;;) {
    const Node& n = nodes[index];
    if (n.count == 0) {
      uint32_t first = index + 1, second = n.offset;
      if (neg[n.axis]) std::swap(first, second);
      float t_first, t_second;
      const bool h_first = hit_box(nodes[first].box, ray, hit.t, t_first);
      const bool h_second = hit_box(nodes[second].box, ray, hit.t, t_second);
      counts.nodes += 2;
      if (h_first) {
        if (h_second) stack[sp++] = {second, t_second};
        index = first;
        continue;
      }
      if (h_second) {
        index = second;
        continue;
      }
    } else {
      counts.tests += n.count;
      for (uint32_t i = n.offset, end = n.offset + n.count; i < end; ++i) {
        if (intersect_prim<KX, KY, KZ>(ray, prims[i], i, hit)) {
          found = true;
          if constexpr (kAnyHit) return true;
        }
      }
    }
    do {
      if (sp == 0) return found;
      --sp;
    } while (stack[sp].t > hit.t);
    index = stack[sp].node;
  }
}

}  // namespace vsd::raycast
