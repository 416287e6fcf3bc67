// Binned SAH BVH build (Wald 2007, see bvh.hpp).
//
// Each node bins its primitives' centroids into kBins equal slots per axis, keeping per bin the
// primitive bounds and the count, in one sequential pass; the sweep over bin borders gives the SAH
// cost of every candidate split; a partition and one more pass give the children their bounds.
// Large nodes bin in parallel (parallel_reduce) and the two subtrees of a node build in parallel
// (parallel_invoke). The build writes temporary nodes in any order; a depth-first pass then lays
// them out (left child next, right child by index), so the result is the same for every thread
// count.
#include "algorithms/raycast/bvh.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

namespace vsd::raycast {

namespace {

constexpr uint32_t kParallelSubtree = 4096;  // smaller subtrees build on one thread
constexpr uint32_t kParallelBinning = 16384;

// Four floats in one register (GCC/Clang vector extension, portable across targets): box
// arithmetic on x, y, z at once; lane 3 is ignored.
using V4 = float __attribute__((vector_size(16)));
inline V4 vmin(V4 a, V4 b) { return a < b ? a : b; }
inline V4 vmax(V4 a, V4 b) { return a > b ? a : b; }
inline V4 v4(const glm::vec3& v) { return V4{v.x, v.y, v.z, 0.0f}; }
inline glm::vec3 vec3(V4 v) { return {v[0], v[1], v[2]}; }
inline float half_area(V4 lo, V4 hi) {
  const V4 e = hi - lo;
  return e[0] >= 0 ? e[0] * e[1] + e[1] * e[2] + e[2] * e[0] : 0.0f;  // 0 for an empty box
}
constexpr float kInf = std::numeric_limits<float>::infinity();

// A primitive's box and index, moved (not indexed) by the partitions so every pass is sequential.
// Centroids are kept doubled (lo + hi), which saves a multiply and bins the same.
struct Ref {
  V4 lo, hi;
  uint32_t id() const { return std::bit_cast<uint32_t>(lo[3]); }
  V4 centroid2() const { return lo + hi; }
};
static_assert(sizeof(Ref) == 32);

// Trivial, so the array of them (sized for the worst case) is left untouched beyond the nodes made.
struct TmpNode {
  glm::vec3 lo, hi;
  uint32_t left;   // inner node: the children are left and left + 1 in the temporary array
  uint32_t begin;  // leaf
  uint32_t count;  // > 0: leaf
  int axis;
};

struct Bin {
  V4 lo, hi;
  uint32_t count;
};

// Only the n bins per axis a node uses are initialised.
struct Bins {
  int n;
  Bin bin[3][kBins];
  explicit Bins(int bins) : n(bins) {
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < n; ++k)
        bin[a][k] = {V4{kInf, kInf, kInf, kInf}, -V4{kInf, kInf, kInf, kInf}, 0};
    }
  }
  void merge(const Bins& o) {
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < n; ++k) {
        bin[a][k].lo = vmin(bin[a][k].lo, o.bin[a][k].lo);
        bin[a][k].hi = vmax(bin[a][k].hi, o.bin[a][k].hi);
        bin[a][k].count += o.bin[a][k].count;
      }
    }
  }
};

// Maps a (doubled) centroid to its bin on each axis; small nodes use fewer bins than kBins.
struct Binner {
  V4 lo, scale;
  int n;
  Binner(V4 centroid_lo, V4 centroid_hi, uint32_t count)
      : lo(centroid_lo), scale{0, 0, 0, 0}, n(int(std::min<uint32_t>(kBins, count + 4))) {
    const V4 extent = centroid_hi - centroid_lo;
    for (int a = 0; a < 3; ++a) {
      scale[a] = extent[a] > 0 ? float(n) * (1.0f - 1e-6f) / extent[a] : 0.0f;
    }
  }
  int bin(float c, int a) const { return std::clamp(int((c - lo[a]) * scale[a]), 0, n - 1); }
};

class Builder {
 public:
  Builder(size_t count, const std::function<Box(size_t)>& box_of)
      : refs_(count), nodes_(std::max<size_t>(1, 2 * count)) {
    tbb::parallel_for(size_t(0), count, [&](size_t i) {
      const Box b = box_of(i);
      const glm::vec3 lo = b.lo, hi = b.hi;
      refs_[i] = Ref{V4{lo.x, lo.y, lo.z, std::bit_cast<float>(uint32_t(i))}, v4(hi)};
    });
  }

  Bvh run() {
    Bvh bvh;
    if (refs_.empty()) return bvh;
    V4 lo = V4{kInf, kInf, kInf, kInf}, hi = -lo, clo = lo, chi = hi;
    for (const Ref& r : refs_) {
      lo = vmin(lo, r.lo), hi = vmax(hi, r.hi);
      clo = vmin(clo, r.centroid2()), chi = vmax(chi, r.centroid2());
    }
    next_ = 1;
    build(0, 0, uint32_t(refs_.size()), lo, hi, clo, chi, 0);
    bvh.nodes.reserve(next_.load());
    root_area_ = half_area(v4(nodes_[0].lo), v4(nodes_[0].hi));
    flatten(0, 0, bvh);
    bvh.order.resize(refs_.size());
    for (size_t i = 0; i < refs_.size(); ++i) bvh.order[i] = refs_[i].id();
    bvh.stats.nodes = bvh.nodes.size();
    return bvh;
  }

 private:
  void bin_range(uint32_t begin, uint32_t end, const Binner& binner, Bins& bins) const {
    for (uint32_t i = begin; i < end; ++i) {
      const Ref& r = refs_[i];
      const V4 c = r.centroid2();
      for (int a = 0; a < 3; ++a) {
        Bin& b = bins.bin[a][binner.bin(c[a], a)];
        b.lo = vmin(b.lo, r.lo);
        b.hi = vmax(b.hi, r.hi);
        ++b.count;
      }
    }
  }

  // [lo, hi]: the primitives' bounds; [clo, chi]: their (doubled) centroids' bounds.
  void build(uint32_t node, uint32_t begin, uint32_t end, V4 lo, V4 hi, V4 clo, V4 chi, int depth) {
    TmpNode& n = nodes_[node];
    n.lo = vec3(lo);
    n.hi = vec3(hi);
    n.count = 0;
    const uint32_t count = end - begin;
    const auto make_leaf = [&] {
      n.begin = begin;
      n.count = count;
    };
    if (count <= 1) return make_leaf();

    // Near the depth limit, split at the median instead, which bounds the remaining depth.
    const bool median = depth + int(std::bit_width(count)) + 1 >= kMaxDepth;
    const Binner binner(clo, chi, count);
    const int nb = binner.n;
    int axis = -1, split = 0;
    float best = kInf;
    if (!median) {
      Bins bins(nb);
      if (count >= kParallelBinning) {
        bins = tbb::parallel_reduce(
            tbb::blocked_range<uint32_t>(begin, end, 4096), Bins(nb),
            [&](const tbb::blocked_range<uint32_t>& r, Bins acc) {
              bin_range(r.begin(), r.end(), binner, acc);
              return acc;
            },
            [](Bins a, const Bins& b) {
              a.merge(b);
              return a;
            });
      } else {
        bin_range(begin, end, binner, bins);
      }
      for (int a = 0; a < 3; ++a) {
        if (!(chi[a] > clo[a])) continue;
        // Sweep from the right, keeping the right side's area * count, then from the left; empty
        // bins change neither side.
        float right_cost[kBins];
        V4 acc_lo = V4{kInf, kInf, kInf, kInf}, acc_hi = -acc_lo;
        uint32_t c = 0;
        float cost_here = 0;
        for (int k = nb - 1; k > 0; --k) {
          const Bin& b = bins.bin[a][k];
          if (b.count > 0) {
            acc_lo = vmin(acc_lo, b.lo), acc_hi = vmax(acc_hi, b.hi);
            c += b.count;
            cost_here = half_area(acc_lo, acc_hi) * float(c);
          }
          right_cost[k] = cost_here;
        }
        acc_lo = V4{kInf, kInf, kInf, kInf}, acc_hi = -acc_lo;
        c = 0;
        cost_here = 0;
        for (int k = 1; k < nb; ++k) {
          const Bin& b = bins.bin[a][k - 1];
          if (b.count > 0) {
            acc_lo = vmin(acc_lo, b.lo), acc_hi = vmax(acc_hi, b.hi);
            c += b.count;
            cost_here = half_area(acc_lo, acc_hi) * float(c);
          }
          const float cost = cost_here + right_cost[k];
          if (c > 0 && c < count && cost < best) best = cost, axis = a, split = k;
        }
      }
    }
    const float area = half_area(lo, hi);
    const float split_cost =
        kTraversalCost + kIntersectionCost * (area > 0 ? best / area : float(count));
    if (axis >= 0 && count <= kMaxLeafSize && float(count) * kIntersectionCost <= split_cost) {
      return make_leaf();
    }
    const auto first = refs_.begin() + begin, last = refs_.begin() + end;
    uint32_t mid;
    if (axis >= 0) {
      mid = uint32_t(std::partition(first, last,
                                    [&](const Ref& r) {
                                      return binner.bin(r.centroid2()[axis], axis) < split;
                                    }) -
                     refs_.begin());
    } else {
      if (count <= kMaxLeafSize) return make_leaf();  // all centroids equal: SAH cannot split
      // The object median along the longest centroid axis.
      const V4 e = chi - clo;
      axis = e[0] >= e[1] && e[0] >= e[2] ? 0 : (e[1] >= e[2] ? 1 : 2);
      mid = begin + count / 2;
      std::nth_element(first, refs_.begin() + mid, last, [&](const Ref& p, const Ref& q) {
        const float cp = p.centroid2()[axis], cq = q.centroid2()[axis];
        return cp < cq || (cp == cq && p.id() < q.id());
      });
    }
    const V4 inf = V4{kInf, kInf, kInf, kInf};
    V4 llo = inf, lhi = -inf, lclo = inf, lchi = -inf;
    V4 rlo = inf, rhi = -inf, rclo = inf, rchi = -inf;
    for (uint32_t i = begin; i < mid; ++i) {
      const Ref& r = refs_[i];
      llo = vmin(llo, r.lo), lhi = vmax(lhi, r.hi);
      lclo = vmin(lclo, r.centroid2()), lchi = vmax(lchi, r.centroid2());
    }
    for (uint32_t i = mid; i < end; ++i) {
      const Ref& r = refs_[i];
      rlo = vmin(rlo, r.lo), rhi = vmax(rhi, r.hi);
      rclo = vmin(rclo, r.centroid2()), rchi = vmax(rchi, r.centroid2());
    }
    n.axis = axis;
    n.left = next_.fetch_add(2);
    const uint32_t left = n.left, right = n.left + 1;
    auto build_left = [&] { build(left, begin, mid, llo, lhi, lclo, lchi, depth + 1); };
    auto build_right = [&] { build(right, mid, end, rlo, rhi, rclo, rchi, depth + 1); };
    if (count >= kParallelSubtree) {
      tbb::parallel_invoke(build_left, build_right);
    } else {
      build_left();
      build_right();
    }
  }

  void flatten(uint32_t tmp, size_t depth, Bvh& bvh) {
    const TmpNode& t = nodes_[tmp];
    const size_t index = bvh.nodes.size();
    const glm::vec3 lo = t.lo, hi = t.hi;
    bvh.nodes.push_back(Node{{lo.x, lo.y, lo.z, hi.x, hi.y, hi.z}, 0, 0, 0});
    BvhStats& s = bvh.stats;
    s.max_depth = std::max(s.max_depth, depth);
    const double rel = root_area_ > 0 ? double(half_area(v4(t.lo), v4(t.hi))) / root_area_ : 1.0;
    if (t.count > 0) {
      bvh.nodes[index].offset = t.begin;
      bvh.nodes[index].count = uint16_t(t.count);
      ++s.leaves;
      s.max_leaf = std::max<size_t>(s.max_leaf, t.count);
      s.sah_cost += rel * kIntersectionCost * t.count;
      return;
    }
    s.sah_cost += rel * kTraversalCost;
    bvh.nodes[index].axis = uint16_t(t.axis);
    flatten(t.left, depth + 1, bvh);
    bvh.nodes[index].offset = uint32_t(bvh.nodes.size());
    flatten(t.left + 1, depth + 1, bvh);
  }

  HugeVector<Ref> refs_;
  // Sized for the worst case (2n - 1 nodes) and left uninitialised: only the nodes made are
  // touched.
  struct Scratch {
    explicit Scratch(size_t size) : n(size), p(HugePageAllocator<TmpNode>().allocate(size)) {}
    ~Scratch() { HugePageAllocator<TmpNode>().deallocate(p, n); }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    TmpNode& operator[](size_t i) { return p[i]; }
    size_t n;
    TmpNode* p;
  } nodes_;
  std::atomic<uint32_t> next_{0};
  double root_area_ = 0;
};

}  // namespace

Bvh build_bvh(size_t count, const std::function<Box(size_t)>& box_of) {
  const auto start = std::chrono::steady_clock::now();
  Bvh bvh = Builder(count, box_of).run();
  bvh.stats.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return bvh;
}

}  // namespace vsd::raycast
