// Front-to-back walks of the binary tree without rays: nodes in order of their boxes' distance
// from an eye point, or along a view direction, a visitor deciding at each node whether to go
// below it. For algorithms that consume the scene nearest first and stop where the rest is hidden
// (N. Greene, M. Kass, G. Miller, "Hierarchical Z-Buffer Visibility", SIGGRAPH 1993: boxes
// tested front to back against a z-pyramid, occluded subtrees culled; hidden-line elimination;
// queries by distance).
//
// The walk is best first (a heap on the key), so the order is global, not only among siblings: a
// node is visited after every node of smaller key that is not below a pruned one, even in another
// subtree (BVH boxes overlap, so a depth-first walk with sorted children would not be).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "bvh/bvh.hpp"

namespace vsd::bvh {

// Keys for walk_front_to_back. A key never decreases from a node to its children (a child's box
// lies inside its parent's; the key is monotonic in the box's bounds, and so is its rounding).

// The squared distance from `eye` to the nearest point of the box (0 for a box around the eye).
struct FromPoint {
  glm::dvec3 eye;
  double operator()(const Node& n) const {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = std::max({double(n.box[k]) - eye[k], eye[k] - double(n.box[3 + k]), 0.0});
      d2 += d * d;
    }
    return d2;
  }
};

// The least dot(p - origin, direction) over the box's points p (its nearest corner along
// `direction`): view-axis depth for a direction of unit length, negative behind the origin.
struct AlongDirection {
  glm::dvec3 origin, direction;
  double operator()(const Node& n) const {
    double t = 0;
    for (int k = 0; k < 3; ++k) {
      t += direction[k] *
           ((direction[k] >= 0 ? double(n.box[k]) : double(n.box[3 + k])) - origin[k]);
    }
    return t;
  }
};

// Visits the nodes of `bvh` nearest first by `key` (FromPoint, AlongDirection, or any key that
// never decreases from a node to its children), calling visit(index, node, key) for each. For an
// inner node (node.count == 0) a false return prunes its subtree; a leaf's primitives are
// bvh.order[node.offset, node.offset + node.count), and its return value is ignored. Every node
// not below a pruned one is visited exactly once, in order of nondecreasing key, equal keys in
// order of node index.
template <class Key, class Visit>
void walk_front_to_back(const Bvh& bvh, const Key& key, Visit&& visit) {
  if (bvh.nodes.empty()) return;
  struct Item {
    double key;
    uint32_t node;
  };
  const auto later = [](const Item& a, const Item& b) {
    return a.key > b.key || (a.key == b.key && a.node > b.node);
  };
  std::vector<Item> heap{{key(bvh.nodes[0]), 0u}};
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const Item item = heap.back();
    heap.pop_back();
    const Node& n = bvh.nodes[item.node];
    if (!visit(item.node, n, item.key) || n.count > 0) continue;
    for (const uint32_t child : {item.node + 1, n.offset}) {
      heap.push_back({key(bvh.nodes[child]), child});
      std::push_heap(heap.begin(), heap.end(), later);
    }
  }
}

}  // namespace vsd::bvh
