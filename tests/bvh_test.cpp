// The BVH build: the tree's invariants, known SAH costs, the exact sweep of small nodes against a
// brute-force reference, a deep tree, and independence of the thread count; the front-to-back
// walk: its order, its coverage and its pruning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "bvh/bvh.hpp"
#include "bvh/walk.hpp"
#include "bvh/wide_bvh.hpp"

namespace vsd::bvh {
namespace {

Bvh build(const std::vector<Box>& boxes) {
  return build_bvh(boxes.size(), [&](size_t i) { return boxes[i]; });
}

Box cube(float x, float y, float z, float size) {
  Box b;
  b.grow(glm::vec3(x, y, z));
  b.grow(glm::vec3(x + size, y + size, z + size));
  return b;
}

// Small random boxes in the unit cube, some of them stacked on the same spot (equal centroids).
std::vector<Box> random_boxes(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(0.0f, 1.0f), size(0.0f, 0.01f);
  std::vector<Box> boxes;
  while (boxes.size() < n) {
    const glm::vec3 p(pos(rng), pos(rng), pos(rng));
    const glm::vec3 e(size(rng), size(rng), size(rng));
    Box b;
    b.grow(p);
    b.grow(p + e);
    for (int k = boxes.size() % 97 == 0 ? 9 : 1; k > 0 && boxes.size() < n; --k) boxes.push_back(b);
  }
  return boxes;
}

bool same_box(const Node& n, const Box& b) { return n.lo() == b.lo && n.hi() == b.hi; }

// In double, as the statistics compute it (float overflows for extents beyond 1e19).
double half_area(const glm::vec3& lo, const glm::vec3& hi) {
  const glm::dvec3 e = glm::dvec3(hi) - glm::dvec3(lo);
  return e.x * e.y + e.y * e.z + e.z * e.x;
}

// Walks the tree: every node's box is exactly its content's bounds, leaves hold 1 to
// kMaxLeafSize primitives, right children and leaf ranges lie where the depth-first layout puts
// them, every primitive appears exactly once in `order`, and the statistics are those of the tree.
void expect_valid(const Bvh& bvh, const std::vector<Box>& boxes) {
  ASSERT_EQ(bvh.order.size(), boxes.size());
  std::vector<uint32_t> sorted(bvh.order.begin(), bvh.order.end());
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i) << "order is no permutation";
  ASSERT_FALSE(bvh.nodes.empty());
  const double root_area = half_area(bvh.nodes[0].lo(), bvh.nodes[0].hi());
  size_t next = 0, leaves = 0, max_depth = 0, max_leaf = 0;
  uint32_t next_prim = 0;
  double sah = 0;
  // Returns the subtree's bounds; `next` is the index the depth-first layout gives the node.
  auto walk = [&](auto&& self, uint32_t index, size_t depth) -> Box {
    EXPECT_EQ(index, next);
    ++next;
    const Node& n = bvh.nodes[index];
    max_depth = std::max(max_depth, depth);
    const double rel = root_area > 0 ? half_area(n.lo(), n.hi()) / root_area : 1.0;
    Box b;
    if (n.count > 0) {
      EXPECT_LE(n.count, kMaxLeafSize);
      EXPECT_EQ(n.offset, next_prim);
      next_prim += n.count;
      for (uint32_t i = n.offset; i < n.offset + n.count; ++i) b.grow(boxes[bvh.order[i]]);
      ++leaves;
      max_leaf = std::max<size_t>(max_leaf, n.count);
      sah += rel * kIntersectionCost * n.count;
    } else {
      EXPECT_LT(n.axis, 3);
      sah += rel * kTraversalCost;
      b.grow(self(self, index + 1, depth + 1));
      b.grow(self(self, n.offset, depth + 1));
    }
    EXPECT_TRUE(same_box(n, b)) << "node " << index;
    return b;
  };
  walk(walk, 0, 0);
  EXPECT_EQ(next, bvh.nodes.size());
  EXPECT_EQ(next_prim, boxes.size());
  EXPECT_LE(max_depth, size_t(kMaxDepth - 1));
  EXPECT_EQ(bvh.stats.nodes, bvh.nodes.size());
  EXPECT_EQ(bvh.stats.leaves, leaves);
  EXPECT_EQ(bvh.stats.max_depth, max_depth);
  EXPECT_EQ(bvh.stats.max_leaf, max_leaf);
  EXPECT_NEAR(bvh.stats.sah_cost, sah, 1e-9 * sah);
}

TEST(Bvh, TwoSeparateClustersSplitBetweenThem) {
  // Four unit cubes at the origin and four at x = 10: the root splits the clusters apart, and
  // each cluster (equal centroids, which no split can separate) is a leaf. SAH cost: the root's
  // traversal 2, plus each leaf's 4 tests times its area relative to the root's, 3 / 23.
  std::vector<Box> boxes;
  for (int i = 0; i < 4; ++i) boxes.push_back(cube(0, 0, 0, 1));
  for (int i = 0; i < 4; ++i) boxes.push_back(cube(10, 0, 0, 1));
  const Bvh bvh = build(boxes);
  expect_valid(bvh, boxes);
  EXPECT_EQ(bvh.stats.nodes, 3u);
  EXPECT_EQ(bvh.stats.leaves, 2u);
  EXPECT_EQ(bvh.nodes[0].axis, 0);
  EXPECT_NEAR(bvh.stats.sah_cost, 2.0 + 2 * 4 * 3.0 / 23.0, 1e-6);
}

TEST(Bvh, FlatBoxesHaveTheirArea) {
  // As above, but every box flat in x (triangles in a plane x = const): the boxes' areas are
  // their y-z faces, 1 for a leaf's, 11 for the root's, not 0.
  std::vector<Box> boxes;
  for (int i = 0; i < 8; ++i) {
    Box b;
    b.grow(glm::vec3(0, i < 4 ? 0 : 10, 0));
    b.grow(glm::vec3(0, i < 4 ? 1 : 11, 1));
    boxes.push_back(b);
  }
  const Bvh bvh = build(boxes);
  expect_valid(bvh, boxes);
  EXPECT_EQ(bvh.stats.nodes, 3u);
  EXPECT_NEAR(bvh.stats.sah_cost, 2.0 + 2 * 4 * 1.0 / 11.0, 1e-6);
}

TEST(Bvh, SinglePrimitiveAndEmptyInput) {
  const std::vector<Box> one = {cube(1, 2, 3, 0.5f)};
  const Bvh bvh = build(one);
  expect_valid(bvh, one);
  EXPECT_EQ(bvh.stats.nodes, 1u);
  EXPECT_DOUBLE_EQ(bvh.stats.sah_cost, 1.0);
  EXPECT_TRUE(build({}).nodes.empty());
}

// The greedy top-down SAH tree with every split position considered (centroids sorted on each
// axis, ties by input index) and the builder's leaf rule, in the builder's float arithmetic:
// the SAH cost of that tree.
double reference_sah(const std::vector<Box>& boxes) {
  const float root_area = [&] {
    Box b;
    for (const Box& x : boxes) b.grow(x);
    return b.half_area();
  }();
  auto rec = [&](auto&& self, std::vector<uint32_t> ids) -> double {
    Box node;
    for (uint32_t i : ids) node.grow(boxes[i]);
    const float area = node.half_area();
    const double rel = root_area > 0 ? double(area) / root_area : 1.0;
    const size_t n = ids.size();
    if (n == 1) return rel * kIntersectionCost;
    float best = std::numeric_limits<float>::infinity();
    std::vector<uint32_t> best_order;
    size_t best_k = 0;
    for (int a = 0; a < 3; ++a) {
      std::vector<uint32_t> s = ids;
      std::sort(s.begin(), s.end(), [&](uint32_t p, uint32_t q) {
        const float cp = boxes[p].lo[a] + boxes[p].hi[a], cq = boxes[q].lo[a] + boxes[q].hi[a];
        return cp < cq || (cp == cq && p < q);
      });
      for (size_t k = 1; k < n; ++k) {
        Box l, r;
        for (size_t i = 0; i < k; ++i) l.grow(boxes[s[i]]);
        for (size_t i = k; i < n; ++i) r.grow(boxes[s[i]]);
        const float cost = l.half_area() * float(k) + r.half_area() * float(n - k);
        if (cost < best) best = cost, best_order = s, best_k = k;
      }
    }
    const float split_cost =
        kTraversalCost + kIntersectionCost * (area > 0 ? best / area : float(n));
    if (n <= size_t(kMaxLeafSize) && float(n) * kIntersectionCost <= split_cost) {
      return rel * kIntersectionCost * double(n);
    }
    return rel * kTraversalCost +
           self(self, std::vector<uint32_t>(best_order.begin(), best_order.begin() + best_k)) +
           self(self, std::vector<uint32_t>(best_order.begin() + best_k, best_order.end()));
  };
  std::vector<uint32_t> all(boxes.size());
  std::iota(all.begin(), all.end(), 0u);
  return rec(rec, all);
}

TEST(Bvh, SmallNodesTakeTheExactSahSplit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-1.0f, 1.0f), size(0.0f, 0.5f);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t n = 2 + size_t(trial) % (kSweepMaxSize - 1);
    std::vector<Box> boxes;
    for (size_t i = 0; i < n; ++i) {
      const glm::vec3 p(pos(rng), pos(rng), pos(rng));
      Box b;
      b.grow(p);
      b.grow(p + glm::vec3(size(rng), size(rng), size(rng)));
      boxes.push_back(b);
    }
    const Bvh bvh = build(boxes);
    expect_valid(bvh, boxes);
    const double want = reference_sah(boxes);
    EXPECT_NEAR(bvh.stats.sah_cost, want, 1e-6 * want)
        << "trial " << trial << ", " << n << " boxes";
  }
}

TEST(Bvh, ExponentialSpacingGivesADeepValidTree) {
  // Unit cubes at (4^i, 4^j, 4^k): SAH splits peel off a few slabs at a time, so the tree is
  // deep; far out, the cubes round to points, lines and flat boxes.
  std::vector<Box> boxes;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) {
      for (int k = 0; k < 30; ++k) {
        boxes.push_back(
            cube(std::ldexp(1.0f, 2 * i), std::ldexp(1.0f, 2 * j), std::ldexp(1.0f, 2 * k), 1));
      }
    }
  }
  const Bvh bvh = build(boxes);
  expect_valid(bvh, boxes);
  EXPECT_GT(bvh.stats.max_depth, 40u);
}

TEST(Bvh, CoordinatesNearTheFloatLimitKeepBoxesExact) {
  // Near +-FLT_MAX a centroid (lo + hi) overflows to infinity and its position in the bins is
  // not a number; binning and partitioning must still put every box on the same side.
  const float big = std::numeric_limits<float>::max() * 0.9f;
  std::vector<Box> boxes = random_boxes(2000, 5);
  for (int i = 0; i < 200; ++i) {
    const float x = i % 2 == 0 ? big : -big, y = float(i), z = float(i % 7);
    boxes.push_back(cube(x, y, z, 1.0f));
    Box wide;
    wide.grow(glm::vec3(-big, y, z));
    wide.grow(glm::vec3(big, y + 1, z + 1));
    boxes.push_back(wide);
  }
  expect_valid(build(boxes), boxes);
}

TEST(Bvh, TreeIsIdenticalForEveryThreadCount) {
  // Large enough for the parallel binning and the parallel subtrees.
  const std::vector<Box> boxes = random_boxes(300000, 11);
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  Bvh one;
  tbb::task_arena(1).execute([&] { one = build(boxes); });
  expect_valid(one, boxes);
  for (int threads : {2, 3, 8}) {
    Bvh many;
    tbb::task_arena(threads).execute([&] { many = build(boxes); });
    ASSERT_EQ(many.nodes.size(), one.nodes.size()) << threads << " threads";
    EXPECT_EQ(std::memcmp(many.nodes.data(), one.nodes.data(), one.nodes.size() * sizeof(Node)), 0)
        << threads << " threads";
    EXPECT_TRUE(std::equal(many.order.begin(), many.order.end(), one.order.begin()))
        << threads << " threads";
    EXPECT_EQ(many.stats.sah_cost, one.stats.sah_cost);
  }
}

// The wide tree collapsed from a big binary tree: the same bytes for any thread count; laid out
// depth first (each node's inner children follow it, each after the whole subtree of the one
// before); every binary leaf referenced exactly once, with its box; unused slots empty.
TEST(WideBvh, CollapseIsDepthFirstCompleteAndIdenticalForEveryThreadCount) {
  const std::vector<Box> boxes = random_boxes(300000, 12);
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  const Bvh tree = build(boxes);
  WideBvh one;
  tbb::task_arena(1).execute([&] { one = collapse(tree); });
  for (int threads : {2, 3, 8}) {
    WideBvh many;
    tbb::task_arena(threads).execute([&] { many = collapse(tree); });
    ASSERT_EQ(many.nodes.size(), one.nodes.size()) << threads << " threads";
    EXPECT_EQ(0,
              std::memcmp(many.nodes.data(), one.nodes.data(), one.nodes.size() * sizeof(WideNode)))
        << threads << " threads";
  }
  std::vector<int> leaf_seen(tree.nodes.size(), 0);
  std::vector<uint32_t> leaf_of(boxes.size(), kEmptyRef);  // first primitive -> binary leaf
  for (uint32_t i = 0; i < tree.nodes.size(); ++i) {
    if (tree.nodes[i].count > 0) leaf_of[tree.nodes[i].offset] = i;
  }
  // Returns the size of the subtree at `index`, checking it on the way.
  std::function<uint32_t(uint32_t)> check = [&](uint32_t index) -> uint32_t {
    const WideNode& n = one.nodes[index];
    uint32_t size = 1;
    for (int i = 0; i < kWidth; ++i) {
      const uint32_t c = n.child[i];
      if (c == kEmptyRef) {
        EXPECT_GT(n.box[0][i], n.box[3][i]);
        continue;
      }
      if (is_leaf(c)) {
        const uint32_t b = leaf_of[leaf_first(c)];
        EXPECT_NE(b, kEmptyRef);
        if (b == kEmptyRef) continue;
        ++leaf_seen[b];
        EXPECT_EQ(leaf_count(c), tree.nodes[b].count);
        for (int s = 0; s < 6; ++s) EXPECT_EQ(n.box[s][i], tree.nodes[b].box[s]);
        continue;
      }
      EXPECT_EQ(c, index + size);  // depth first
      size += check(c);
    }
    return size;
  };
  EXPECT_EQ(check(0), one.nodes.size());
  for (uint32_t i = 0; i < tree.nodes.size(); ++i) {
    if (tree.nodes[i].count > 0) {
      EXPECT_EQ(leaf_seen[i], 1) << "binary leaf " << i;
    }
  }
}

// The squared distance from `eye` to the box, computed another way: the nearest point of the box.
double distance2(const glm::dvec3& eye, const Node& n) {
  const glm::dvec3 c = glm::clamp(eye, glm::dvec3(n.lo()), glm::dvec3(n.hi()));
  const glm::dvec3 d = glm::abs(c - eye);
  return d.x * d.x + d.y * d.y + d.z * d.z;
}

// The least dot(corner - origin, direction) over the box's eight corners.
double nearest_along(const glm::dvec3& origin, const glm::dvec3& dir, const Node& n) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 c(k & 1 ? n.box[3] : n.box[0], k & 2 ? n.box[4] : n.box[1],
                       k & 4 ? n.box[5] : n.box[2]);
    const glm::dvec3 e = c - origin;
    best = std::min(best, dir.x * e.x + dir.y * e.y + dir.z * e.z);
  }
  return best;
}

// Without pruning every node is visited once, every primitive reached once, nearest first: the
// keys are the boxes' distances and never decrease, from eyes inside and outside the boxes' cloud
// and along directions.
TEST(BvhWalk, VisitsEveryNodeOnceNearestFirst) {
  const std::vector<Box> boxes = random_boxes(5000, 3);
  const Bvh bvh = build(boxes);
  const auto check = [&](const auto& key, const auto& expected_key) {
    std::vector<int> nodes(bvh.nodes.size(), 0), prims(boxes.size(), 0);
    double last = -std::numeric_limits<double>::infinity();
    size_t out_of_order = 0, wrong_key = 0;
    walk_front_to_back(bvh, key, [&](uint32_t i, const Node& n, double k) {
      ++nodes[i];
      wrong_key += k != expected_key(n);
      out_of_order += k < last;
      last = k;
      for (uint32_t p = n.offset; n.count > 0 && p < n.offset + n.count; ++p) ++prims[bvh.order[p]];
      return true;
    });
    EXPECT_EQ(std::count(nodes.begin(), nodes.end(), 1), ptrdiff_t(nodes.size()));
    EXPECT_EQ(std::count(prims.begin(), prims.end(), 1), ptrdiff_t(prims.size()));
    EXPECT_EQ(out_of_order, 0u);
    EXPECT_EQ(wrong_key, 0u);
  };
  for (const glm::dvec3 eye : {glm::dvec3(0.5, 0.5, 0.5), glm::dvec3(2, -1, 0.3)}) {
    SCOPED_TRACE(eye.x);
    check(FromPoint{eye}, [&](const Node& n) { return distance2(eye, n); });
  }
  for (const glm::dvec3 dir : {glm::dvec3(0.3, -1, 0.2), glm::dvec3(-1, 0, 0)}) {
    SCOPED_TRACE(dir.x);
    const glm::dvec3 origin(0.5, 3, -0.5);
    check(AlongDirection{origin, dir},
          [&](const Node& n) { return nearest_along(origin, dir, n); });
  }
}

// A subtree pruned at its root is never entered, everything else is still visited once and in
// order: the visited nodes are exactly those whose ancestors the visitor all let through.
TEST(BvhWalk, PruningSkipsExactlyTheSubtreesRefused) {
  const std::vector<Box> boxes = random_boxes(5000, 4);
  const Bvh bvh = build(boxes);
  // Refused: inner nodes whose box centre lies at x < 0.4, and the root's right child.
  const auto refuse = [&](uint32_t i, const Node& n) {
    return n.count == 0 && (n.box[0] + n.box[3] < 0.8f || i == bvh.nodes[0].offset);
  };
  std::vector<int> want(bvh.nodes.size(), 0);
  const auto mark = [&](auto&& self, uint32_t i) -> void {
    want[i] = 1;
    const Node& n = bvh.nodes[i];
    if (n.count > 0 || refuse(i, n)) return;
    self(self, i + 1);
    self(self, n.offset);
  };
  mark(mark, 0);
  std::vector<int> got(bvh.nodes.size(), 0);
  double last = -1;
  size_t out_of_order = 0;
  walk_front_to_back(bvh, FromPoint{glm::dvec3(1.5, 0.5, 0.5)},
                     [&](uint32_t i, const Node& n, double key) {
                       ++got[i];
                       out_of_order += key < last;
                       last = key;
                       return !refuse(i, n);
                     });
  EXPECT_EQ(got, want);
  EXPECT_EQ(out_of_order, 0u);
  const auto visited = std::count(got.begin(), got.end(), 1);
  EXPECT_GT(visited, 10);
  EXPECT_LT(visited, ptrdiff_t(bvh.nodes.size()) / 2);
}

}  // namespace
}  // namespace vsd::bvh
