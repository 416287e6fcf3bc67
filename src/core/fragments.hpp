// Convex planar polygons in world space, each with its face id and its face's plane: what the
// list-priority algorithms (depth sort, BSP trees; hidden-line elimination and portals next) cut,
// order and hand to the painter (raster/painter.hpp). Corners are doubles, so that the pieces of a
// split (core/plane_split.hpp) keep the precision their cuts need.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/flat_scene.hpp"
#include "core/plane_split.hpp"

namespace vsd {

struct Fragments {
  std::vector<glm::dvec3> points;
  std::vector<uint32_t> offsets{0};  // fragment i has the corners [offsets[i], offsets[i + 1])
  std::vector<int32_t> face;         // its face id
  std::vector<Plane> plane;          // its face's plane (a part of a split keeps its whole's)

  size_t size() const { return face.size(); }
  std::span<const glm::dvec3> corners(size_t i) const {
    return {points.data() + offsets[i], points.data() + offsets[i + 1]};
  }
  void add(int32_t face_id, const Plane& face_plane, std::span<const glm::dvec3> corners);
  void clear();
};

// The scene's polygons as convex fragments, in face-id order: a polygon whose projection on the
// axis plane its normal faces most is convex stays whole, any other becomes its triangles (each of
// them convex), all with the whole polygon's plane. Polygons and triangles without area (a zero
// Newell normal) cover no pixel and are left out; `degenerate` counts the polygons left out.
Fragments convex_fragments(const FlatScene& flat, size_t& degenerate);

// The largest absolute coordinate of every fragment's corners (the magnitude split_tolerance
// takes, one for the whole scene so that shared corners are classified alike everywhere).
double coordinate_magnitude(const Fragments& fragments);

// The centre of the corners' bounding box (0 for none).
glm::dvec3 bounds_centre(const Fragments& fragments);

// Moves every corner and plane by `offset`. Splitting works on a scene moved to its own centre:
// tolerances scale with the coordinates' magnitude, and a unit scene 1e6 from the origin would
// otherwise get a tolerance of a whole unit.
void translate(Fragments& fragments, const glm::dvec3& offset);

}  // namespace vsd
