// A bounding volume hierarchy over primitive boxes: binned SAH build, flattened depth-first nodes.
//
// This work is based on: I. Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies",
// IEEE Symposium on Interactive Ray Tracing 2007 — centroid bounds split into equal bins on all
// three axes, the surface area heuristic evaluated at the bin borders, subtrees built in parallel.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "core/huge_pages.hpp"

namespace vsd::bvh {

struct Box {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};
  void grow(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  bool empty() const { return lo.x > hi.x; }
  float half_area() const {
    if (empty()) return 0.0f;
    const glm::vec3 e = hi - lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

// 32 bytes. The left child of an inner node is the next node; `offset` is the right child. A leaf
// (count > 0) holds the primitives [offset, offset + count) of the leaf-ordered primitive array.
// The box is one array (min x, y, z, max x, y, z) so a traversal can pick the near and far slab of
// each axis by index, from the ray's direction signs.
struct alignas(32) Node {
  float box[6];
  uint32_t offset;
  uint16_t count;  // 0: inner node
  uint16_t axis;   // inner node: the split axis (the traversal visits the nearer side first)
  glm::vec3 lo() const { return {box[0], box[1], box[2]}; }
  glm::vec3 hi() const { return {box[3], box[4], box[5]}; }
};
static_assert(sizeof(Node) == 32);

// The SAH's costs: of traversing an inner node, and of testing one primitive.
constexpr float kTraversalCost = 2.0f, kIntersectionCost = 1.0f;

struct BvhStats {
  size_t nodes = 0, leaves = 0, max_depth = 0, max_leaf = 0;
  double sah_cost = 0;  // expected cost of a random ray (kTraversalCost, kIntersectionCost)
  double build_ms = 0;
};

struct Bvh {
  HugeVector<Node> nodes;      // depth first, root first
  HugeVector<uint32_t> order;  // leaf-order position -> input primitive index
  BvhStats stats;
};

constexpr int kBins = 16;
constexpr int kMaxLeafSize = 4;
// Nodes of at most this many primitives sweep the SAH over every split position (centroids
// sorted per axis) instead of binning: exact, and cheaper than 16 bins at that size.
constexpr int kSweepMaxSize = 32;
constexpr int kMaxDepth = 64;  // a traversal stack of this size never overflows

// Builds over `count` primitives, box_of(i) giving primitive i's box (finite, non-empty; called
// once per primitive, from several threads), in parallel with oneTBB. The tree does not depend on
// the number of threads.
Bvh build_bvh(size_t count, const std::function<Box(size_t)>& box_of);

}  // namespace vsd::bvh
