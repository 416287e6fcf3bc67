// The camera's rays, one through every pixel centre, cast the fast way: 32 x 32 tiles in parallel
// (oneTBB, in the caller's task arena), each tile starting at the deepest node of the wide tree its
// rays need (none: the tile is background without a ray), its rays in 4 x 4 packets, a row of
// eight packets at a time with their walks interleaved.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "algorithms/raycast/ray_scene.hpp"

namespace vsd::raycast {

constexpr int kTile = 32;

inline int tile_count(const View& view) {
  return ((view.width + kTile - 1) / kTile) * ((view.height + kTile - 1) / kTile);
}

// Calls on_pixel(tile, x, y, hit, counts) once for every pixel, from one task per tile (tile in
// [0, tile_count(view))); hit.prim == kTriangle for the background. An on_pixel with a member
// packet(tile, x, y, w, h, packet) gets each packet's w x h pixels at (x, y) at once instead
// (lane i: pixel (x + i % 4, y + i / 4)). Hits are kept for
// near <= t <= far, t being view-axis depth in the scene's ray space (times its scale). With
// `packets` false each ray goes down the wide tree alone (the same hits: a packet lane finds what
// its ray finds alone).
template <class F>
void cast_primary(const RayScene& scene, const View& view, Cull cull, F&& on_pixel,
                  bool packets = true) {
  const int w = view.width, h = view.height;
  const int tiles_x = (w + kTile - 1) / kTile;
  const PixelRays rays(view, scene.space());
  const auto tnear = float(view.camera.near * scene.space().scale);
  // t < tmax keeps the far plane itself.
  const float tmax = std::nextafter(float(view.camera.far * scene.space().scale),
                                    std::numeric_limits<float>::infinity());
  tbb::parallel_for(0, tile_count(view), [&](int tile) {
    const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
    const int x1 = std::min(w, x0 + kTile), y1 = std::min(h, y0 + kTile);
    // The binary tree (for packets whose direction signs differ) always starts at its root.
    const bvh::Entry start{tile_entry(scene.tree(), rays, x0, y0, x1, y1, tnear, tmax, cull), 0};
    if (start.wide == bvh::kNoNode && scene.planes() == 0) {  // no ray of the tile can hit anything
      const Hit none;
      const RayCounts zero;
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) on_pixel(tile, x, y, none, zero);
      }
      return;
    }
    for (int by = y0; by < y1; by += 4) {
      const int bh = std::min(4, y1 - by);
      // A row of the tile's blocks: those that make packets go down together.
      PacketRays row[kTile / 4];
      PacketRays* together[kTile / 4];
      int blocks = 0, n = 0;
      bool made[kTile / 4];
      for (int bx = x0; bx < x1; bx += 4, ++blocks) {
        const int bw = std::min(4, x1 - bx);
        made[blocks] =
            packets && pixel_packet(rays, bx, by, bw, bh, tnear, tmax, cull, row[blocks]);
        if (made[blocks]) together[n++] = &row[blocks];
      }
      // One permutation for all (else each alone).
      bool same = true;
      for (int k = 1; k < n; ++k)
        same = same && together[k]->kx == together[0]->kx && together[k]->ky == together[0]->ky;
      if (same && n > 0) {
        scene.intersect(std::span<PacketRays* const>(together, size_t(n)), start);
      } else {
        for (int k = 0; k < n; ++k) scene.intersect(*together[k], start);
      }
      for (int b = 0; b < blocks; ++b) {
        const int bx = x0 + 4 * b, bw = std::min(4, x1 - bx);
        if (made[b]) {
          const PacketRays& packet = row[b];
          if constexpr (requires { on_pixel.packet(tile, bx, by, bw, bh, packet); }) {
            on_pixel.packet(tile, bx, by, bw, bh, packet);
          } else {
            for (int l = 0; l < kPacket; ++l) {
              if (in_block(l, bw, bh))
                on_pixel(tile, bx + (l & 3), by + (l >> 2), packet.hit(l), packet.counts(l));
            }
          }
          continue;
        }
        for (int y = by; y < by + bh; ++y) {
          for (int x = bx; x < bx + bw; ++x) {
            Hit hit;
            hit.t = tmax;
            RayCounts counts;
            scene.intersect<false>(rays.ray(x, y, tnear, cull), hit, counts, start.wide);
            on_pixel(tile, x, y, hit, counts);
          }
        }
      }
    }
  });
}

}  // namespace vsd::raycast
