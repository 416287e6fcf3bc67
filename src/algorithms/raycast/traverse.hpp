// The ray caster's traversals of a BVH over leaf-ordered primitives (SIMD, in traverse.cpp): the
// nearest hit, any hit and every hit of one ray down the 8-wide tree, and the nearest hits of a
// packet of rays down the binary tree. The scene's tree and every CSG mesh leaf's tree are
// traversed by the same code.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/raycast/intersect.hpp"
#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"

namespace vsd::raycast {

struct Shapes;  // ray_scene.hpp

// A tree as the traversals read it. Primitive i of a leaf is prims[i]; a primitive other than a
// triangle is tested through `shapes`, which may be null for a tree of triangles alone.
struct PrimTree {
  const bvh::Node* binary = nullptr;    // for packets; root first
  const bvh::WideNode* wide = nullptr;  // for single rays; null for an empty tree
  const Prim* prims = nullptr;
  const Shapes* shapes = nullptr;
};

// Traversal work of one ray.
struct RayCounts {
  uint32_t nodes = 0, tests = 0;
};

constexpr int kPacket = 16;  // 4 x 4 pixels: one AVX-512 vector, two AVX2 ones

// Whether lane l of a 4 x 4 block's packet (pixel (l % 4, l / 4) of the block) lies in its first
// w x h pixels (a block cut off by the picture's edge).
constexpr bool in_block(int l, int w, int h) { return (l & 3) < w && (l >> 2) < h; }

// Rays traced together (the first `size` lanes), with their hits and counts.
struct Packet {
  Ray ray[kPacket];
  Hit hit[kPacket];
  RayCounts counts[kPacket];
  int size = 0;
};

// A packet as the traversal reads it: rays that share a direction permutation (kx, ky, kz) and a
// culling mode, one lane a ray, as structure of arrays, with their nearest hits so far and their
// counts. A lane with no ray (from `size` on, or one to skip) has t = -inf, so it never enters a
// box.
struct alignas(64) PacketRays {
  float org[3][kPacket], dir[3][kPacket];
  float inv[3][kPacket], s[3][kPacket], tnear[kPacket];  // as Ray's inv, sx sy sz, tnear
  float t[kPacket], u[kPacket], v[kPacket];
  uint32_t prim[kPacket], sub[kPacket];  // sub: as Hit::sub (only a CSG hit reads it)
  uint32_t nodes[kPacket], tests[kPacket];
  int kx = 0, ky = 1, kz = 2;
  int8_t keep_sign = 0;
  int size = 0;
  // The rays the packet was made from, lane by lane, when it was (a Packet's): the tests of
  // shapes other than triangles take them instead of making each lane's ray again.
  const Ray* given = nullptr;
  // Whether every lane has the same origin and tnear (a perspective camera's pixel rays), so that
  // the frustum need not look for their extremes.
  bool shared_origin = false;

  // Lane l's ray, exactly as make_ray builds it from the lane's origin, direction and tnear.
  Ray ray(int l) const {
    return make_ray({org[0][l], org[1][l], org[2][l]}, {dir[0][l], dir[1][l], dir[2][l]}, tnear[l],
                    static_cast<Cull>(keep_sign * kFrontSign));
  }
  Hit hit(int l) const { return {t[l], prim[l], u[l], v[l], sub[l]}; }
  void set_hit(int l, const Hit& h) {
    t[l] = h.t, prim[l] = h.prim, u[l] = h.u, v[l] = h.v, sub[l] = h.sub;
  }
  RayCounts counts(int l) const { return {nodes[l], tests[l]}; }
};

class PixelRays;  // ray_scene.hpp

// The pixel-centre rays of the block of w x h <= 4 x 4 pixels at (x, y) (lane i: pixel
// (x + i % 4, y + i / 4)), with tnear and a first hit distance tmax, each lane's ray bit for bit
// PixelRays::ray's for its pixel; counts zero. False (the packet unusable) when the rays do not
// share a direction permutation or one is invalid: then they go one at a time.
bool pixel_packet(const PixelRays& rays, int x, int y, int w, int h, float tnear, float tmax,
                  Cull cull, PacketRays& packet);

// Where the packets of the tile of pixels [x0, x1) x [y0, y1) begin in the wide tree: the deepest
// node below which lies every box the tile's pixel rays (up to tmax) may enter; bvh::kNoNode when
// they can enter none (an empty tree too).
uint32_t tile_entry(const PrimTree& tree, const PixelRays& rays, int x0, int y0, int x1, int y1,
                    float tnear, float tmax, Cull cull);

// One ray from `start` (a reference into the wide tree: the root 0, or a bvh::Entry's): the
// nearest hit with ray.tnear <= t < hit.t, updating hit (any_hit: any such hit, then stop).
// True if it found one; false for an invalid ray or an empty tree.
bool traverse(const PrimTree& tree, const Ray& ray, Hit& hit, RayCounts& counts, uint32_t start,
              bool any_hit);

// Each valid ray of `rays` from the root, as traverse() takes it alone (the same hit, and counts
// added), several at a time: their steps interleaved, so that one ray's cache misses overlap
// another's work (rays that go nowhere together, on scenes bigger than the caches).
void traverse_many(const PrimTree& tree, std::span<const Ray> rays, std::span<Hit> hits,
                   std::span<RayCounts> counts, bool any_hit);

// Every hit of one ray with ray.tnear <= t < tmax, appended to `out` in no particular order: each
// triangle and polygon hit at most once (so a ray through an edge or a vertex of a consistently
// oriented mesh once in all), a sphere at both roots (once where tangent), a CSG solid at every
// boundary of its result there. ray.tnear may be -inf (the whole line).
void traverse_all(const PrimTree& tree, const Ray& ray, float tmax, std::vector<Hit>& out,
                  RayCounts& counts);

// The packet's rays from `start` (in the wide tree, or in the binary one when the packet's
// direction signs differ across its lanes), each lane getting bit for bit the hit traverse() finds
// for its ray alone. Every lane's tnear must be >= 0 (the camera's rays: the near plane).
void traverse_packet(const PrimTree& tree, PacketRays& packet, const bvh::Entry& start);
// Several packets made ready (pixel_packet) of one axis permutation and culling mode, from the
// same start, each as traverse_packet takes it alone (the same hits and counts), with the walks
// of up to kMaxPacketsTogether of them interleaved (a step of each in turn), so that one packet's
// cache misses overlap the others' work.
constexpr size_t kMaxPacketsTogether = 8;
void traverse_packets(const PrimTree& tree, std::span<PacketRays* const> packets,
                      const bvh::Entry& start);
// The same for up to kPacket rays given one by one, which must share an axis permutation and a
// culling mode.
void traverse_packet(const PrimTree& tree, Packet& packet, const bvh::Entry& start);
// Any hit of each lane's ray (a lane with one gets its hit's prim, and t -inf), the rays down the
// wide tree from `start` together, by their frustum; they must share an axis permutation and a
// culling mode, and have tnear >= 0. False (nothing done) when their direction signs differ.
bool occluded_packet(const PrimTree& tree, Packet& packet, uint32_t start);

}  // namespace vsd::raycast
