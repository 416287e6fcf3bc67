// The scene as triangles, for rasterisers and the oracles: the flattened scene's polygons, each
// triangulated (core/polygon: a fan when convex, else a monotone sweep) keeping its face id, so
// every rasteriser and reference draws the same triangles from the same corners.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "core/flat_scene.hpp"
#include "core/huge_pages.hpp"
#include "vsd/scene.hpp"

namespace vsd {

struct TriangleScene {
  FlatScene flat;
  // Polygon p of `flat` became the triangles [offsets[p] - 2p, offsets[p + 1] - 2(p + 1)): a
  // polygon of n corners gives n - 2. Corners index flat.positions.
  HugeVector<glm::uvec3> triangles;
  HugeVector<int32_t> tri_face;  // the face id of each triangle
};

// The flat scene's polygons, triangulated in parallel (the result keeps `flat`).
TriangleScene triangulate(FlatScene flat);
// triangulate(flatten(scene)).
TriangleScene triangulate(const Scene& scene);

}  // namespace vsd
