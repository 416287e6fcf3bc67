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
// corner indices, appended to `out`, each wound like the polygon. Convex polygons become a fan;
// others are ear-clipped in the polygon's plane. A polygon too degenerate to clip falls back to a
// fan.
void triangulate_polygon(std::span<const glm::dvec3> corners, std::vector<glm::uvec3>& out);

}  // namespace vsd
