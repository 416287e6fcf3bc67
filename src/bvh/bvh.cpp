// Binned SAH BVH build (Wald 2007, see bvh.hpp).
//
// A node of more than kSweepMaxSize primitives bins its primitives' centroids into kBins equal
// slots per axis, keeping per bin the primitive bounds and the count, in one pass (in parallel for
// large nodes); the sweep over bin borders gives the SAH cost of every candidate split. The
// partition is in place and branch free (S. Edelkamp, A. Weiss, "BlockQuicksort: Avoiding Branch
// Mispredictions in Quicksort", ESA 2016: below the top levels, which side a primitive goes to is
// close to random) and gathers the children's centroid bounds on the way; their boxes are the
// unions of the bins on either side, so a node reads its primitives twice.
// A subtree of at most kSweepMaxSize primitives sorts their centroids on each axis once and sweeps
// the SAH over every split position: the exact SAH split, for about the cost of binning there.
// The two subtrees of a large node build in parallel (parallel_invoke). A subtree of fewer than
// kParallelSubtree primitives (a piece) builds on one thread, depth first and in final form, into
// that thread's chunk of node memory; the depth-first layout then copies the pieces into place in
// parallel. The chunks' order depends on the scheduling, the layout does not: the tree is the same
// for every thread count.
#include "bvh/bvh.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <memory>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

namespace vsd::bvh {

namespace {

static_assert(kSweepMaxSize >= kMaxLeafSize && kSweepMaxSize + 4 >= kBins && kSweepMaxSize <= 256,
              "binned nodes use all kBins bins and cannot be leaves; sweep indices fit a byte");

constexpr uint32_t kParallelSubtree = 4096;   // smaller subtrees (pieces) build on one thread
constexpr uint32_t kParallelBinning = 16384;  // larger nodes bin in parallel
constexpr uint32_t kChunk = 65536;            // nodes (2 MiB) a thread takes for its pieces at once

// Four floats (or ints) in one register (GCC/Clang vector extension, portable across targets):
// box arithmetic on x, y, z at once; lane 3 is ignored.
using V4 = float __attribute__((vector_size(16)));
using V4i = int32_t __attribute__((vector_size(16)));
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr V4 kEmptyLo = {kInf, kInf, kInf, kInf}, kEmptyHi = {-kInf, -kInf, -kInf, -kInf};
constexpr V4i kXyz = {-1, -1, -1, 0};
inline V4 vmin(V4 a, V4 b) { return a < b ? a : b; }
inline V4 vmax(V4 a, V4 b) { return a > b ? a : b; }
inline V4 select(V4i mask, V4 a, V4 b) {
  return std::bit_cast<V4>((std::bit_cast<V4i>(a) & mask) | (std::bit_cast<V4i>(b) & ~mask));
}
inline V4 v4(const glm::vec3& v) { return V4{v.x, v.y, v.z, 0.0f}; }
inline glm::vec3 vec3(V4 v) { return {v[0], v[1], v[2]}; }
// In double for the statistics, where float products of extents beyond 1e19 would overflow.
inline double half_area_double(V4 lo, V4 hi) {
  const double x = double(hi[0]) - lo[0], y = double(hi[1]) - lo[1], z = double(hi[2]) - lo[2];
  return x >= 0 ? x * y + y * z + z * x : 0.0;
}
inline float half_area(V4 lo, V4 hi) {
  const V4 e = hi - lo;
  return e[0] >= 0 ? e[0] * e[1] + e[1] * e[2] + e[2] * e[0] : 0.0f;  // 0 for an empty box
}
// The same for a box known not to be empty.
inline float half_area_of_some(V4 lo, V4 hi) {
  const V4 e = hi - lo;
  return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
}

// A primitive's box and index, moved (not indexed) by the partitions so every pass is sequential.
struct Ref {
  V4 lo, hi;  // lane 3 of lo holds the index, lane 3 of hi is 0
  uint32_t id() const { return std::bit_cast<uint32_t>(lo[3]); }
  // lo + hi: the centroid doubled, which bins the same and saves a multiply; lane 3 is 0.
  V4 centroid2() const { return std::bit_cast<V4>(std::bit_cast<V4i>(lo) & kXyz) + hi; }
};
static_assert(sizeof(Ref) == 32);

// Primitive bounds and (doubled) centroid bounds.
struct Bounds {
  V4 lo = kEmptyLo, hi = kEmptyHi, clo = kEmptyLo, chi = kEmptyHi;
  void grow(const Ref& r) {
    lo = vmin(lo, r.lo), hi = vmax(hi, r.hi);
    const V4 c = r.centroid2();
    clo = vmin(clo, c), chi = vmax(chi, c);
  }
  void grow(const Bounds& b) {
    lo = vmin(lo, b.lo), hi = vmax(hi, b.hi);
    clo = vmin(clo, b.clo), chi = vmax(chi, b.chi);
  }
};

struct Bins {
  V4 lo[3][kBins], hi[3][kBins];
  uint32_t count[3][kBins];
  Bins() {
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < kBins; ++k) lo[a][k] = kEmptyLo, hi[a][k] = kEmptyHi, count[a][k] = 0;
    }
  }
  void merge(const Bins& o) {
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < kBins; ++k) {
        lo[a][k] = vmin(lo[a][k], o.lo[a][k]);
        hi[a][k] = vmax(hi[a][k], o.hi[a][k]);
        count[a][k] += o.count[a][k];
      }
    }
  }
};

// Maps a (doubled) centroid to its bin on each axis.
struct Binner {
  V4 lo, scale;
  explicit Binner(const Bounds& b) : lo(b.clo), scale{0, 0, 0, 0} {
    const V4 extent = b.chi - b.clo;
    for (int a = 0; a < 3; ++a) {
      scale[a] = extent[a] > 0 ? float(kBins) * (1.0f - 1e-6f) / extent[a] : 0.0f;
    }
  }
  // The binning and the partition both use this, so they always agree: a centroid that
  // overflowed to infinity has no position (not a number), which converts to INT_MIN, bin 0.
  V4i bins(V4 c) const {
    const V4i k = __builtin_convertvector((c - lo) * scale, V4i);
    const V4i first = {0, 0, 0, 0}, last = {kBins - 1, kBins - 1, kBins - 1, kBins - 1};
    const V4i above = k > first ? k : first;
    return above < last ? above : last;
  }
};

// What the depth-first layout counts, per subtree.
struct TreeStats {
  size_t leaves = 0, max_depth = 0, max_leaf = 0;
  double area_cost = 0, cost = 0;  // sums of half area x cost, and of cost

  void add(const TreeStats& o) {
    leaves += o.leaves;
    max_depth = std::max(max_depth, o.max_depth);
    max_leaf = std::max(max_leaf, o.max_leaf);
    area_cost += o.area_cost;
    cost += o.cost;
  }
};

Node make_node(const V4& lo, const V4& hi, uint32_t offset, uint32_t count, uint32_t axis) {
  return Node{{lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]}, offset, uint16_t(count), uint16_t(axis)};
}

// A subtree built on one thread: its nodes depth first and final, but for the inner nodes'
// right-child indices, which count from the piece's root until the layout puts it in place.
struct Piece {
  Node* nodes = nullptr;
  uint32_t size = 0;
};

// A subtree: a piece, or a node of kParallelSubtree primitives or more and its two subtrees.
struct Subtree {
  struct Top;
  std::unique_ptr<Top> top;
  Piece piece;
  uint32_t size = 0;
  TreeStats stats;
};
struct Subtree::Top {
  Node node;  // box and axis
  Subtree child[2];
};

// A thread's chunk of node memory for its pieces. One per arena slot (a piece builds without a
// scheduling point, so no other thread takes the slot meanwhile), and one for a calling thread
// outside the arena.
struct alignas(64) Cursor {
  Node* next = nullptr;
  Node* end = nullptr;
  std::vector<Node*> chunks;  // to free
};

// A node's split: its children's refs [begin, mid) and [mid, end), their bounds.
struct Split {
  uint32_t mid;
  int axis;
  Bounds left, right;
};

class Builder {
 public:
  Builder(size_t count, const std::function<Box(size_t)>& box_of)
      : count_(count),
        refs_(count),
        chunk_(uint32_t(std::min<size_t>(kChunk, 2 * count))),
        cursors_(size_t(tbb::this_task_arena::max_concurrency()) + 1) {
    root_ = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, count, 4096), Bounds(),
        [&](const tbb::blocked_range<size_t>& r, Bounds acc) {
          for (size_t i = r.begin(); i != r.end(); ++i) {
            const Box b = box_of(i);
            refs_[i] = Ref{V4{b.lo.x, b.lo.y, b.lo.z, std::bit_cast<float>(uint32_t(i))}, v4(b.hi)};
            acc.grow(refs_[i]);
          }
          return acc;
        },
        [](Bounds a, const Bounds& b) {
          a.grow(b);
          return a;
        });
  }
  ~Builder() {
    for (Cursor& c : cursors_) {
      for (Node* p : c.chunks) HugePageAllocator<Node>().deallocate(p, chunk_);
    }
  }
  Builder(const Builder&) = delete;
  Builder& operator=(const Builder&) = delete;

  Bvh run() {
    Bvh bvh;
    if (count_ == 0) return bvh;
    order_ = &bvh.order;
    bvh.order.resize(count_);
    const Subtree tree = build(0, uint32_t(count_), root_, 0);
    refs_.release();  // before the nodes are allocated, which may reuse its pages
    bvh.nodes.resize(tree.size);
    std::vector<std::pair<Piece, uint32_t>> pieces;  // and where each goes
    place(tree, 0, bvh.nodes.data(), pieces);
    tbb::parallel_for(size_t(0), pieces.size(), [&](size_t i) {
      const auto [piece, at] = pieces[i];
      Node* out = bvh.nodes.data() + at;
      for (uint32_t k = 0; k < piece.size; ++k) {
        out[k] = piece.nodes[k];
        if (out[k].count == 0) out[k].offset += at;
      }
    });
    const double root_area = half_area_double(root_.lo, root_.hi);
    bvh.stats.nodes = bvh.nodes.size();
    bvh.stats.leaves = tree.stats.leaves;
    bvh.stats.max_depth = tree.stats.max_depth;
    bvh.stats.max_leaf = tree.stats.max_leaf;
    bvh.stats.sah_cost = root_area > 0 ? tree.stats.area_cost / root_area : tree.stats.cost;
    return bvh;
  }

 private:
  // Writes the top nodes of `t` depth first from out[index] and lists its pieces with their
  // places.
  static void place(const Subtree& t, uint32_t index, Node* out,
                    std::vector<std::pair<Piece, uint32_t>>& pieces) {
    if (!t.top) {
      pieces.emplace_back(t.piece, index);
      return;
    }
    const Subtree* child = t.top->child;
    out[index] = t.top->node;
    out[index].offset = index + 1 + child[0].size;
    place(child[0], index + 1, out, pieces);
    place(child[1], out[index].offset, out, pieces);
  }

  // The subtree over refs [begin, end): a piece when small, else a top node whose children build
  // in parallel.
  Subtree build(uint32_t begin, uint32_t end, const Bounds& b, int depth) {
    Subtree t;
    const uint32_t count = end - begin;
    if (count < kParallelSubtree) {
      const int slot = tbb::this_task_arena::current_thread_index();
      Cursor& c = cursors_[slot >= 0 && size_t(slot) + 1 < cursors_.size() ? size_t(slot)
                                                                           : cursors_.size() - 1];
      // Room for the worst case, 2 count - 1 nodes; what the piece leaves stays for the next.
      if (c.end - c.next < std::ptrdiff_t(2 * count)) {
        c.next = HugePageAllocator<Node>().allocate(chunk_);
        c.end = c.next + chunk_;
        c.chunks.push_back(c.next);
      }
      t.piece.nodes = c.next;
      t.piece.size = t.size = node(c.next, 0, begin, end, b, depth, t.stats);
      c.next += t.size;
      return t;
    }
    const Split s = split(begin, end, b, depth);
    t.top = std::make_unique<Subtree::Top>();
    t.top->node = make_node(b.lo, b.hi, 0, 0, uint32_t(s.axis));
    Subtree* child = t.top->child;
    tbb::parallel_invoke([&] { child[0] = build(begin, s.mid, s.left, depth + 1); },
                         [&] { child[1] = build(s.mid, end, s.right, depth + 1); });
    t.size = 1 + child[0].size + child[1].size;
    t.stats = {0, 0, 0, half_area_double(b.lo, b.hi) * kTraversalCost, kTraversalCost};
    t.stats.add(child[0].stats);
    t.stats.add(child[1].stats);
    return t;
  }

  // The node over refs [begin, end) at out[index] in a piece, and its subtree after it; returns
  // the subtree's size.
  uint32_t node(Node* out, uint32_t index, uint32_t begin, uint32_t end, const Bounds& b, int depth,
                TreeStats& stats) {
    const uint32_t count = end - begin;
    if (count <= 1) {
      (*order_)[begin] = refs_[begin].id();
      return leaf(out, index, b.lo, b.hi, begin, count, depth, stats);
    }
    if (count <= uint32_t(kSweepMaxSize))
      return build_swept(out, index, begin, end, b, depth, stats);
    const Split s = split(begin, end, b, depth);
    const uint32_t left = node(out, index + 1, begin, s.mid, s.left, depth + 1, stats);
    const uint32_t right = node(out, index + 1 + left, s.mid, end, s.right, depth + 1, stats);
    out[index] = make_node(b.lo, b.hi, index + 1 + left, 0, uint32_t(s.axis));
    add_inner(b.lo, b.hi, stats);
    return 1 + left + right;
  }

  static void add_inner(const V4& lo, const V4& hi, TreeStats& stats) {
    stats.area_cost += half_area_double(lo, hi) * kTraversalCost;
    stats.cost += kTraversalCost;
  }

  // A leaf of the primitives [first, first + count) of the leaf order at out[index].
  static uint32_t leaf(Node* out, uint32_t index, const V4& lo, const V4& hi, uint32_t first,
                       uint32_t count, int depth, TreeStats& stats) {
    out[index] = make_node(lo, hi, first, count, 0);
    const double cost = double(kIntersectionCost) * count;
    stats.add({1, size_t(depth), count, half_area_double(lo, hi) * cost, cost});
    return 1;
  }

  void bin_range(uint32_t begin, uint32_t end, const Binner& binner, Bins& bins) const {
    const auto add = [&](const Ref& r, Bins& to) {
      const V4i k = binner.bins(r.centroid2());
      for (int a = 0; a < 3; ++a) {
        to.lo[a][k[a]] = vmin(to.lo[a][k[a]], r.lo);
        to.hi[a][k[a]] = vmax(to.hi[a][k[a]], r.hi);
        ++to.count[a][k[a]];
      }
    };
    // Neighbours mostly fall into the same bins; two sets of bins, for the even and the odd
    // refs, halve the chains of updates to one bin.
    if (end - begin >= 256) {
      Bins odd;
      for (; begin + 1 < end; begin += 2) add(refs_[begin], bins), add(refs_[begin + 1], odd);
      bins.merge(odd);
    }
    for (; begin < end; ++begin) add(refs_[begin], bins);
  }

  // The binned SAH split of refs [begin, end) (more than kSweepMaxSize of them), partitioned.
  Split split(uint32_t begin, uint32_t end, const Bounds& b, int depth) {
    const uint32_t count = end - begin;
    // Near the depth limit, split at the median instead, which bounds the remaining depth.
    const bool median = depth + int(std::bit_width(count)) + 1 >= kMaxDepth;
    const Binner binner(b);
    Split s{begin, -1, {}, {}};
    int split = 0;
    float best = kInf;
    Bins bins;
    if (!median) {
      if (count >= kParallelBinning) {
        bins = tbb::parallel_reduce(
            tbb::blocked_range<uint32_t>(begin, end, 4096), Bins(),
            [&](const tbb::blocked_range<uint32_t>& r, Bins acc) {
              bin_range(r.begin(), r.end(), binner, acc);
              return acc;
            },
            [](Bins x, const Bins& y) {
              x.merge(y);
              return x;
            });
      } else {
        bin_range(begin, end, binner, bins);
      }
      // Sweep from the right, keeping the right side's area * count, then from the left, the
      // three axes side by side (an empty bin changes neither side, and recomputes the same
      // cost).
      float right_cost[3][kBins], cost[3][kBins];
      uint32_t left_count[3][kBins];
      V4 acc_lo[3] = {kEmptyLo, kEmptyLo, kEmptyLo}, acc_hi[3] = {kEmptyHi, kEmptyHi, kEmptyHi};
      uint32_t c[3] = {0, 0, 0};
      for (int k = kBins - 1; k > 0; --k) {
        for (int a = 0; a < 3; ++a) {
          acc_lo[a] = vmin(acc_lo[a], bins.lo[a][k]), acc_hi[a] = vmax(acc_hi[a], bins.hi[a][k]);
          c[a] += bins.count[a][k];
          right_cost[a][k] = half_area(acc_lo[a], acc_hi[a]) * float(c[a]);
        }
      }
      for (int a = 0; a < 3; ++a) acc_lo[a] = kEmptyLo, acc_hi[a] = kEmptyHi, c[a] = 0;
      for (int k = 1; k < kBins; ++k) {
        for (int a = 0; a < 3; ++a) {
          acc_lo[a] = vmin(acc_lo[a], bins.lo[a][k - 1]);
          acc_hi[a] = vmax(acc_hi[a], bins.hi[a][k - 1]);
          c[a] += bins.count[a][k - 1];
          left_count[a][k] = c[a];
          cost[a][k] = half_area(acc_lo[a], acc_hi[a]) * float(c[a]) + right_cost[a][k];
        }
      }
      for (int a = 0; a < 3; ++a) {
        if (!(b.chi[a] > b.clo[a])) continue;
        for (int k = 1; k < kBins; ++k) {
          // Selects, not branches: which candidate wins is unpredictable.
          const bool better = left_count[a][k] > 0 && left_count[a][k] < count && cost[a][k] < best;
          best = better ? cost[a][k] : best;
          s.axis = better ? a : s.axis;
          split = better ? k : split;
        }
      }
    }
    if (s.axis >= 0) {
      // The children's boxes are the unions of their bins; the centroid bounds come from the
      // partition.
      for (int k = 0; k < kBins; ++k) {
        Bounds& side = k < split ? s.left : s.right;
        side.lo = vmin(side.lo, bins.lo[s.axis][k]), side.hi = vmax(side.hi, bins.hi[s.axis][k]);
      }
      Ref* const first = refs_.data() + begin;
      Ref* const last = refs_.data() + end;
      Ref* m;
      switch (s.axis) {
        case 0:
          m = partition<0>(first, last, binner, split, s.left, s.right);
          break;
        case 1:
          m = partition<1>(first, last, binner, split, s.left, s.right);
          break;
        default:
          m = partition<2>(first, last, binner, split, s.left, s.right);
      }
      s.mid = uint32_t(m - refs_.data());
      return s;
    }
    // All centroids equal (or the depth limit): the object median along the longest centroid
    // axis.
    const V4 e = b.chi - b.clo;
    s.axis = e[0] >= e[1] && e[0] >= e[2] ? 0 : (e[1] >= e[2] ? 1 : 2);
    s.mid = begin + count / 2;
    std::nth_element(refs_.data() + begin, refs_.data() + s.mid, refs_.data() + end,
                     [&](const Ref& p, const Ref& q) {
                       const float cp = p.centroid2()[s.axis], cq = q.centroid2()[s.axis];
                       return cp < cq || (cp == cq && p.id() < q.id());
                     });
    for (uint32_t i = begin; i < s.mid; ++i) s.left.grow(refs_[i]);
    for (uint32_t i = s.mid; i < end; ++i) s.right.grow(refs_[i]);
    return s;
  }

  // Moves the refs of [first, last) whose centroid's bin on axis A is below `split` to
  // the front, in place, and returns the first of the others; grows the centroid bounds of either
  // side. Blocks of refs are classified without branches into offsets of the misplaced ones,
  // which are then swapped pairwise (BlockQuicksort).
  template <int A>
  static Ref* partition(Ref* first, Ref* last, const Binner& binner, int split, Bounds& left,
                        Bounds& right) {
    constexpr int kBlock = 64;
    V4 llo = left.clo, lhi = left.chi, rlo = right.clo, rhi = right.chi;
    const auto goes_left = [&](const Ref& r) {
      const V4 c = r.centroid2();
      const bool l = binner.bins(c)[A] < split;
      const V4i m = V4i{0, 0, 0, 0} - int32_t(l);
      llo = vmin(llo, select(m, c, kEmptyLo)), lhi = vmax(lhi, select(m, c, kEmptyHi));
      rlo = vmin(rlo, select(m, kEmptyLo, c)), rhi = vmax(rhi, select(m, kEmptyHi, c));
      return l;
    };
    uint8_t off_l[kBlock], off_r[kBlock];
    int nl = 0, nr = 0, sl = 0, sr = 0;
    while (last - first > 2 * kBlock) {
      if (nl == 0) {
        sl = 0;
        for (int i = 0; i < kBlock; ++i) {
          off_l[nl] = uint8_t(i);
          nl += !goes_left(first[i]);
        }
      }
      if (nr == 0) {
        sr = 0;
        for (int i = 0; i < kBlock; ++i) {
          off_r[nr] = uint8_t(i);
          nr += goes_left(last[-1 - i]);
        }
      }
      const int n = std::min(nl, nr);
      for (int j = 0; j < n; ++j) std::swap(first[off_l[sl + j]], last[-1 - off_r[sr + j]]);
      nl -= n, nr -= n, sl += n, sr += n;
      if (nl == 0) first += kBlock;
      if (nr == 0) last -= kBlock;
    }
    // What is left, at most two partly sorted blocks (refs classified twice grow the same
    // bounds again, which changes nothing), without branches either: [first, j) goes left,
    // [j, i) right, and every ref is swapped to j, which advances past a left one.
    Ref* j = first;
    for (Ref* i = first; i < last; ++i) {
      const bool l = goes_left(*i);
      std::swap(*i, *j);
      j += l;
    }
    left.clo = llo, left.chi = lhi, right.clo = rlo, right.chi = rhi;
    return j;
  }

  // The refs of a subtree of at most kSweepMaxSize, copied aside, and per axis their local
  // indices sorted by centroid (ties by index). A node is a range of positions, the same in the
  // three lists.
  struct Sweep {
    V4 lo[kSweepMaxSize], hi[kSweepMaxSize];
    uint32_t id[kSweepMaxSize];
    uint8_t list[3][kSweepMaxSize];
    uint8_t left[kSweepMaxSize];  // scratch: whether a ref goes to the left child
  };

  // A subtree of 2 to kSweepMaxSize refs at out[index]: centroids sorted once per axis, then
  // every node sweeps the SAH over every split position of its sorted lists and splits the lists
  // stably, so its children arrive sorted.
  uint32_t build_swept(Node* out, uint32_t index, uint32_t begin, uint32_t end, const Bounds& b,
                       int depth, TreeStats& stats) {
    Sweep s;
    const int count = int(end - begin);
    float c[3][kSweepMaxSize];
    for (int i = 0; i < count; ++i) {
      const Ref& r = refs_[begin + uint32_t(i)];
      s.lo[i] = r.lo, s.hi[i] = r.hi, s.id[i] = r.id();
      const V4 centroid = r.centroid2();
      for (int a = 0; a < 3; ++a) c[a][i] = centroid[a];
    }
    // Sorted by rank (how many come before), which has no branches to mispredict.
    for (int a = 0; a < 3; ++a) {
      for (int i = 0; i < count; ++i) {
        int rank = 0;
        for (int j = 0; j < count; ++j)
          rank += (c[a][j] < c[a][i]) | ((c[a][j] == c[a][i]) & (j < i));
        s.list[a][rank] = uint8_t(i);
      }
    }
    return sweep_node(out, index, s, 0, count, begin, b.lo, b.hi, depth, stats);
  }

  // The node over list positions [first, last) of s, with box [lo, hi], at out[index]; its refs
  // go to [begin + first, begin + last) of the leaf order.
  uint32_t sweep_node(Node* out, uint32_t index, Sweep& s, int first, int last, uint32_t begin,
                      const V4& lo, const V4& hi, int depth, TreeStats& stats) {
    const int count = last - first;
    const auto make_leaf = [&] {
      for (int k = first; k < last; ++k) (*order_)[begin + uint32_t(k)] = s.id[s.list[0][k]];
      return leaf(out, index, lo, hi, begin + uint32_t(first), uint32_t(count), depth, stats);
    };
    if (count == 1) return make_leaf();
    const auto centroid = [&](int a, int k) {
      const int i = s.list[a][k];
      return s.lo[i][a] + s.hi[i][a];
    };
    int axis = 0, split = count / 2;
    // Near the depth limit, the median (as in split()).
    if (depth + int(std::bit_width(uint32_t(count))) + 1 >= kMaxDepth) {
      if (count <= kMaxLeafSize) return make_leaf();
      float longest = -1;
      for (int a = 0; a < 3; ++a) {
        const float e = centroid(a, last - 1) - centroid(a, first);
        if (e > longest) longest = e, axis = a;
      }
    } else {
      // The three axes' sweeps side by side: independent chains of box unions.
      float right_cost[3][kSweepMaxSize];
      V4 acc_lo[3] = {kEmptyLo, kEmptyLo, kEmptyLo}, acc_hi[3] = {kEmptyHi, kEmptyHi, kEmptyHi};
      for (int k = count - 1; k > 0; --k) {
        for (int a = 0; a < 3; ++a) {
          const int i = s.list[a][first + k];
          acc_lo[a] = vmin(acc_lo[a], s.lo[i]), acc_hi[a] = vmax(acc_hi[a], s.hi[i]);
          right_cost[a][k] = half_area_of_some(acc_lo[a], acc_hi[a]) * float(count - k);
        }
      }
      float best = kInf;
      for (int a = 0; a < 3; ++a) acc_lo[a] = kEmptyLo, acc_hi[a] = kEmptyHi;
      float cost[3][kSweepMaxSize];
      for (int k = 1; k < count; ++k) {
        for (int a = 0; a < 3; ++a) {
          const int i = s.list[a][first + k - 1];
          acc_lo[a] = vmin(acc_lo[a], s.lo[i]), acc_hi[a] = vmax(acc_hi[a], s.hi[i]);
          cost[a][k] = half_area_of_some(acc_lo[a], acc_hi[a]) * float(k) + right_cost[a][k];
        }
      }
      // In the order of axes, then positions (the first of equal costs wins).
      for (int a = 0; a < 3; ++a) {
        for (int k = 1; k < count; ++k) {
          const bool better = cost[a][k] < best;  // selects, not branches (see split())
          best = better ? cost[a][k] : best;
          axis = better ? a : axis;
          split = better ? k : split;
        }
      }
      const float area = half_area(lo, hi);
      const float split_cost =
          kTraversalCost + kIntersectionCost * (area > 0 ? best / area : float(count));
      if (count <= kMaxLeafSize && float(count) * kIntersectionCost <= split_cost) {
        return make_leaf();
      }
    }
    // The children's boxes, and the other two lists split stably (branch free: every ref is
    // written to both sides, the side it belongs to advances).
    const int mid = first + split;
    V4 llo = kEmptyLo, lhi = kEmptyHi, rlo = kEmptyLo, rhi = kEmptyHi;
    for (int k = first; k < mid; ++k) {
      const int i = s.list[axis][k];
      s.left[i] = 1;
      llo = vmin(llo, s.lo[i]), lhi = vmax(lhi, s.hi[i]);
    }
    for (int k = mid; k < last; ++k) {
      const int i = s.list[axis][k];
      s.left[i] = 0;
      rlo = vmin(rlo, s.lo[i]), rhi = vmax(rhi, s.hi[i]);
    }
    for (int a = 0; a < 3; ++a) {
      if (a == axis) continue;
      uint8_t* list = s.list[a];
      uint8_t right[kSweepMaxSize];
      int nl = first, nr = 0;
      for (int k = first; k < last; ++k) {
        const uint8_t i = list[k];
        list[nl] = i, right[nr] = i;
        nl += s.left[i], nr += 1 - s.left[i];
      }
      std::copy(right, right + nr, list + mid);
    }
    const uint32_t left =
        sweep_node(out, index + 1, s, first, mid, begin, llo, lhi, depth + 1, stats);
    const uint32_t right =
        sweep_node(out, index + 1 + left, s, mid, last, begin, rlo, rhi, depth + 1, stats);
    out[index] = make_node(lo, hi, index + 1 + left, 0, uint32_t(axis));
    add_inner(lo, hi, stats);
    return 1 + left + right;
  }

  // Uninitialised (only what is used is touched), released early.
  template <class T>
  struct Scratch {
    explicit Scratch(size_t size) : n(size), p(HugePageAllocator<T>().allocate(size)) {}
    ~Scratch() { release(); }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    void release() {
      if (p != nullptr) HugePageAllocator<T>().deallocate(p, n);
      p = nullptr;
    }
    T& operator[](size_t i) { return p[i]; }
    const T& operator[](size_t i) const { return p[i]; }
    T* data() { return p; }
    size_t n;
    T* p;
  };

  size_t count_;
  Scratch<Ref> refs_;
  Bounds root_;
  uint32_t chunk_;
  std::vector<Cursor> cursors_;
  HugeVector<uint32_t>* order_ = nullptr;
};

}  // namespace

Bvh build_bvh(size_t count, const std::function<Box(size_t)>& box_of) {
  const auto start = std::chrono::steady_clock::now();
  Bvh bvh = Builder(count, box_of).run();
  bvh.stats.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return bvh;
}

}  // namespace vsd::bvh
