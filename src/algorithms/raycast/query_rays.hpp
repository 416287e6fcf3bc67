// SceneQuery's rays as the ray caster's tests take them (query.cpp), and the runs of a batch that
// go down the tree as one packet.
#pragma once

#include <cstddef>
#include <span>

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

}  // namespace vsd::raycast
