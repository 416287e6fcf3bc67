// Exact overlap tests for projected polygons: whether two polygons' interiors overlap, only touch,
// or are disjoint (depth sort's fifth Newell test, "the projections do not overlap"), and where a
// polygon lies against an axis-aligned rectangle (Warnock's four cases). Every decision is a sign
// of the exact orient2d or a comparison of input coordinates: nothing is rounded.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "core/polygon2d.hpp"

namespace vsd {

enum class Overlap : uint8_t {
  kDisjoint,     // the closed polygons have no point in common
  kTouching,     // they share boundary points only (an edge, part of one, or a corner)
  kOverlapping,  // their interiors overlap: the intersection has area
};

// Two convex polygons (either winding; collinear and repeated corners allowed). A polygon with no
// area (a segment, a point) has no interior, so it never overlaps, at most touches. By the
// separating axis theorem on the Minkowski difference, whose edge normals are the two polygons':
// O(n m) signs.
Overlap convex_overlap(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b);

// The same for two simple polygons, convex or not: exact, by triangulating the non-convex ones
// (the interiors overlap exactly when some pair of triangles' interiors do, and the closed
// polygons meet exactly when some pair of closed triangles does).
Overlap polygon_overlap(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b);

// Warnock's cases for a simple polygon (either winding) against the closed rectangle `r`
// (min < max in both coordinates, with a double strictly between, as for any rectangle wider
// than an ulp or two). Touching counts as outside: the cases describe how much of the
// rectangle's interior the polygon covers.
enum class RectRelation : uint8_t {
  kDisjoint,      // the polygon covers no part of the rectangle's interior (it may touch its
                  // border from outside, or have no area)
  kContained,     // inside the closed rectangle (corners and edges may lie on its border),
                  // covering part of it
  kIntersecting,  // covers part of the interior, and reaches outside
  kSurrounding,   // covers the whole rectangle (its edges may lie on the border); a polygon
                  // equal to the rectangle is surrounding, not contained
};
RectRelation classify_rect(std::span<const glm::dvec2> polygon, const Rect& r);
// Whether the polygon has area: some three corners not collinear (exact).
bool has_area(std::span<const glm::dvec2> polygon);
// The same classification for a polygon known to have area (a caller classifying it against many
// rectangles tests that once).
RectRelation classify_rect_with_area(std::span<const glm::dvec2> polygon, const Rect& r);

}  // namespace vsd
