#include "bvh/wide_bvh.hpp"

#include <chrono>
#include <limits>
#include <stdexcept>

namespace vsd::bvh {

namespace {

class Collapser {
 public:
  Collapser(const Bvh& bvh, WideBvh& out) : nodes_(bvh.nodes.data()), out_(out) {}

  // Lays out the wide node for binary node `b` (an inner node, or the leaf root) and, depth first,
  // its subtrees; returns its index.
  uint32_t collapse(uint32_t b) {
    uint32_t kids[kWidth];
    int n = 0;
    if (nodes_[b].count > 0) {
      kids[n++] = b;
    } else {
      kids[n++] = b + 1;
      kids[n++] = nodes_[b].offset;
    }
    // Open the inner child of largest surface area until all eight slots are used: it is the
    // child most rays reach, so its children are the ones worth testing together.
    while (n < kWidth) {
      int best = -1;
      float best_area = -1;
      for (int i = 0; i < n; ++i) {
        const Node& c = nodes_[kids[i]];
        if (c.count > 0) continue;
        const float area = Box{c.lo(), c.hi()}.half_area();
        if (area > best_area) best = i, best_area = area;
      }
      if (best < 0) break;
      const uint32_t opened = kids[best];
      kids[best] = opened + 1;
      kids[n++] = nodes_[opened].offset;
    }
    const auto index = uint32_t(out_.nodes.size());
    out_.nodes.emplace_back();
    constexpr float kInf = std::numeric_limits<float>::infinity();
    uint32_t refs[kWidth];
    for (int i = 0; i < kWidth; ++i) refs[i] = kEmptyRef;
    for (int i = 0; i < n; ++i) {
      const Node& c = nodes_[kids[i]];
      if (c.count > 0) {
        if (c.offset > kMaxLeafFirst) throw std::length_error("too many primitives for the BVH");
        refs[i] = leaf_ref(c.offset, c.count);
      } else {
        refs[i] = collapse(kids[i]);
      }
    }
    WideNode& w = out_.nodes[index];  // after the recursion: emplace_back may have moved it
    for (int i = 0; i < kWidth; ++i) {
      w.child[i] = refs[i];
      w.pad[i] = 0;
      for (int s = 0; s < 6; ++s)
        w.box[s][i] = i < n ? nodes_[kids[i]].box[s] : (s < 3 ? kInf : -kInf);
    }
    return index;
  }

 private:
  const Node* nodes_;
  WideBvh& out_;
};

}  // namespace

WideBvh collapse(const Bvh& bvh) {
  const auto start = std::chrono::steady_clock::now();
  WideBvh out;
  if (bvh.nodes.empty()) return out;
  // About one wide node per 7 binary inner nodes (a full node replaces 7 of them); reserving keeps
  // the vector from moving while the recursion appends.
  out.nodes.reserve(bvh.nodes.size() / 6 + 1);
  out.root_box = Box{bvh.nodes[0].lo(), bvh.nodes[0].hi()};
  Collapser(bvh, out).collapse(0);
  out.collapse_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace vsd::bvh
