// Planar polygons: normals by Newell's method and triangulation that keeps the polygon whole.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace vsd {

// Newell's normal (not normalised): robust for any planar polygon, its length is twice the area.
glm::dvec3 newell_normal(std::span<const glm::dvec3> corners);

// Triangulates a simple planar polygon (convex or not) into corners.size() - 2 triangles of local
// corner indices, appended to `out`, each wound like the polygon. Convex polygons become a fan
// (0, i, i + 1); others are projected onto the axis plane most facing their normal and
// triangulated there exactly in O(n log n) (core/polygon2d), corners that repeat a neighbour in
// the projection getting triangles of no area. A polygon whose projection is not simple gets a
// fan of its distinct corners (and those triangles of no area), which need not cover it.
void triangulate_polygon(std::span<const glm::dvec3> corners, std::vector<glm::uvec3>& out);

// triangulate_polygon of the polygon whose corners are positions[corners[k]], a triangle at once;
// calls emit(a, b, c) for each triangle with its indices into positions. `scratch` and `local` are
// the caller's, kept from polygon to polygon.
struct TriangulateScratch {
  std::vector<glm::dvec3> corners;
  std::vector<glm::uvec3> local;
};
template <class Emit>
void triangulate_indexed(std::span<const glm::vec3> positions, std::span<const uint32_t> corners,
                         TriangulateScratch& scratch, Emit&& emit) {
  if (corners.size() == 3) {
    emit(corners[0], corners[1], corners[2]);
    return;
  }
  scratch.corners.clear();
  for (const uint32_t v : corners) scratch.corners.emplace_back(positions[v]);
  scratch.local.clear();
  triangulate_polygon(scratch.corners, scratch.local);
  for (const glm::uvec3& t : scratch.local) emit(corners[t.x], corners[t.y], corners[t.z]);
}

}  // namespace vsd
