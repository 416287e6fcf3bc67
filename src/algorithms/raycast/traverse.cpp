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

#include <bit>
#include <limits>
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

// One ray down the wide tree. kNearest: the nearest hit before hit.t, into hit; kAny: any, then
// stop; kAll: every hit before hit.t, appended to *all (the children's order does not matter then,
// so they are not sorted).
template <Mode kMode, int KX, int KY, int KZ>
bool traverse_wide(const PrimTree& tree, const Ray& ray, Hit& hit, std::vector<Hit>* all,
                   RayCounts& counts, uint32_t start) {
  const hn::CappedTag<float, bvh::kWidth> d;
  const size_t lanes = hn::Lanes(d);
  const auto widen = hn::Set(d, kSlabWiden), widen_negative = hn::Set(d, kSlabWidenNegative);
  const auto ox = hn::Set(d, ray.org.x), oy = hn::Set(d, ray.org.y), oz = hn::Set(d, ray.org.z);
  const auto ix = hn::Set(d, ray.inv.x), iy = hn::Set(d, ray.inv.y), iz = hn::Set(d, ray.inv.z);
  const auto tnear = hn::Set(d, ray.tnear);
  const bvh::WideNode* nodes = tree.wide;
  // Kept in locals: the compiler cannot tell that the stores to `hit` and `counts` leave the ray
  // alone, and would reload these on every node.
  const int n0 = ray.near[0], n1 = ray.near[1], n2 = ray.near[2];
  const int f0 = ray.far[0], f1 = ray.far[1], f2 = ray.far[2];
  uint32_t visited = 0, tested = 0;
  float t_hit = hit.t;

  struct Entry {
    uint32_t ref;
    float t;
  };
  Entry stack[(bvh::kWidth - 1) * bvh::kMaxDepth + 1];
  int sp = 0;
  bool found = false;
  uint32_t ref = start;
  for (;;) {
    while (!bvh::is_leaf(ref)) {
      const bvh::WideNode& n = nodes[ref];
      ++visited;
      alignas(64) float enter[bvh::kWidth];
      uint32_t bits = 0;
      const auto tmax = hn::Set(d, t_hit);
      for (size_t i = 0; i < bvh::kWidth; i += lanes) {
        const auto nx = hn::Mul(hn::Sub(hn::Load(d, n.box[n0] + i), ox), ix);
        const auto ny = hn::Mul(hn::Sub(hn::Load(d, n.box[n1] + i), oy), iy);
        const auto nz = hn::Mul(hn::Sub(hn::Load(d, n.box[n2] + i), oz), iz);
        const auto fx = hn::Mul(hn::Sub(hn::Load(d, n.box[f0] + i), ox), ix);
        const auto fy = hn::Mul(hn::Sub(hn::Load(d, n.box[f1] + i), oy), iy);
        const auto fz = hn::Mul(hn::Sub(hn::Load(d, n.box[f2] + i), oz), iz);
        const auto in = hn::Max(hn::Max(nx, ny), hn::Max(nz, tnear));
        const auto leave = hn::Min(hn::Min(fx, fy), fz);
        const auto out = hn::Max(hn::Mul(leave, widen), hn::Mul(leave, widen_negative));
        hn::Store(in, d, enter + i);
        uint8_t mask[8] = {};
        hn::StoreMaskBits(d, hn::Le(in, hn::Min(out, tmax)), mask);
        bits |= uint32_t(mask[0]) << i;
      }
      if (bits == 0) goto pop;
      int k = std::countr_zero(bits);
      bits &= bits - 1;
      if (bits == 0) {  // one child: no ordering, no stack
        ref = n.child[k];
        continue;
      }
      if constexpr (kMode == Mode::kAll) {
        ref = n.child[k];
        for (; bits != 0; bits &= bits - 1) {
          const int j = std::countr_zero(bits);
          stack[sp++] = {n.child[j], enter[j]};
        }
        continue;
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
      for (int j = 0; j + 1 < m; ++j) stack[sp++] = hits[j];
      ref = hits[m - 1].ref;
    }
    {
      const uint32_t first = bvh::leaf_first(ref), end = first + bvh::leaf_count(ref);
      tested += end - first;
      if constexpr (kMode == Mode::kAll) {
        const size_t before = all->size();
        for (uint32_t i = first; i < end; ++i)
          intersect_prim_all<KX, KY, KZ>(tree, ray, i, t_hit, *all);
        found = found || all->size() > before;
      } else {
        for (uint32_t i = first; i < end; ++i) {
          if (intersect_prim<KX, KY, KZ>(tree, ray, i, hit)) {
            found = true;
            if constexpr (kMode == Mode::kAny) break;
          }
        }
        t_hit = hit.t;
        if (kMode == Mode::kAny && found) break;
      }
    }
  pop:
    do {
      if (sp == 0) goto done;
      --sp;
    } while (stack[sp].t > t_hit);
    ref = stack[sp].ref;
  }
done:
  counts.nodes += visited;
  counts.tests += tested;
  return found;
}

// The packet's rays as structure of arrays, one lane a ray; a lane whose ray is missing or invalid
// has t = -inf, so it never enters a box.
struct alignas(64) PacketSoA {
  float org[3][kPacket], inv[3][kPacket], s[3][kPacket], tnear[kPacket];
  float t[kPacket], u[kPacket], v[kPacket];
  uint32_t prim[kPacket], sub[kPacket];  // sub: as Hit::sub (only a CSG hit reads it)
};

// Woop's test of one triangle against the lanes in `lanes_in` (those whose rays entered the leaf's
// box), the same float operations in the same order as intersect_triangle, so each lane's answer is
// bit for bit the single ray's. Lanes with an edge function exactly 0 take the scalar test (its
// exact fallback and tie rule).
template <int KX, int KY, int KZ>
void packet_triangle(const Packet& packet, PacketSoA& p, const Prim& tri, uint32_t index,
                     uint32_t lanes_in) {
  const hn::CappedTag<float, kPacket> d;
  const size_t lanes = hn::Lanes(d);
  const auto zero = hn::Zero(d);
  const int8_t keep = packet.ray[0].keep_sign;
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
    const auto in_bits = uint8_t((lanes_in >> g) & ((1u << lanes) - 1));
    ok = hn::And(ok, hn::LoadMaskBits(d, &in_bits));
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d, is_zero, bits);
    exact |= uint32_t(bits[0]) << g;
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
    Hit h{p.t[l], p.prim[l], p.u[l], p.v[l], p.sub[l]};
    if (intersect_triangle<KX, KY, KZ>(packet.ray[l], tri, index, h)) {
      p.t[l] = h.t, p.prim[l] = h.prim, p.u[l] = h.u, p.v[l] = h.v, p.sub[l] = h.sub;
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
void traverse_packet(const PrimTree& tree, Packet& packet, uint32_t start) {
  const hn::CappedTag<float, kPacket> d;
  const size_t lanes = hn::Lanes(d);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const auto widen = hn::Set(d, kSlabWiden);
  PacketSoA p;
  for (int l = 0; l < kPacket; ++l) {
    const bool in = l < packet.size;
    const Ray& r = packet.ray[in ? l : 0];
    for (int k = 0; k < 3; ++k) p.org[k][l] = r.org[k], p.inv[k][l] = r.inv[k];
    p.s[0][l] = r.sx, p.s[1][l] = r.sy, p.s[2][l] = r.sz;
    p.tnear[l] = r.tnear;
    p.t[l] = in ? packet.hit[l].t : -kInf;
    p.prim[l] = in ? packet.hit[l].prim : kTriangle;
    p.u[l] = in ? packet.hit[l].u : 0;
    p.v[l] = in ? packet.hit[l].v : 0;
    p.sub[l] = in ? packet.hit[l].sub : 0;
  }
  const bvh::Node* nodes = tree.binary;
  const Prim* prims = tree.prims;
  const bool neg[3] = {packet.ray[0].dir.x < 0, packet.ray[0].dir.y < 0, packet.ray[0].dir.z < 0};
  uint32_t visited[kPacket] = {}, tested[kPacket] = {};
  uint32_t stack[bvh::kMaxDepth];
  int sp = 0;
  uint32_t index = start;
  for (;;) {
    const bvh::Node& n = nodes[index];
    uint32_t bits = 0;
    for (size_t g = 0; g < kPacket; g += lanes) {
      auto in = hn::Load(d, p.tnear + g), out = hn::Set(d, kInf);
      for (int k = 0; k < 3; ++k) {
        const auto o = hn::Load(d, p.org[k] + g), inv = hn::Load(d, p.inv[k] + g);
        const auto t0 = hn::Mul(hn::Sub(hn::Set(d, n.box[k]), o), inv);
        const auto t1 = hn::Mul(hn::Sub(hn::Set(d, n.box[3 + k]), o), inv);
        in = hn::Max(in, hn::Min(t0, t1));
        out = hn::Min(out, hn::Max(t0, t1));
      }
      out = hn::Mul(out, widen);
      uint8_t mask[8] = {};
      hn::StoreMaskBits(d, hn::Le(in, hn::Min(out, hn::Load(d, p.t + g))), mask);
      bits |= uint32_t(mask[0]) << g;
    }
    if (bits != 0) {
      for (uint32_t b = bits; b != 0; b &= b - 1) ++visited[std::countr_zero(b)];
      if (n.count == 0) {
        uint32_t first = index + 1, second = n.offset;
        if (neg[n.axis]) std::swap(first, second);
        stack[sp++] = second;
        index = first;
        continue;
      }
      for (uint32_t b = bits; b != 0; b &= b - 1) tested[std::countr_zero(b)] += n.count;
      for (uint32_t i = n.offset, end = n.offset + n.count; i < end; ++i) {
        const Prim& prim = prims[i];
        if (prim.shape == kTriangle) {
          packet_triangle<KX, KY, KZ>(packet, p, prim, i, bits);
          continue;
        }
        for (uint32_t b = bits; b != 0; b &= b - 1) {
          const int l = std::countr_zero(b);
          Hit h{p.t[l], p.prim[l], p.u[l], p.v[l], p.sub[l]};
          if (tree.shapes->intersect<KX, KY, KZ>(packet.ray[l], prim, i, h)) {
            p.t[l] = h.t, p.prim[l] = h.prim, p.u[l] = h.u, p.v[l] = h.v, p.sub[l] = h.sub;
          }
        }
      }
    }
    if (sp == 0) break;
    index = stack[--sp];
  }
  for (int l = 0; l < packet.size; ++l) {
    packet.hit[l] = Hit{p.t[l], p.prim[l], p.u[l], p.v[l], p.sub[l]};
    packet.counts[l].nodes += visited[l];
    packet.counts[l].tests += tested[l];
  }
}

void TraversePacket(const PrimTree& tree, Packet& packet, uint32_t start) {
  with_permutation(packet.ray[0], [&]<int KX, int KY, int KZ>() {
    traverse_packet<KX, KY, KZ>(tree, packet, start);
  });
}

bool Traverse(const PrimTree& tree, const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start,
              bool any_hit) {
  return with_permutation(ray, [&]<int KX, int KY, int KZ>() {
    return any_hit
               ? traverse_wide<Mode::kAny, KX, KY, KZ>(tree, ray, hit, nullptr, counts, start)
               : traverse_wide<Mode::kNearest, KX, KY, KZ>(tree, ray, hit, nullptr, counts, start);
  });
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
HWY_EXPORT(TraverseAll);
HWY_EXPORT(TraversePacket);

void traverse_packet(const PrimTree& tree, Packet& packet, uint32_t start) {
  HWY_DYNAMIC_DISPATCH(TraversePacket)(tree, packet, start);
}

bool traverse(const PrimTree& tree, const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start,
              bool any_hit) {
  if (!ray.valid || tree.wide == nullptr) return false;
  return HWY_DYNAMIC_DISPATCH(Traverse)(tree, ray, hit, counts, start, any_hit);
}

void traverse_all(const PrimTree& tree, const Ray& ray, float tmax, std::vector<Hit>& out,
                  RayCounts& counts) {
  if (!ray.valid || tree.wide == nullptr) return;
  HWY_DYNAMIC_DISPATCH(TraverseAll)(tree, ray, tmax, out, counts);
}

}  // namespace vsd::raycast
#endif
