// Constructive solid geometry in the ray caster. This work is based on: S. D. Roth, "Ray Casting
// for Modeling Solids", Computer Graphics and Image Processing 18(2), 1982 — each leaf solid gives
// the intervals of the ray's line that lie inside it, the intervals are combined up the tree by
// each node's operation (union, intersection, difference), and what the ray sees is the first
// boundary of the root's intervals.
//
// Intervals cover the WHOLE line (t from -inf to +inf), so a ray that starts inside a solid (a
// shadow or reflection ray leaving a surface) is classified right. Each interval end carries the
// surface it lies on (the leaf's face, for a mesh the triangle) and whether the result's outward
// normal there is the leaf's inward one (a subtracted solid's surface). Leaves: a sphere by the
// stable quadratic of intersect.hpp; a box by the slab test in the box's own space (the face that
// gives each end); a closed mesh by every crossing of the line with its triangles (its own BVH,
// the watertight test with the tie rule, so an edge or vertex crossing counts once), sorted, a
// crossing entering where the triangle faces the ray, inside where the winding count is > 0. A
// mesh's crossings come from the scene's own traversal in its all-hits mode (traverse.hpp), so a
// line finds exactly the triangles the scene's rays would: no cracks of a test of its own.
//
// Every list is regularised as it is made: intervals of zero length (a tangent line) vanish and
// intervals that touch merge (the shared face of two unioned boxes is no boundary). Bounds at
// exactly the same t are decided together, so where two operands' surfaces coincide bit for bit
// the result changes at most once there.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "algorithms/raycast/intersect.hpp"
#include "algorithms/raycast/ray_space.hpp"
#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"
#include "vsd/scene.hpp"

namespace vsd::raycast {

// Hit::sub of a CSG hit: the surface's index within its solid (leaves in face order: a sphere has
// one surface, a box six, -x +x -y +y -z +z, a mesh one per triangle in its BVH's order), with
// kFlip set where the result's outward normal is the surface's inward one.
constexpr uint32_t kFlip = 0x80000000u;

// Where an inside interval of a line starts or ends.
struct CsgBound {
  double t;
  uint32_t sub;
};

// Every CSG object of a scene, as the ray caster tests them.
class CsgSolids {
 public:
  // Adds the object (its leaves in ray space, the world moved by -shift as RayScene moves it, a
  // mesh leaf's triangles with a BVH of their own); `box` gets a conservative box of the result
  // (union: the union of the operands' boxes, intersection: their intersection, difference: the
  // left one). Returns false and adds nothing when the box is empty (the result is too) or a leaf's
  // world transform is not finite
  // (`skipped` is then set).
  bool add(const Scene& scene, const Object& object, int32_t first_face, const RaySpace& space,
           bvh::Box& box, bool& skipped);
  void clear();
  size_t size() const { return solids_.size(); }

  // The first boundary of the solid's result with ray.tnear <= t < hit.t that culling keeps (an
  // entering one is a front face): hit gets t, `prim` and the surface in `sub`.
  bool intersect(const Ray& ray, uint32_t solid, uint32_t prim, Hit& hit) const;
  // Every boundary of the solid's result with ray.tnear <= t < tmax that culling keeps, appended to
  // `out` in t order as hits on primitive `prim`.
  void intersect_all(const Ray& ray, uint32_t solid, uint32_t prim, float tmax,
                     std::vector<Hit>& out) const;
  // The result's inside intervals along the ray's whole line: start, end, start, end ...
  void intervals(const Ray& ray, uint32_t solid, std::vector<CsgBound>& out) const;
  int32_t face_of(uint32_t solid, uint32_t sub) const;
  // The triangle the surface `sub` is when it lies on a mesh leaf; null on a sphere or a box.
  const Prim* triangle(uint32_t solid, uint32_t sub) const;
  // The result's outward normal (not unit length) at `point` on the surface `sub`.
  glm::dvec3 normal(uint32_t solid, uint32_t sub, const glm::dvec3& point) const;

 private:
  struct Part {  // a tree node; a solid's parts are in pre-order, so children follow parents
    CsgNode::Op op;
    uint32_t left, right;  // operations: indices into parts_
    uint32_t leaf;         // leaves: index into leaves_
    bvh::Box box;          // world space, conservative
  };
  struct Leaf {
    CsgNode::Op kind;
    SpherePrim space;   // rows: world to leaf space; a sphere's centre and radius
    glm::dvec3 lo, hi;  // a box's corners
    uint32_t mesh;      // index into meshes_
    bool mirrored;      // a mesh wound inside out (after its transform): crossings swap
    int32_t face;       // the first face id
    uint32_t surface;   // the first surface within its solid
  };
  struct LeafMesh {  // world-space triangles in BVH leaf order, face = face id
    bvh::WideBvh wide;
    std::vector<Prim> prims;
  };
  struct Solid {
    uint32_t part, parts, leaf, leaves;
    float box[6];  // the root's box, for the slab test of the ray's segment
  };

  struct Scratch;  // per-thread lists, reused from ray to ray
  static Scratch& scratch();

  const Leaf& leaf_of(const Solid& s, uint32_t surface) const;
  // Calls f(t, sub) for the solid's boundaries with ray.tnear <= t < tmax that culling keeps,
  // nearest first, while f returns true.
  template <class F>
  void for_each_boundary(const Ray& ray, uint32_t solid, float tmax, F&& f) const;
  // Leaves the solid's intervals in scratch.lists[0].
  void evaluate(const Ray& ray, const Solid& s, Scratch& scratch) const;
  // The leaf's inside intervals along `line` (tnear = -inf, unculled).
  void leaf_intervals(const Ray& line, const Leaf& leaf, Scratch& scratch,
                      std::vector<CsgBound>& out) const;

  std::vector<Part> parts_;
  std::vector<Leaf> leaves_;
  std::vector<LeafMesh> meshes_;
  std::vector<Solid> solids_;
};

}  // namespace vsd::raycast
