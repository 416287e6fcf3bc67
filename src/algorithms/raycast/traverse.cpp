// The ray caster's traversal of the 8-wide BVH (bvh/wide_bvh.hpp): one ray against all children of
// a node at once, in SIMD with Highway, compiled for every x86 (or other) target Highway knows and
// dispatched at run time to the best one the CPU has — 8 lanes with AVX2 or AVX-512, two passes
// of 4 with SSE4 or NEON.
//
// Ordered traversal (Wald, Benthin, Boulos 2008): the children whose boxes the ray enters before
// the nearest hit so far are sorted by entry distance; the nearest is visited next and the others
// are pushed farthest first with their distances, so a popped entry farther than the hit found
// meanwhile is dropped untouched. The same walk, unordered, collects every hit (the all-hits mode:
// CSG mesh leaves, queries). The slab test is Ize's robust one (intersect.hpp, hit_box), lane by
// lane the same arithmetic: (bound - origin) * inverse, the far distance widened towards +inf.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "algorithms/raycast/traverse.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target

#include <hwy/highway.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <new>
#include <utility>

#include "algorithms/raycast/ray_scene.hpp"
#include "algorithms/raycast/traverse.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsd::raycast::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

enum class Mode { kNearest, kAny, kAll };

// Every hit of leaf primitive i with ray.tnear <= t < tmax, appended to `out`.
template <int KX, int KY, int KZ>
void intersect_prim_all(const PrimTree& tree, const Ray& ray, uint32_t i, float tmax,
                        std::vector<Hit>& out) {
  const Prim& p = tree.prims[i];
  if (p.shape == kTriangle) {
    Hit h;
    h.t = tmax;
    if (intersect_triangle<KX, KY, KZ>(ray, p, i, h)) out.push_back(h);
    return;
  }
  tree.shapes->intersect_all<KX, KY, KZ>(ray, p, i, tmax, out);
}

// A child about to be stacked: its node's four cache lines, or its leaf's primitives, fetched now,
// while its siblings are visited. On scenes bigger than the cache the traversal otherwise waited on
// a node or leaf miss at almost every step.
HWY_INLINE void prefetch_child(const PrimTree& tree, uint32_t ref) {
  if (bvh::is_leaf(ref)) {
    const char* p = reinterpret_cast<const char*>(tree.prims + bvh::leaf_first(ref));
    for (uint32_t b = 0; b < bvh::leaf_count(ref) * sizeof(Prim); b += 64)
      __builtin_prefetch(p + b);
  } else {
    const char* p = reinterpret_cast<const char*>(tree.wide + ref);
    for (size_t b = 0; b < sizeof(bvh::WideNode); b += 64) __builtin_prefetch(p + b);
  }
}

// One ray's walk down the wide tree, a step at a time. kNearest: the nearest hit before hit.t,
// into hit; kAny: any, then stop; kAll: every hit before hit.t, appended to *all (the children's
// order does not matter then, so they are not sorted). traverse_wide takes one ray's steps in a
// row; traverse_interleaved takes several rays' in turn, each ray's the same.
template <Mode kMode, int KX, int KY, int KZ>
struct WideWalk {
  struct Entry {
    uint32_t ref;
    float t;
  };
  // The ray's constants, kept here: the compiler cannot tell that the stores to the hit leave the
  // ray alone, and would reload them on every node.
  float ox, oy, oz, ix, iy, iz, tnear;
  int n0, n1, n2, f0, f1, f2;
  const Ray* ray;
  Hit* hit;
  std::vector<Hit>* all;
  uint32_t ref, visited = 0, tested = 0;
  float t_hit;
  int sp = 0;
  bool found = false;
  Entry stack[(bvh::kWidth - 1) * bvh::kMaxDepth + 1];

  WideWalk(const Ray& r, Hit& h, std::vector<Hit>* a, uint32_t start)
      : ox(r.org.x),
        oy(r.org.y),
        oz(r.org.z),
        ix(r.inv.x),
        iy(r.inv.y),
        iz(r.inv.z),
        tnear(r.tnear),
        n0(r.near[0]),
        n1(r.near[1]),
        n2(r.near[2]),
        f0(r.far[0]),
        f1(r.far[1]),
        f2(r.far[2]),
        ray(&r),
        hit(&h),
        all(a),
        ref(start),
        t_hit(h.t) {}

  // Visits interior node `ref`: false when no child may be entered (then pop()), else ref is the
  // child to visit next (the nearest) and the others are stacked.
  HWY_INLINE bool node(const PrimTree& tree) {
    const hn::CappedTag<float, bvh::kWidth> d;
    const size_t lanes = hn::Lanes(d);
    const auto widen = hn::Set(d, kSlabWiden), widen_negative = hn::Set(d, kSlabWidenNegative);
    const auto vox = hn::Set(d, ox), voy = hn::Set(d, oy), voz = hn::Set(d, oz);
    const auto vix = hn::Set(d, ix), viy = hn::Set(d, iy), viz = hn::Set(d, iz);
    const auto vtnear = hn::Set(d, tnear);
    const bvh::WideNode& n = tree.wide[ref];
    ++visited;
    alignas(64) float enter[bvh::kWidth];
    uint32_t bits = 0;
    const auto tmax = hn::Set(d, t_hit);
    for (size_t i = 0; i < bvh::kWidth; i += lanes) {
      const auto nx = hn::Mul(hn::Sub(hn::Load(d, n.box[n0] + i), vox), vix);
      const auto ny = hn::Mul(hn::Sub(hn::Load(d, n.box[n1] + i), voy), viy);
      const auto nz = hn::Mul(hn::Sub(hn::Load(d, n.box[n2] + i), voz), viz);
      const auto fx = hn::Mul(hn::Sub(hn::Load(d, n.box[f0] + i), vox), vix);
      const auto fy = hn::Mul(hn::Sub(hn::Load(d, n.box[f1] + i), voy), viy);
      const auto fz = hn::Mul(hn::Sub(hn::Load(d, n.box[f2] + i), voz), viz);
      const auto in = hn::Max(hn::Max(nx, ny), hn::Max(nz, vtnear));
      const auto leave = hn::Min(hn::Min(fx, fy), fz);
      const auto out = hn::Max(hn::Mul(leave, widen), hn::Mul(leave, widen_negative));
      hn::Store(in, d, enter + i);
      uint8_t mask[8] = {};
      hn::StoreMaskBits(d, hn::Le(in, hn::Min(out, tmax)), mask);
      bits |= uint32_t(mask[0]) << i;
    }
    if (bits == 0) return false;
    int k = std::countr_zero(bits);
    bits &= bits - 1;
    if (bits == 0) {  // one child: no ordering, no stack
      ref = n.child[k];
      return true;
    }
    if constexpr (kMode == Mode::kAll) {
      ref = n.child[k];
      for (; bits != 0; bits &= bits - 1) {
        const int j = std::countr_zero(bits);
        prefetch_child(tree, n.child[j]);
        stack[sp++] = {n.child[j], enter[j]};
      }
      return true;
    }
    // Two or more: insertion sort by entry distance, farthest first, then push all but the
    // nearest, which is visited next.
    Entry hits[bvh::kWidth];
    int m = 0;
    for (;;) {
      const Entry e{n.child[k], enter[k]};
      int j = m++;
      for (; j > 0 && hits[j - 1].t < e.t; --j) hits[j] = hits[j - 1];
      hits[j] = e;
      if (bits == 0) break;
      k = std::countr_zero(bits);
      bits &= bits - 1;
    }
    for (int j = 0; j + 1 < m; ++j) {
      prefetch_child(tree, hits[j].ref);
      stack[sp++] = hits[j];
    }
    ref = hits[m - 1].ref;
    return true;
  }

  // Tests leaf `ref`'s primitives: false when the walk is over (kAny: a hit found).
  HWY_INLINE bool leaf(const PrimTree& tree) {
    const uint32_t first = bvh::leaf_first(ref), end = first + bvh::leaf_count(ref);
    tested += end - first;
    if constexpr (kMode == Mode::kAll) {
      const size_t before = all->size();
      for (uint32_t i = first; i < end; ++i)
        intersect_prim_all<KX, KY, KZ>(tree, *ray, i, t_hit, *all);
      found = found || all->size() > before;
    } else {
      for (uint32_t i = first; i < end; ++i) {
        if (intersect_prim<KX, KY, KZ>(tree, *ray, i, *hit)) {
          found = true;
          if constexpr (kMode == Mode::kAny) break;
        }
      }
      t_hit = hit->t;
      if (kMode == Mode::kAny && found) return false;
    }
    return true;
  }

  // Takes the next stacked child that may hold a nearer hit into ref: false when none is left.
  HWY_INLINE bool pop() {
    do {
      if (sp == 0) return false;
      --sp;
    } while (stack[sp].t > t_hit);
    ref = stack[sp].ref;
    return true;
  }

  void add_counts(RayCounts& counts) const {
    counts.nodes += visited;
    counts.tests += tested;
  }
};

// One ray down the wide tree from `start`, as WideWalk says.
template <Mode kMode, int KX, int KY, int KZ>
bool traverse_wide(const PrimTree& tree, const Ray& ray, Hit& hit, std::vector<Hit>* all,
                   RayCounts& counts, uint32_t start) {
  WideWalk<kMode, KX, KY, KZ> w(ray, hit, all, start);
  for (;;) {
    bool down = true;
    while (down && !bvh::is_leaf(w.ref)) down = w.node(tree);
    if (down && !w.leaf(tree)) break;
    if (!w.pop()) break;
  }
  w.add_counts(counts);
  return w.found;
}

// Up to kInterleave rays of one axis permutation down the wide tree from the root, each exactly
// as traverse_wide takes it (the same nodes in the same order, the same hit), a step of each in
// turn. One ray's walk is a chain of dependent loads, and on a scene bigger than the caches each
// is a miss; with several rays in turn, the node a ray goes to next (fetched when it was chosen)
// arrives while the others are worked on.
constexpr int kInterleave = 16;
template <Mode kMode, int KX, int KY, int KZ>
void traverse_interleaved(const PrimTree& tree, const Ray* rays, Hit* hits, RayCounts* counts,
                          const uint32_t* which, int n) {
  using Walk = WideWalk<kMode, KX, KY, KZ>;
  alignas(Walk) unsigned char room[kInterleave][sizeof(Walk)];
  Walk* walk[kInterleave];
  RayCounts* count[kInterleave];
  for (int k = 0; k < n; ++k) {
    walk[k] = new (room[k]) Walk(rays[which[k]], hits[which[k]], nullptr, 0);
    count[k] = &counts[which[k]];
  }
  int live = n;
  while (live > 0) {
    for (int k = 0; k < live;) {
      Walk& w = *walk[k];
      // One step: a node, or a leaf and the pop after it (or the pop after a node that leads
      // nowhere).
      bool more = true;
      if (!bvh::is_leaf(w.ref)) {
        if (w.node(tree)) {
          prefetch_child(tree, w.ref);
          ++k;
          continue;
        }
      } else if (!w.leaf(tree)) {
        more = false;
      }
      if (more && w.pop()) {
        prefetch_child(tree, w.ref);
        ++k;
        continue;
      }
      w.add_counts(*count[k]);
      // This walk is over: the last live one takes its place.
      std::swap(walk[k], walk[live - 1]);
      std::swap(count[k], count[live - 1]);
      --live;
    }
  }
}

// The mask's lanes as bits (lane i: bit i), for up to 16 lanes.
template <class D, class M>
uint32_t mask_bits(D d, M m) {
  uint8_t bytes[8] = {};
  hn::StoreMaskBits(d, m, bytes);
  return uint32_t(bytes[0]) | uint32_t(bytes[1]) << 8;
}

// Lanes [g, g + Lanes(d)) of `bits` as a mask.
template <class D>
auto bits_mask(D d, uint32_t bits, size_t g) {
  const uint32_t mine = (bits >> g) & ((1u << hn::Lanes(d)) - 1);
  const uint8_t bytes[8] = {uint8_t(mine), uint8_t(mine >> 8)};
  return hn::LoadMaskBits(d, bytes);
}

// Woop's test of one triangle against the lanes in `lanes_in` (those whose rays entered the leaf's
// box), the same float operations in the same order as intersect_triangle, so each lane's answer is
// bit for bit the single ray's. Lanes with an edge function exactly 0 take the scalar test (its
// exact fallback and tie rule).
template <int KX, int KY, int KZ>
void packet_triangle(PacketRays& p, const Prim& tri, uint32_t index, uint32_t lanes_in) {
  const hn::CappedTag<float, kPacket> d;
  const size_t lanes = hn::Lanes(d);
  const auto zero = hn::Zero(d);
  const int8_t keep = p.keep_sign;
  uint32_t exact = 0;
  for (size_t g = 0; g < kPacket; g += lanes) {
    const auto okx = hn::Load(d, p.org[KX] + g), oky = hn::Load(d, p.org[KY] + g);
    const auto okz = hn::Load(d, p.org[KZ] + g);
    const auto sx = hn::Load(d, p.s[0] + g), sy = hn::Load(d, p.s[1] + g);
    const auto sz = hn::Load(d, p.s[2] + g);
    const auto Az = hn::Sub(hn::Set(d, tri.a[KZ]), okz), Bz = hn::Sub(hn::Set(d, tri.b[KZ]), okz);
    const auto Cz = hn::Sub(hn::Set(d, tri.c[KZ]), okz);
    const auto ax = hn::Sub(hn::Sub(hn::Set(d, tri.a[KX]), okx), hn::Mul(sx, Az));
    const auto ay = hn::Sub(hn::Sub(hn::Set(d, tri.a[KY]), oky), hn::Mul(sy, Az));
    const auto bx = hn::Sub(hn::Sub(hn::Set(d, tri.b[KX]), okx), hn::Mul(sx, Bz));
    const auto by = hn::Sub(hn::Sub(hn::Set(d, tri.b[KY]), oky), hn::Mul(sy, Bz));
    const auto cx = hn::Sub(hn::Sub(hn::Set(d, tri.c[KX]), okx), hn::Mul(sx, Cz));
    const auto cy = hn::Sub(hn::Sub(hn::Set(d, tri.c[KY]), oky), hn::Mul(sy, Cz));
    const auto u = hn::Sub(hn::Mul(cx, by), hn::Mul(cy, bx));
    const auto v = hn::Sub(hn::Mul(ax, cy), hn::Mul(ay, cx));
    const auto w = hn::Sub(hn::Mul(bx, ay), hn::Mul(by, ax));
    const auto is_zero = hn::Or(hn::Or(hn::Eq(u, zero), hn::Eq(v, zero)), hn::Eq(w, zero));
    const auto neg = hn::Or(hn::Or(hn::Lt(u, zero), hn::Lt(v, zero)), hn::Lt(w, zero));
    const auto pos = hn::Or(hn::Or(hn::Gt(u, zero), hn::Gt(v, zero)), hn::Gt(w, zero));
    const auto det = hn::Add(hn::Add(u, v), w);
    auto ok = hn::Not(hn::Or(is_zero, hn::And(neg, pos)));
    if (keep > 0) ok = hn::And(ok, hn::Gt(det, zero));
    if (keep < 0) ok = hn::AndNot(hn::Gt(det, zero), ok);
    const auto T = hn::Add(hn::Add(hn::Mul(u, hn::Mul(sz, Az)), hn::Mul(v, hn::Mul(sz, Bz))),
                           hn::Mul(w, hn::Mul(sz, Cz)));
    const auto rcp = hn::Div(hn::Set(d, 1.0f), det);
    const auto t = hn::Mul(T, rcp);
    const auto t_hit = hn::Load(d, p.t + g);
    ok = hn::And(ok, hn::And(hn::Ge(t, hn::Load(d, p.tnear + g)), hn::Lt(t, t_hit)));
    // Only lanes whose ray entered the leaf's box: a ray alone would not test the triangle.
    ok = hn::And(ok, bits_mask(d, lanes_in, g));
    exact |= mask_bits(d, is_zero) << g;
    if (hn::AllFalse(d, ok)) continue;
    hn::Store(hn::IfThenElse(ok, t, t_hit), d, p.t + g);
    hn::Store(hn::IfThenElse(ok, hn::Mul(v, rcp), hn::Load(d, p.u + g)), d, p.u + g);
    hn::Store(hn::IfThenElse(ok, hn::Mul(w, rcp), hn::Load(d, p.v + g)), d, p.v + g);
    const hn::RebindToUnsigned<decltype(d)> du;
    const auto prim = hn::Load(du, p.prim + g);
    hn::Store(hn::IfThenElse(hn::RebindMask(du, ok), hn::Set(du, index), prim), du, p.prim + g);
  }
  for (exact &= lanes_in; exact != 0; exact &= exact - 1) {
    const int l = std::countr_zero(exact);
    Hit h = p.hit(l);
    if (intersect_triangle<KX, KY, KZ>(p.ray(l), tri, index, h)) p.set_hit(l, h);
  }
}

// Each lane's own slab test of the box (slab s: box[s], as Node::box), the same arithmetic as
// hit_box's: the lanes whose rays enter it before their nearest hit, as bits. Their visits
// (`node`) or their tests (a leaf of `tests` primitives) are counted, in SIMD.
HWY_INLINE uint32_t packet_enters(PacketRays& p, const float (&box)[6], bool node, uint32_t tests) {
  const hn::CappedTag<float, kPacket> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const size_t lanes = hn::Lanes(d);
  const auto widen = hn::Set(d, kSlabWiden);
  uint32_t bits = 0;
  for (size_t g = 0; g < kPacket; g += lanes) {
    auto in = hn::Load(d, p.tnear + g), out = hn::Set(d, std::numeric_limits<float>::infinity());
    for (int k = 0; k < 3; ++k) {
      const auto o = hn::Load(d, p.org[k] + g), inv = hn::Load(d, p.inv[k] + g);
      const auto t0 = hn::Mul(hn::Sub(hn::Set(d, box[k]), o), inv);
      const auto t1 = hn::Mul(hn::Sub(hn::Set(d, box[3 + k]), o), inv);
      in = hn::Max(in, hn::Min(t0, t1));
      out = hn::Min(out, hn::Max(t0, t1));
    }
    out = hn::Mul(out, widen);
    const auto entered = hn::Le(in, hn::Min(out, hn::Load(d, p.t + g)));
    bits |= mask_bits(d, entered) << g;
    const auto counted = hn::RebindMask(du, entered);
    if (node) {
      const auto visits = hn::Load(du, p.nodes + g);
      hn::Store(hn::IfThenElse(counted, hn::Add(visits, hn::Set(du, 1u)), visits), du, p.nodes + g);
    }
    if (tests != 0) {
      const auto t = hn::Load(du, p.tests + g);
      hn::Store(hn::IfThenElse(counted, hn::Add(t, hn::Set(du, tests)), t), du, p.tests + g);
    }
  }
  return bits;
}

// The leaf primitives [first, end) against the lanes in `lanes_in`.
template <int KX, int KY, int KZ>
HWY_INLINE void packet_leaf(const PrimTree& tree, PacketRays& p, uint32_t first, uint32_t end,
                            uint32_t lanes_in) {
  for (uint32_t i = first; i < end; ++i) {
    const Prim& prim = tree.prims[i];
    if (prim.shape == kTriangle) {
      packet_triangle<KX, KY, KZ>(p, prim, i, lanes_in);
      continue;
    }
    for (uint32_t b = lanes_in; b != 0; b &= b - 1) {
      const int l = std::countr_zero(b);
      Hit h = p.hit(l);
      const bool hit = p.given != nullptr
                           ? tree.shapes->intersect<KX, KY, KZ>(p.given[l], prim, i, h)
                           : tree.shapes->intersect<KX, KY, KZ>(p.ray(l), prim, i, h);
      if (hit) p.set_hit(l, h);
    }
  }
}

// Packet traversal of the binary tree (I. Wald, P. Slusallek, C. Benthin, M. Wagner,
// "Interactive Rendering with Coherent Ray Tracing", Eurographics 2001; BVH packets as in
// S. Boulos et al., "Packet-based Whitted and Distribution Ray Tracing", GI 2007): a node is
// visited when any lane's ray enters its box before that lane's nearest hit; the near child (by
// the first ray's direction on the split axis) goes first. The slab test takes the min and max
// of both slabs per lane, which for each lane equals the near/far choice of hit_box bit for bit.
template <int KX, int KY, int KZ>
void traverse_packet(const PrimTree& tree, PacketRays& p, uint32_t start) {
  const bvh::Node* nodes = tree.binary;
  const bool neg[3] = {p.dir[0][0] < 0, p.dir[1][0] < 0, p.dir[2][0] < 0};
  uint32_t stack[bvh::kMaxDepth];
  int sp = 0;
  uint32_t index = start;
  for (;;) {
    const bvh::Node& n = nodes[index];
    const uint32_t bits = packet_enters(p, n.box, true, n.count);
    if (bits != 0) {
      if (n.count == 0) {
        uint32_t first = index + 1, second = n.offset;
        if (neg[n.axis]) std::swap(first, second);
        stack[sp++] = second;
        index = first;
        continue;
      }
      packet_leaf<KX, KY, KZ>(tree, p, n.offset, n.offset + n.count, bits);
    }
    if (sp == 0) break;
    index = stack[--sp];
  }
}

// A packet's rays as one frustum for the wide tree's boxes, by interval arithmetic (I. Wald,
// S. Boulos, P. Shirley, "Ray Tracing Deformable Scenes Using Dynamic Bounding Volume
// Hierarchies", ACM TOG 26(1), 2007): per axis the origin coordinate that gives the least near (or
// the greatest far) slab distance over the lanes, and the range of the lanes' inverse directions,
// which must have one sign. Each float operation rounds monotonically, so the bounds hold for
// every lane's own float slab test: no box a lane would enter is ever found missed.
struct PacketFrustum {
  float o_near[3], o_far[3], inv_lo[3], inv_hi[3], tnear;
  int near_slab[3], far_slab[3];

  // From the lanes of `active` (not 0); false when a direction's sign differs across them.
  bool make(const PacketRays& p, uint32_t active) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const hn::CappedTag<float, kPacket> d;
    const size_t lanes = hn::Lanes(d);
    // The least and greatest of v over the lanes with a ray.
    const auto extremes = [&](const float* v, float& lo, float& hi) {
      auto mn = hn::Set(d, kInf), mx = hn::Set(d, -kInf);
      for (size_t g = 0; g < kPacket; g += lanes) {
        const auto m = bits_mask(d, active, g);
        const auto x = hn::Load(d, v + g);
        mn = hn::Min(mn, hn::IfThenElse(m, x, hn::Set(d, kInf)));
        mx = hn::Max(mx, hn::IfThenElse(m, x, hn::Set(d, -kInf)));
      }
      lo = hn::GetLane(hn::MinOfLanes(d, mn)), hi = hn::GetLane(hn::MaxOfLanes(d, mx));
    };
    for (int k = 0; k < 3; ++k) {
      float o_min = p.org[k][0], o_max = o_min;
      if (!p.shared_origin) extremes(p.org[k], o_min, o_max);
      extremes(p.inv[k], inv_lo[k], inv_hi[k]);
      if (!(inv_lo[k] > 0) && !(inv_hi[k] < 0)) return false;  // the signs differ
      const bool positive = inv_lo[k] > 0;
      near_slab[k] = positive ? k : 3 + k, far_slab[k] = positive ? 3 + k : k;
      o_near[k] = positive ? o_max : o_min, o_far[k] = positive ? o_min : o_max;
    }
    tnear = p.tnear[0];
    float unused;
    if (!p.shared_origin) extremes(p.tnear, tnear, unused);
    return true;
  }

  // The children of n that some lane may enter before t_max, as bits, with their least entry
  // distances in enter.
  HWY_INLINE uint32_t children(const bvh::WideNode& n, float t_max, float* enter) const {
    const hn::CappedTag<float, bvh::kWidth> d8;
    const size_t lanes8 = hn::Lanes(d8);
    const auto widen = hn::Set(d8, kSlabWiden), widen_negative = hn::Set(d8, kSlabWidenNegative);
    const auto tmax = hn::Set(d8, t_max);
    uint32_t bits = 0;
    for (size_t i = 0; i < bvh::kWidth; i += lanes8) {
      auto in = hn::Set(d8, tnear), out = hn::Set(d8, std::numeric_limits<float>::infinity());
      for (int k = 0; k < 3; ++k) {
        const auto lo = hn::Set(d8, inv_lo[k]), hi = hn::Set(d8, inv_hi[k]);
        const auto xn = hn::Sub(hn::Load(d8, n.box[near_slab[k]] + i), hn::Set(d8, o_near[k]));
        const auto xf = hn::Sub(hn::Load(d8, n.box[far_slab[k]] + i), hn::Set(d8, o_far[k]));
        in = hn::Max(in, hn::Min(hn::Mul(xn, lo), hn::Mul(xn, hi)));
        out = hn::Min(out, hn::Max(hn::Mul(xf, lo), hn::Mul(xf, hi)));
      }
      out = hn::Max(hn::Mul(out, widen), hn::Mul(out, widen_negative));
      hn::Store(in, d8, enter + i);
      bits |= mask_bits(d8, hn::Le(in, hn::Min(out, tmax))) << i;
    }
    return bits;
  }
};

// The lanes that hold a ray (t > -inf), as bits.
inline uint32_t active_lanes(const PacketRays& p) {
  const hn::CappedTag<float, kPacket> d;
  const size_t lanes = hn::Lanes(d);
  uint32_t active = 0;
  for (size_t g = 0; g < kPacket; g += lanes) {
    active |= mask_bits(d, hn::Ne(hn::Load(d, p.t + g),
                                  hn::Set(d, -std::numeric_limits<float>::infinity())))
              << g;
  }
  return active;
}

// Frustum traversal of the wide tree (A. Reshetov, A. Soupikov, J. Hurley, "Multi-Level Ray
// Tracing Algorithm", SIGGRAPH 2005; interval arithmetic as in I. Wald, S. Boulos, P. Shirley,
// "Ray Tracing Deformable Scenes Using Dynamic Bounding Volume Hierarchies", ACM TOG 26(1), 2007):
// for a coherent packet whose rays' directions have one sign per axis, one SIMD pass tests all
// eight children of a node against the whole packet at once, from the extremes of the lanes'
// origins and inverse directions. The bounds are conservative for the lanes' own float slab tests
// (every float operation rounds monotonically, so the extremes' results bound every lane's), so
// no child a lane would enter is skipped. Children are visited nearest bound first; at a leaf each
// lane takes the exact slab test of the leaf's box, and the lanes that enter it test its
// primitives, as in traverse_packet. kAnyHit: a lane that finds a hit (its prim set) stops there
// (its t becomes -inf), and the packet stops when all have. False (nothing done) when the signs
// differ across the packet or the start is a leaf. FrustumWalk is that walk a step at a time:
// traverse_frustum takes one packet's steps in a row, traverse_frustum_interleaved several
// packets' in turn.
template <int KX, int KY, int KZ, bool kAnyHit>
struct FrustumWalk {
  struct Entry {
    uint32_t ref;
    float t;
    uint32_t box;  // where the child's box is: its parent's index x kWidth + its slot
  };
  PacketRays* p;
  PacketFrustum frustum;
  uint32_t active;
  float t_max;  // the farthest nearest hit of any lane: a box entered beyond it holds nothing
  uint32_t visited = 0;
  int sp = 0;
  Entry cur;
  // Room for a node's children placed on top before the nearest is taken off again.
  static constexpr int kStack = (bvh::kWidth - 1) * bvh::kMaxDepth + bvh::kWidth;
  Entry* stack;

  // Starts at `start` with `room` (kStack entries) for the stack: false (the walk unusable) when
  // the signs differ across the packet or the start is a leaf; `done` when no lane holds a ray.
  bool begin(PacketRays& packet, Entry* room, uint32_t start, bool& done) {
    p = &packet;
    stack = room;
    done = false;
    if (bvh::is_leaf(start)) return false;
    active = active_lanes(packet);
    if (active == 0) return done = true;
    if (!frustum.make(packet, active)) return false;
    t_max = farthest_hit();
    cur = {start, 0, 0};
    return true;
  }
  // The farthest nearest hit of any lane.
  float farthest_hit() const {
    const hn::CappedTag<float, kPacket> d;
    const size_t lanes = hn::Lanes(d);
    auto m = hn::Load(d, p->t);
    for (size_t g = lanes; g < kPacket; g += lanes) m = hn::Max(m, hn::Load(d, p->t + g));
    return hn::GetLane(hn::MaxOfLanes(d, m));
  }
  // Visits interior node cur: false when no child may be entered (then pop()), else cur is the
  // nearest child and the others are stacked.
  HWY_INLINE bool node(const PrimTree& tree) {
    const bvh::WideNode& n = tree.wide[cur.ref];
    ++visited;
    alignas(64) float enter[bvh::kWidth];
    uint32_t bits = frustum.children(n, t_max, enter);
    if (bits == 0) return false;
    // Nearest bound first: the children are sorted on top of the stack, farthest first, and the
    // nearest is taken off again.
    Entry* top = stack + sp;
    int m = 0;
    for (; bits != 0; bits &= bits - 1) {
      const int k = std::countr_zero(bits);
      const Entry e{n.child[k], enter[k], cur.ref * bvh::kWidth + uint32_t(k)};
      prefetch_child(tree, e.ref);
      int j = m++;
      for (; j > 0 && top[j - 1].t < e.t; --j) top[j] = top[j - 1];
      top[j] = e;
    }
    sp += m - 1;
    cur = top[m - 1];
    return true;
  }
  // Leaf cur: each lane's own slab test of its box, as traverse_packet's, and its primitives for
  // the lanes that enter it. False when the walk is over (kAnyHit: every lane has a hit).
  HWY_INLINE bool leaf(const PrimTree& tree) {
    const bvh::WideNode& n = tree.wide[cur.box / bvh::kWidth];
    float box[6];
    for (int k = 0; k < 6; ++k) box[k] = n.box[k][cur.box % bvh::kWidth];
    const uint32_t count = bvh::leaf_count(cur.ref);
    const uint32_t in_bits = packet_enters(*p, box, false, count);
    if (in_bits == 0) return true;
    const uint32_t first = bvh::leaf_first(cur.ref);
    packet_leaf<KX, KY, KZ>(tree, *p, first, first + count, in_bits);
    if constexpr (kAnyHit) {
      bool all = true;
      for (uint32_t b = active; b != 0; b &= b - 1) {
        const int l = std::countr_zero(b);
        if (p->prim[l] != kTriangle) p->t[l] = -std::numeric_limits<float>::infinity();
        all = all && p->prim[l] != kTriangle;
      }
      if (all) return false;
    }
    t_max = farthest_hit();
    return true;
  }
  // Takes the next stacked child that may still be entered before t_max into cur: false when
  // none is left.
  HWY_INLINE bool pop() {
    do {
      if (sp == 0) return false;
      --sp;
    } while (stack[sp].t > t_max);
    cur = stack[sp];
    return true;
  }
  void finish() const {
    for (uint32_t b = active; b != 0; b &= b - 1) p->nodes[std::countr_zero(b)] += visited;
  }
};

// One packet's walk, its steps in a row.
template <int KX, int KY, int KZ, bool kAnyHit = false>
bool traverse_frustum(const PrimTree& tree, PacketRays& p, uint32_t start) {
  using Walk = FrustumWalk<KX, KY, KZ, kAnyHit>;
  Walk w;
  typename Walk::Entry stack[Walk::kStack];
  bool done;
  if (!w.begin(p, stack, start, done)) return false;
  if (done) return true;
  for (;;) {
    bool down = true;
    while (down && !bvh::is_leaf(w.cur.ref)) down = w.node(tree);
    if (down && !w.leaf(tree)) break;
    if (!w.pop()) break;
  }
  w.finish();
  return true;
}

// Up to kMaxPacketsTogether packets of one axis permutation from `start`, each exactly as
// traverse_frustum takes it, a step of each in turn: the nodes one packet goes to next (fetched
// when chosen) arrive while the others are worked on. Bit k of the result is set for each packet
// it took (where traverse_frustum would have returned true).
constexpr int kInterleavePackets = int(kMaxPacketsTogether);
template <int KX, int KY, int KZ>
uint32_t traverse_frustum_interleaved(const PrimTree& tree, PacketRays* const* packets, int n,
                                      uint32_t start) {
  using Walk = FrustumWalk<KX, KY, KZ, false>;
  Walk walks[kInterleavePackets];
  typename Walk::Entry stacks[kInterleavePackets][Walk::kStack];
  Walk* live[kInterleavePackets];
  int m = 0;
  uint32_t taken = 0;
  for (int k = 0; k < n; ++k) {
    bool done;
    if (!walks[k].begin(*packets[k], stacks[k], start, done)) continue;
    taken |= 1u << k;
    if (!done) live[m++] = &walks[k];
  }
  while (m > 0) {
    for (int k = 0; k < m;) {
      Walk& w = *live[k];
      bool more = true;
      if (!bvh::is_leaf(w.cur.ref)) {
        if (w.node(tree)) {
          ++k;
          continue;
        }
      } else if (!w.leaf(tree)) {
        more = false;
      }
      if (more && w.pop()) {
        ++k;
        continue;
      }
      w.finish();
      live[k] = live[--m];
    }
  }
  return taken;
}

// The deepest wide node below which lies every box some lane of `corners` may enter, descending
// while exactly one child's box may be entered (bvh::kNoNode: none may be). The corners' lanes
// bound a whole tile's rays (tile_entry), so the tile's packets can start there.
uint32_t TileEntry(const PrimTree& tree, const PacketRays& corners) {
  PacketFrustum frustum;
  if (!frustum.make(corners, active_lanes(corners))) return 0;  // signs differ: the root
  alignas(64) float enter[bvh::kWidth];
  uint32_t ref = 0;
  for (;;) {
    const bvh::WideNode& n = tree.wide[ref];
    const uint32_t bits = frustum.children(n, corners.t[0], enter);
    if (bits == 0) return bvh::kNoNode;
    if ((bits & (bits - 1)) != 0) return ref;
    const uint32_t child = n.child[std::countr_zero(bits)];
    if (bvh::is_leaf(child)) return ref;
    ref = child;
  }
}

void TraversePackets(const PrimTree& tree, PacketRays* const* packets, int n,
                     const bvh::Entry& start) {
  Ray permutation;
  permutation.kx = packets[0]->kx, permutation.ky = packets[0]->ky, permutation.kz = packets[0]->kz;
  with_permutation(permutation, [&]<int KX, int KY, int KZ>() {
    const uint32_t taken = tree.wide == nullptr ? 0u
                                                : traverse_frustum_interleaved<KX, KY, KZ>(
                                                      tree, packets, n, start.wide);
    for (int k = 0; k < n; ++k) {
      if (!(taken >> k & 1)) traverse_packet<KX, KY, KZ>(tree, *packets[k], start.binary);
    }
  });
}

void TraversePacket(const PrimTree& tree, PacketRays& packet, const bvh::Entry& start) {
  Ray permutation;
  permutation.kx = packet.kx, permutation.ky = packet.ky, permutation.kz = packet.kz;
  with_permutation(permutation, [&]<int KX, int KY, int KZ>() {
    if (tree.wide == nullptr || !traverse_frustum<KX, KY, KZ>(tree, packet, start.wide))
      traverse_packet<KX, KY, KZ>(tree, packet, start.binary);
  });
}

bool OccludedPacket(const PrimTree& tree, PacketRays& packet, uint32_t start) {
  Ray permutation;
  permutation.kx = packet.kx, permutation.ky = packet.ky, permutation.kz = packet.kz;
  return with_permutation(permutation, [&]<int KX, int KY, int KZ>() {
    return tree.wide != nullptr && traverse_frustum<KX, KY, KZ, true>(tree, packet, start);
  });
}

// Lane l of a packet of pixel rays: pixel (x + l % 4, y + l / 4).
alignas(64) constexpr double kLaneX[16] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3};
alignas(64) constexpr double kLaneY[16] = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3};
static_assert(kPacket == 16);

// PixelRays::ray for 16 pixels at once: the same double arithmetic, rounded to float, then
// make_ray's, lane by lane the same operations.
bool PixelPacket(const PixelRays& rays, int x, int y, int w, int h, float tnear, float tmax,
                 Cull cull, PacketRays& p) {
  const hn::CappedTag<double, kPacket> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const size_t lanes = hn::Lanes(dd);
  const PixelRays::Steps& st = rays.steps();
  const auto px = hn::Set(dd, double(x)), py = hn::Set(dd, double(y));
  // A perspective view's rays share their origin: with ox and oy zero, org + ox X + oy Y is the
  // same double in every lane (X, Y >= 0, so ox X and oy Y are zeros of ox's and oy's signs).
  bool shared_origin = true;
  for (int k = 0; k < 3; ++k) shared_origin = shared_origin && st.ox[k] == 0 && st.oy[k] == 0;
  p.shared_origin = shared_origin;
  if (shared_origin) {
    const hn::CappedTag<float, kPacket> d;
    for (int k = 0; k < 3; ++k) {
      const auto o = float(st.org[k] + st.ox[k] * double(x) + st.oy[k] * double(y));
      for (size_t g = 0; g < kPacket; g += hn::Lanes(d)) hn::Store(hn::Set(d, o), d, p.org[k] + g);
    }
  }
  // Lanes g.. of a coordinate, an affine function of the pixel, in double, rounded to float.
  const auto affine = [&](size_t g, double at0, double step_x, double step_y) {
    const auto X = hn::Add(px, hn::Load(dd, kLaneX + g)), Y = hn::Add(py, hn::Load(dd, kLaneY + g));
    return hn::DemoteTo(df, hn::Add(hn::Add(hn::Set(dd, at0), hn::Mul(hn::Set(dd, step_x), X)),
                                    hn::Mul(hn::Set(dd, step_y), Y)));
  };
#if HWY_TARGET == HWY_SCALAR
  for (size_t g = 0; g < kPacket; g += lanes) {
    for (int k = 0; k < 3; ++k) {
      if (!shared_origin) hn::Store(affine(g, st.org[k], st.ox[k], st.oy[k]), df, p.org[k] + g);
      hn::Store(affine(g, st.dir[k], st.dx[k], st.dy[k]), df, p.dir[k] + g);
    }
  }
#else
  // Two double vectors make one float vector, stored whole: the loads below then read what one
  // store wrote (a load spanning two narrower stores waits for both: a fifth of this function's
  // time).
  const hn::CappedTag<float, kPacket> df2;
  for (size_t g = 0; g < kPacket; g += 2 * lanes) {
    for (int k = 0; k < 3; ++k) {
      if (!shared_origin) {
        hn::Store(hn::Combine(df2, affine(g + lanes, st.org[k], st.ox[k], st.oy[k]),
                              affine(g, st.org[k], st.ox[k], st.oy[k])),
                  df2, p.org[k] + g);
      }
      hn::Store(hn::Combine(df2, affine(g + lanes, st.dir[k], st.dx[k], st.dy[k]),
                            affine(g, st.dir[k], st.dx[k], st.dy[k])),
                df2, p.dir[k] + g);
    }
  }
#endif
  // The permutation of lane 0's ray (make_ray's); every lane must have it, and be valid (checked
  // below for every lane: a NaN here gives some permutation, and the packet is refused).
  const glm::vec3 d0(p.dir[0][0], p.dir[1][0], p.dir[2][0]);
  int kx, ky, kz;
  ray_permutation(d0, kx, ky, kz);
  p.kx = kx, p.ky = ky, p.kz = kz;
  p.keep_sign = static_cast<int8_t>(static_cast<int>(cull) * kFrontSign);
  const hn::CappedTag<float, kPacket> d;
  const size_t fl = hn::Lanes(d);
  const auto tiny = hn::Set(d, 1e-30f), zero = hn::Zero(d);
  const auto limit = hn::Set(d, std::numeric_limits<float>::max());
  bool together = true;
  for (size_t g = 0; g < kPacket; g += fl) {
    const auto dx = hn::Load(d, p.dir[0] + g), dy = hn::Load(d, p.dir[1] + g);
    const auto dz = hn::Load(d, p.dir[2] + g);
    const auto ax = hn::Abs(dx), ay = hn::Abs(dy), az = hn::Abs(dz);
    // Finite and not zero (make_ray's `valid`), origins finite too.
    auto ok = hn::And(hn::And(hn::Le(ax, limit), hn::Le(ay, limit)), hn::Le(az, limit));
    ok = hn::And(ok, hn::Or(hn::Or(hn::Gt(ax, zero), hn::Gt(ay, zero)), hn::Gt(az, zero)));
    for (int k = 0; k < 3; ++k) ok = hn::And(ok, hn::Le(hn::Abs(hn::Load(d, p.org[k] + g)), limit));
    // make_ray's kz: x if |x| > |y| and |x| > |z|; else y if |y| > |z|; else z.
    const auto x_most = hn::And(hn::Gt(ax, ay), hn::Gt(ax, az));
    const auto y_most = hn::AndNot(hn::Gt(ax, ay), hn::Gt(ay, az));
    const auto same_kz = kz == 0 ? x_most : kz == 1 ? y_most : hn::Not(hn::Or(x_most, y_most));
    const auto dkz = kz == 0 ? dx : kz == 1 ? dy : dz;
    const auto sign = d0[kz] < 0 ? hn::Lt(dkz, zero) : hn::Not(hn::Lt(dkz, zero));
    together = together && hn::AllTrue(d, hn::And(ok, hn::And(same_kz, sign)));
    const auto dkx = kx == 0 ? dx : kx == 1 ? dy : dz;
    const auto dky = ky == 0 ? dx : ky == 1 ? dy : dz;
    hn::Store(hn::Div(dkx, dkz), d, p.s[0] + g);
    hn::Store(hn::Div(dky, dkz), d, p.s[1] + g);
    const auto rcp_kz = hn::Div(hn::Set(d, 1.0f), dkz);
    hn::Store(rcp_kz, d, p.s[2] + g);
    const hn::Vec<decltype(d)> dirs[3] = {dx, dy, dz};
    for (int k = 0; k < 3; ++k) {
      // The dominant component is no tiny one (unless the whole direction is): its inverse is
      // 1 / it, already there.
      if (k == kz && hn::AllTrue(d, hn::Gt(hn::Abs(dkz), tiny))) {
        hn::Store(rcp_kz, d, p.inv[k] + g);
        continue;
      }
      // make_ray's replacement of a zero or tiny component, then 1 / it.
      const auto zero_as = hn::Set(d, k == ky ? -1e-30f : 1e-30f);
      const auto c = dirs[k];
      const auto small = hn::IfThenElse(hn::Eq(c, zero), zero_as, hn::CopySign(tiny, c));
      const auto safe = hn::IfThenElse(hn::Gt(hn::Abs(c), tiny), c, small);
      hn::Store(hn::Div(hn::Set(d, 1.0f), safe), d, p.inv[k] + g);
    }
  }
  if (!together) return false;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  p.size = kPacket;
  for (int l = 0; l < kPacket; ++l) {
    const bool in = in_block(l, w, h);
    p.tnear[l] = tnear;
    p.t[l] = in ? tmax : -kInf;
    p.prim[l] = kTriangle;
    p.u[l] = p.v[l] = 0;
    p.sub[l] = 0;
    p.nodes[l] = p.tests[l] = 0;
  }
  return true;
}

bool Traverse(const PrimTree& tree, const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start,
              bool any_hit) {
  return with_permutation(ray, [&]<int KX, int KY, int KZ>() {
    return any_hit
               ? traverse_wide<Mode::kAny, KX, KY, KZ>(tree, ray, hit, nullptr, counts, start)
               : traverse_wide<Mode::kNearest, KX, KY, KZ>(tree, ray, hit, nullptr, counts, start);
  });
}

// The valid rays [0, n) from the root, each as Traverse gives it, kInterleave of one axis
// permutation at a time.
void TraverseMany(const PrimTree& tree, const Ray* rays, Hit* hits, RayCounts* counts, size_t n,
                  bool any_hit) {
  constexpr size_t kChunk = 256;
  for (size_t first = 0; first < n; first += kChunk) {
    const size_t end = std::min(n, first + kChunk);
    // By permutation (with_permutation's numbering), in order.
    uint32_t by[6][kChunk];
    int count[6] = {};
    for (size_t i = first; i < end; ++i) {
      const Ray& r = rays[i];
      if (!r.valid) continue;
      const int c = r.kz * 2 + (r.kx == (r.kz + 1) % 3 ? 0 : 1);
      by[c][count[c]++] = uint32_t(i);
    }
    for (int c = 0; c < 6; ++c) {
      for (int k = 0; k < count[c]; k += kInterleave) {
        const int m = std::min(kInterleave, count[c] - k);
        with_permutation(rays[by[c][k]], [&]<int KX, int KY, int KZ>() {
          if (any_hit) {
            traverse_interleaved<Mode::kAny, KX, KY, KZ>(tree, rays, hits, counts, by[c] + k, m);
          } else {
            traverse_interleaved<Mode::kNearest, KX, KY, KZ>(tree, rays, hits, counts, by[c] + k,
                                                             m);
          }
        });
      }
    }
  }
}

void TraverseAll(const PrimTree& tree, const Ray& ray, float tmax, std::vector<Hit>& out,
                 RayCounts& counts) {
  with_permutation(ray, [&]<int KX, int KY, int KZ>() {
    Hit bound;
    bound.t = tmax;
    traverse_wide<Mode::kAll, KX, KY, KZ>(tree, ray, bound, &out, counts, 0);
  });
}

}  // namespace vsd::raycast::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsd::raycast {

HWY_EXPORT(Traverse);
HWY_EXPORT(TraverseMany);
HWY_EXPORT(TraverseAll);
HWY_EXPORT(TraversePacket);
HWY_EXPORT(TraversePackets);
HWY_EXPORT(PixelPacket);
HWY_EXPORT(TileEntry);
HWY_EXPORT(OccludedPacket);

uint32_t tile_entry(const PrimTree& tree, const PixelRays& rays, int x0, int y0, int x1, int y1,
                    float tnear, float tmax, Cull cull) {
  if (tree.wide == nullptr) return bvh::kNoNode;
  // Each coordinate of a pixel ray's direction and origin is affine in the pixel's position,
  // evaluated in double and rounded to float, and each step rounds monotonically, so over the
  // tile it takes its extremes at the corner pixels; so do the inverse directions.
  PacketRays corners;
  const int xs[4] = {x0, x1 - 1, x0, x1 - 1}, ys[4] = {y0, y0, y1 - 1, y1 - 1};
  Ray r[4];
  for (int c = 0; c < 4; ++c) {
    r[c] = rays.ray(xs[c], ys[c], tnear, cull);
    if (!r[c].valid) return 0;
  }
  for (int l = 0; l < kPacket; ++l) {  // the corners, then copies of them without a ray
    const Ray& c = r[l % 4];
    for (int k = 0; k < 3; ++k) {
      corners.org[k][l] = c.org[k], corners.dir[k][l] = c.dir[k], corners.inv[k][l] = c.inv[k];
    }
    corners.tnear[l] = tnear;
    corners.t[l] = l < 4 ? tmax : -std::numeric_limits<float>::infinity();
  }
  return HWY_DYNAMIC_DISPATCH(TileEntry)(tree, corners);
}

void traverse_packet(const PrimTree& tree, PacketRays& packet, const bvh::Entry& start) {
  HWY_DYNAMIC_DISPATCH(TraversePacket)(tree, packet, start);
}

void traverse_packets(const PrimTree& tree, std::span<PacketRays* const> packets,
                      const bvh::Entry& start) {
  for (size_t first = 0; first < packets.size(); first += kMaxPacketsTogether) {
    const size_t n = std::min(packets.size() - first, kMaxPacketsTogether);
    HWY_DYNAMIC_DISPATCH(TraversePackets)(tree, packets.data() + first, int(n), start);
  }
}

namespace {

// A packet given ray by ray as the traversal reads it; lanes without a valid ray have t = -inf.
PacketRays packed(const Packet& packet) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  PacketRays p;
  const Ray& r0 = packet.ray[0];
  p.kx = r0.kx, p.ky = r0.ky, p.kz = r0.kz, p.keep_sign = r0.keep_sign;
  p.size = packet.size;
  p.given = packet.ray;
  for (int l = 0; l < kPacket; ++l) {
    const bool in = l < packet.size && packet.ray[l].valid;
    const Ray& r = packet.ray[in ? l : 0];
    for (int k = 0; k < 3; ++k)
      p.org[k][l] = r.org[k], p.dir[k][l] = r.dir[k], p.inv[k][l] = r.inv[k];
    p.s[0][l] = r.sx, p.s[1][l] = r.sy, p.s[2][l] = r.sz;
    p.tnear[l] = r.tnear;
    p.set_hit(l, in ? packet.hit[l] : Hit{});
    if (!in) p.t[l] = -kInf;
    p.nodes[l] = p.tests[l] = 0;
  }
  return p;
}

// The packet's hits (as PacketRays found them) and counts back into `packet`.
void unpack(const PacketRays& p, Packet& packet) {
  for (int l = 0; l < packet.size; ++l) {
    if (!packet.ray[l].valid) continue;
    packet.hit[l] = p.hit(l);
    packet.counts[l].nodes += p.nodes[l];
    packet.counts[l].tests += p.tests[l];
  }
}

}  // namespace

void traverse_packet(const PrimTree& tree, Packet& packet, const bvh::Entry& start) {
  PacketRays p = packed(packet);
  traverse_packet(tree, p, start);
  unpack(p, packet);
}

bool occluded_packet(const PrimTree& tree, Packet& packet, uint32_t start) {
  PacketRays p = packed(packet);
  if (!HWY_DYNAMIC_DISPATCH(OccludedPacket)(tree, p, start)) return false;
  unpack(p, packet);
  return true;
}

bool pixel_packet(const PixelRays& rays, int x, int y, int w, int h, float tnear, float tmax,
                  Cull cull, PacketRays& packet) {
  return HWY_DYNAMIC_DISPATCH(PixelPacket)(rays, x, y, w, h, tnear, tmax, cull, packet);
}

bool traverse(const PrimTree& tree, const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start,
              bool any_hit) {
  if (!ray.valid || tree.wide == nullptr) return false;
  return HWY_DYNAMIC_DISPATCH(Traverse)(tree, ray, hit, counts, start, any_hit);
}

void traverse_many(const PrimTree& tree, std::span<const Ray> rays, std::span<Hit> hits,
                   std::span<RayCounts> counts, bool any_hit) {
  if (tree.wide == nullptr) return;
  HWY_DYNAMIC_DISPATCH(TraverseMany)
  (tree, rays.data(), hits.data(), counts.data(), rays.size(), any_hit);
}

void traverse_all(const PrimTree& tree, const Ray& ray, float tmax, std::vector<Hit>& out,
                  RayCounts& counts) {
  if (!ray.valid || tree.wide == nullptr) return;
  HWY_DYNAMIC_DISPATCH(TraverseAll)(tree, ray, tmax, out, counts);
}

}  // namespace vsd::raycast
#endif
