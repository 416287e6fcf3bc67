#include "bvh/wide_bvh.hpp"

#include <tbb/task_group.h>

#include <chrono>
#include <limits>
#include <optional>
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
    const auto all = uint32_t(size_.size());
    count(0, all);
    out_.nodes.resize(size_[0]);
    write(0, all, 0);
  }

 private:
  // A wide node's children: binary nodes, each with the end of its subtree (a subtree's nodes are
  // consecutive, depth first: [node, end)).
  struct Kids {
    uint32_t node[kWidth], end[kWidth];
    int n = 0;
  };

  // The binary nodes that become the children of the wide node for binary node `b` (an inner
  // node, or the leaf root), whose subtree ends at `end`: open the inner child of largest surface
  // area until all eight slots are used, since it is the child most rays reach, so its children
  // are the ones worth testing together. The left child of a node ends where its right one
  // begins, and the right one where the node's subtree ends.
  Kids kids(uint32_t b, uint32_t end) const {
    Kids k;
    if (nodes_[b].count > 0) {
      k.node[k.n] = b, k.end[k.n++] = end;
      return k;
    }
    k.node[k.n] = b + 1, k.end[k.n++] = nodes_[b].offset;
    k.node[k.n] = nodes_[b].offset, k.end[k.n++] = end;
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
      const uint32_t opened = k.node[best], opened_end = k.end[best];
      k.node[best] = opened + 1, k.end[best] = nodes_[opened].offset;
      k.node[k.n] = nodes_[opened].offset, k.end[k.n++] = opened_end;
    }
    return k;
  }

  // Fills size_[b] with the number of wide nodes in the wide subtree rooted at binary node b
  // (whose binary subtree ends at `end`). A task group only where a child's subtree is big:
  // making one costs more than counting a small subtree.
  uint32_t count(uint32_t b, uint32_t end) {
    const Kids k = kids(b, end);
    uint32_t sizes[kWidth] = {};
    const auto inner = [&](int i) { return nodes_[k.node[i]].count == 0; };
    const auto big = [&](int i) { return k.end[i] - k.node[i] >= kTaskBinary; };
    bool spawn = false;
    for (int i = 0; i < k.n; ++i) spawn = spawn || (inner(i) && big(i));
    if (spawn) {
      tbb::task_group tasks;
      for (int i = 0; i < k.n; ++i) {
        if (!inner(i)) continue;
        if (big(i)) {
          tasks.run([this, &k, &sizes, i] { sizes[i] = count(k.node[i], k.end[i]); });
        } else {
          sizes[i] = count(k.node[i], k.end[i]);
        }
      }
      tasks.wait();
    } else {
      for (int i = 0; i < k.n; ++i) {
        if (inner(i)) sizes[i] = count(k.node[i], k.end[i]);
      }
    }
    uint32_t total = 1;
    for (int i = 0; i < k.n; ++i) total += sizes[i];
    size_[b] = total;
    return total;
  }

  // Writes the wide subtree rooted at binary node b (ending at `end`) from index `at` on.
  void write(uint32_t b, uint32_t end, uint32_t at) {
    const Kids k = kids(b, end);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    WideNode& w = out_.nodes[at];
    uint32_t next = at + 1;
    bool spawn = false;
    for (int i = 0; i < k.n; ++i) {
      spawn = spawn || (nodes_[k.node[i]].count == 0 && size_[k.node[i]] >= kTaskWide);
    }
    std::optional<tbb::task_group> tasks;  // as in count(): only where a subtree is big
    if (spawn) tasks.emplace();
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
      const uint32_t c_end = k.end[i];
      if (size_[c] >= kTaskWide) {
        tasks->run([this, c, c_end, next] { write(c, c_end, next); });
      } else {
        write(c, c_end, next);
      }
      next += size_[c];
    }
    if (tasks) tasks->wait();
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
