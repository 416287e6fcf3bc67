// The scene flattened for rasterisers: every mesh object's polygons as world-space triangles, each
// remembering the face id of its polygon, plus a per-face plane for culling and shading.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "vsd/scene.hpp"

namespace vsd {

struct TriangleScene {
  std::vector<glm::vec3> positions;   // world space, shared by the triangles
  std::vector<glm::uvec3> triangles;  // indices into positions
  std::vector<int32_t> tri_face;      // face id of each triangle
  // Indexed by face id (spheres included, with a zero normal; planes with their own; CSG faces
  // too):
  std::vector<glm::vec3> face_normal;  // unit Newell normal in world space, zero if degenerate
  std::vector<glm::vec3> face_point;   // a corner of the face
  std::vector<uint32_t> face_material;
  size_t degenerate_faces = 0;  // faces whose normal is zero (kept; they cover no pixel)
  size_t sphere_objects = 0;    // skipped: a TriangleScene has no analytic primitives
};

TriangleScene flatten(const Scene& scene);

}  // namespace vsd
