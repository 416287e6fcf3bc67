// SceneQuery's rays as the ray caster's tests take them (query.cpp), the runs of a batch that go
// down the tree as one packet, and the order that makes runs of an incoherent batch coherent.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/raycast/ray_scene.hpp"
#include "vsd/query.hpp"

namespace vsd::raycast {

// The ray for the float tests and its bounds: tnear rounded down, hit.t just above tmax rounded
// up (the traversal keeps t < hit.t, so tmax stays inclusive). Invalid (no hit) for a NaN bound
// or tnear > tmax.
struct QueryRay {
  Ray ray;
  float tmax;
};

// `space`: the ray caster's (RayScene::space), which the origin moves into before rounding; its
// distances are the world's times its scale.
QueryRay prepare_query(const vsd::Ray& r, const RaySpace& space);

// Rays [first, first + n) of a batch, n <= kPacket, prepared as one packet (hits at their
// bounds) when they are coherent enough to go down the tree together: tnear >= 0, directions
// within about 2.5 degrees of the first's and origins within 1/64 of the scene's extent of each
// other, so their frustum stays tight. False for rays that should go one at a time.
bool query_packet(const RayScene& scene, std::span<const vsd::Ray> rays, size_t first, size_t n,
                  Packet& packet);

// The rays of `rays` whose indices are in `which` (its order kept), in an order that brings
// similar rays next to each other, so that runs of kPacket go down the tree together where the
// batch's own order does not: a ray stream sorted by direction class (dominant axis and signs,
// which a packet's rays must share) and then by a Morton code of origin and direction, each
// quantised over these rays' own range (a coordinate all of them share takes no bits). The sort is
// stable, so equal keys keep their order in `which`. Empty when the rays are too spread out for
// that: had they their ranges to themselves evenly, fewer than kPacket would share a place as
// close as query_packet's test wants, so sorting would not make packets.
std::vector<uint32_t> stream_order(const RayScene& scene, std::span<const vsd::Ray> rays,
                                   std::span<const uint32_t> which);

}  // namespace vsd::raycast
