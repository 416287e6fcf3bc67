// A bundle of rays against the tree without tracing a ray: the frustum that holds the bundle, a
// conservative test of a box against it, and the entry-node search that lets a bundle (a tile of
// pixel-centre rays) start its descent below the root.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"

namespace vsd::bvh {

// Four planes around a bundle of rays, inside where dot(normal[k], p - point[k]) >= 0 for all k
// (no near or far plane).
struct Frustum {
  glm::dvec3 point[4], normal[4];
};

// The frustum around the rays origin(a) + t direction(a), a over the four corners given in order
// around the bundle (each plane holds two neighbouring corner rays): for a common origin
// (perspective) the planes through the eye, for a common direction (orthographic) the planes of
// the parallel rays.
Frustum make_frustum(const glm::dvec3 (&origin)[4], const glm::dvec3 (&direction)[4]);

// Whether the box [lo, hi] lies wholly outside one of the planes by more than float rounding of
// the rays and the box (a few ulps of the coordinates involved) could carry a ray: a box that a
// float ray inside the frustum can enter is never outside.
bool outside(const Frustum& frustum, const glm::vec3& lo, const glm::vec3& hi);

constexpr uint32_t kNoNode = kEmptyRef;

// Where a bundle's descent begins in each tree: a reference into the wide tree (a node index or a
// leaf reference) and a node of the binary tree. The roots by default.
struct Entry {
  uint32_t wide = 0, binary = 0;
};

// In each tree, the deepest node (or leaf) whose subtree holds every primitive whose box the
// frustum meets (descending while only one child's box is not outside it); kNoNode in both when
// no box is. `wide` is `binary` collapsed.
Entry entry_node(const Bvh& binary, const WideBvh& wide, const Frustum& frustum);

}  // namespace vsd::bvh
