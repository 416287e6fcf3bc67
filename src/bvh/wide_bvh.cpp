#include "bvh/wide_bvh.hpp"

#include <tbb/task_group.h>

#include <chrono>
#include <limits>
#include <stdexcept>
#include <vector>

namespace vsd::bvh {

namespace {

// Subtrees of fewer binary nodes (wide nodes) than these are counted (written) by the task that
// reaches them; bigger ones get tasks of their own.
constexpr uint32_t kTaskBinary = 4096, kTaskWide = 512;

// Collapses in two passes, each a parallel walk of the wide nodes: the first counts the wide nodes
// below each one, the second writes every node at the index a sequential depth-first layout gives
// it (its subtrees follow it in child order), so the tree is the same for any number of threads.
class Collapser {
 public:
  Collapser(const Bvh& bvh, WideBvh& out)
      : nodes_(bvh.nodes.data()), out_(out), size_(bvh.nodes.size()) {}

  void run() {
    count(0);
    out_.nodes.resize(size_[0]);
    write(0, 0);
  }

 private:
  struct Kids {
    uint32_t node[kWidth];
    int n = 0;
  };

  // The binary nodes that become the children of the wide node for binary node `b` (an inner
  // node, or the leaf root): open the inner child of largest surface area until all eight slots
  // are used, since it is the child most rays reach, so its children are the ones worth testing
  // together.
  Kids kids(uint32_t b) const {
    Kids k;
    if (nodes_[b].count > 0) {
      k.node[k.n++] = b;
      return k;
    }
    k.node[k.n++] = b + 1;
    k.node[k.n++] = nodes_[b].offset;
    while (k.n < kWidth) {
      int best = -1;
      float best_area = -1;
      for (int i = 0; i < k.n; ++i) {
        const Node& c = nodes_[k.node[i]];
        if (c.count > 0) continue;
        const float area = Box{c.lo(), c.hi()}.half_area();
        if (area > best_area) best = i, best_area = area;
      }
      if (best < 0) break;
      const uint32_t opened = k.node[best];
      k.node[best] = opened + 1;
      k.node[k.n++] = nodes_[opened].offset;
    }
    return k;
  }

  // The binary nodes of b's subtree (its nodes are consecutive: depth first, right child last).
  uint32_t binary_size(uint32_t b) const {
    if (nodes_[b].count > 0) return 1;
    // The right child's subtree ends where b's does; b's is not stored, so find it by the
    // rightmost path.
    uint32_t last = b;
    while (nodes_[last].count == 0) last = nodes_[last].offset;
    return last - b + 1;
  }

  // Fills size_[b] with the number of wide nodes in the wide subtree rooted at binary node b.
  uint32_t count(uint32_t b) {
    const Kids k = kids(b);
    uint32_t total = 1;
    tbb::task_group tasks;
    uint32_t sizes[kWidth] = {};
    for (int i = 0; i < k.n; ++i) {
      const uint32_t c = k.node[i];
      if (nodes_[c].count > 0) continue;
      if (binary_size(c) >= kTaskBinary) {
        tasks.run([this, c, &sizes, i] { sizes[i] = count(c); });
      } else {
        sizes[i] = count(c);
      }
    }
    tasks.wait();
    for (int i = 0; i < k.n; ++i) total += sizes[i];
    size_[b] = total;
    return total;
  }

  // Writes the wide subtree rooted at binary node b from index `at` on.
  void write(uint32_t b, uint32_t at) {
    const Kids k = kids(b);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    WideNode& w = out_.nodes[at];
    uint32_t next = at + 1;
    tbb::task_group tasks;
    for (int i = 0; i < kWidth; ++i) {
      w.pad[i] = 0;
      if (i >= k.n) {
        w.child[i] = kEmptyRef;
        for (int s = 0; s < 6; ++s) w.box[s][i] = s < 3 ? kInf : -kInf;
        continue;
      }
      const uint32_t c = k.node[i];
      const Node& n = nodes_[c];
      for (int s = 0; s < 6; ++s) w.box[s][i] = n.box[s];
      if (n.count > 0) {
        if (n.offset > kMaxLeafFirst) throw std::length_error("too many primitives for the BVH");
        w.child[i] = leaf_ref(n.offset, n.count);
        continue;
      }
      w.child[i] = next;
      if (size_[c] >= kTaskWide) {
        tasks.run([this, c, next] { write(c, next); });
      } else {
        write(c, next);
      }
      next += size_[c];
    }
    tasks.wait();
  }

  const Node* nodes_;
  WideBvh& out_;
  std::vector<uint32_t> size_;  // per binary node that roots a wide node: its wide subtree's size
};

}  // namespace

WideBvh collapse(const Bvh& bvh) {
  const auto start = std::chrono::steady_clock::now();
  WideBvh out;
  if (bvh.nodes.empty()) return out;
  out.root_box = Box{bvh.nodes[0].lo(), bvh.nodes[0].hi()};
  Collapser(bvh, out).run();
  out.collapse_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace vsd::bvh
