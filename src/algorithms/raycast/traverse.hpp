// The ray caster's traversals of a BVH over leaf-ordered primitives (SIMD, in traverse.cpp): the
// nearest hit, any hit and every hit of one ray down the 8-wide tree, and the nearest hits of a
// packet of rays down the binary tree. The scene's tree and every CSG mesh leaf's tree are
// traversed by the same code.
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/raycast/intersect.hpp"
#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"

namespace vsd::raycast {

struct Shapes;  // ray_scene.hpp

// A tree as the traversals read it. Primitive i of a leaf is prims[i]; a primitive other than a
// triangle is tested through `shapes`, which may be null for a tree of triangles alone.
struct PrimTree {
  const bvh::Node* binary = nullptr;    // for packets; root first
  const bvh::WideNode* wide = nullptr;  // for single rays; null for an empty tree
  const Prim* prims = nullptr;
  const Shapes* shapes = nullptr;
};

// Traversal work of one ray.
struct RayCounts {
  uint32_t nodes = 0, tests = 0;
};

constexpr int kPacket = 8;

// Rays traced together (the first `size` lanes), with their hits and counts.
struct Packet {
  Ray ray[kPacket];
  Hit hit[kPacket];
  RayCounts counts[kPacket];
  int size = 0;
};

// One ray from `start` (a reference into the wide tree: the root 0, or a bvh::Entry's): the
// nearest hit with ray.tnear <= t < hit.t, updating hit (any_hit: any such hit, then stop).
// True if it found one; false for an invalid ray or an empty tree.
bool traverse(const PrimTree& tree, const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start,
              bool any_hit);

// Every hit of one ray with ray.tnear <= t < tmax, appended to `out` in no particular order: each
// triangle and polygon hit at most once (so a ray through an edge or a vertex of a consistently
// oriented mesh once in all), a sphere at both roots (once where tangent), a CSG solid at every
// boundary of its result there. ray.tnear may be -inf (the whole line).
void traverse_all(const PrimTree& tree, const Ray& ray, float tmax, std::vector<Hit>& out,
                  RayCounts& counts);

// Up to kPacket rays that share an axis permutation and a culling mode, from node `start` of the
// binary tree, each lane getting bit for bit the hit traverse() finds for its ray alone. Every
// lane's tnear must be >= 0 (the camera's rays: the near plane).
void traverse_packet(const PrimTree& tree, Packet& packet, uint32_t start);

}  // namespace vsd::raycast
