// An 8-wide BVH for the traversal, collapsed from the binary SAH tree: each node holds the boxes of
// up to eight children side by side (structure of arrays), so one SIMD pass tests all of them.
//
// This work is based on: H. Dammertz, J. Hanika, A. Keller, "Shallow Bounding Volume Hierarchies
// for Fast SIMD Ray Tracing of Incoherent Rays", EGSR 2008, and I. Wald, C. Benthin, S. Boulos,
// "Getting Rid of Packets — Efficient SIMD Single-Ray Traversal using Multi-branching BVHs", IEEE
// RT 2008: a binary tree is collapsed by repeatedly opening the child of largest surface area, and
// one ray is tested against all children of a node at once.
#pragma once

#include <cstdint>

#include "bvh/bvh.hpp"
#include "core/huge_pages.hpp"

namespace vsd::bvh {

constexpr int kWidth = 8;

// A child reference: an inner node's index, or a leaf (kLeafBit) holding the primitives
// [first, first + count) of the leaf-ordered primitive array, first in bits 4..30, count in 0..3.
constexpr uint32_t kLeafBit = 0x80000000u;
constexpr uint32_t kEmptyRef = 0xffffffffu;  // an unused child slot; also "no node"
constexpr uint32_t kMaxLeafFirst = (kLeafBit >> 4) - 2;
static_assert(kMaxLeafSize <= 15);

constexpr bool is_leaf(uint32_t ref) { return (ref & kLeafBit) != 0; }
constexpr uint32_t leaf_ref(uint32_t first, uint32_t count) {
  return kLeafBit | (first << 4) | count;
}
constexpr uint32_t leaf_first(uint32_t ref) { return (ref & ~kLeafBit) >> 4; }
constexpr uint32_t leaf_count(uint32_t ref) { return ref & 15u; }

// 256 bytes, four cache lines. box[s][i] is slab s (min x, y, z, max x, y, z) of child i, so a ray
// picks its near and far slab of each axis by index from its direction signs, as Node does. An
// unused slot has the empty box (+inf, -inf), which no ray enters.
struct alignas(64) WideNode {
  float box[6][kWidth];
  uint32_t child[kWidth];
  uint32_t pad[kWidth];
};
static_assert(sizeof(WideNode) == 256);

struct WideBvh {
  HugeVector<WideNode> nodes;  // root first; empty for an empty tree
  Box root_box;
  double collapse_ms = 0;
};

constexpr uint32_t kNoNode = kEmptyRef;

// Where a bundle of rays begins its descent in each tree: a node of the wide tree (or kNoNode:
// none of its rays can enter a box) and a node of the binary tree. The roots by default.
struct Entry {
  uint32_t wide = 0, binary = 0;
};

// Collapses `bvh` (leaf offsets and counts kept: the primitive array's order does not change). A
// binary root that is a leaf becomes a root with one child.
WideBvh collapse(const Bvh& bvh);

}  // namespace vsd::bvh
