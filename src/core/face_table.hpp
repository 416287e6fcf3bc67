// Per face id, what culling and flat shading need of every face of the scene, whatever object it
// belongs to: its unit normal, a point on it and its material.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "core/flat_scene.hpp"
#include "vsd/scene.hpp"

namespace vsd {

struct FaceTable {
  // Indexed by face id. Mesh polygons: the unit Newell normal of their world corners (zero for a
  // degenerate polygon) and their first corner. Infinite planes: their own normal and point. CSG
  // faces: a box side's or a mesh leaf face's plane. Spheres (and CSG sphere leaves): a zero
  // normal.
  std::vector<glm::vec3> normal;
  std::vector<glm::vec3> point;
  std::vector<uint32_t> material;  // the object's, else the mesh face's (CSG: the leaf's first)
  size_t degenerate = 0;           // mesh polygons whose normal is zero (kept; they cover no pixel)
};

// `flat` is flatten(scene).
FaceTable face_table(const Scene& scene, const FlatScene& flat);

}  // namespace vsd
