// Polygons in the image plane (pixel coordinates, doubles): area, winding, convexity, point in
// polygon and triangulation. Every decision (a sign, inside or out, an ear) is made with the exact
// orient2d of core/predicates.hpp, so these never contradict each other or the overlap and
// clipping code built on them (core/overlap2d.hpp, core/clip2d.hpp).
//
// Polygons are corner lists in order, either winding, not closed (the last corner is not repeated).
// "Simple" means the boundary does not cross or touch itself; collinear and repeated consecutive
// corners are allowed everywhere.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace vsd {

// Many small polygons in one array: polygon i has corners points[offsets[i] .. offsets[i + 1]).
struct PolygonList2d {
  std::vector<glm::dvec2> points;
  std::vector<uint32_t> offsets{0};

  size_t size() const { return offsets.size() - 1; }
  bool empty() const { return offsets.size() == 1; }
  std::span<const glm::dvec2> operator[](size_t i) const {
    return {points.data() + offsets[i], points.data() + offsets[i + 1]};
  }
  void push_back(std::span<const glm::dvec2> polygon);
  void clear();
};

// The closed axis-aligned rectangle [min.x, max.x] x [min.y, max.y].
struct Rect {
  glm::dvec2 min{0.0}, max{0.0};
};

// The smallest Rect holding the polygon's corners (at least one).
Rect bounds_of(std::span<const glm::dvec2> polygon);

// The shoelace area: positive when the corners turn from +x towards +y (orient2d's +1), negative
// for the other winding. Rounded like any sum of products (not exact).
double signed_area(std::span<const glm::dvec2> polygon);

// The exact winding of a convex polygon: +1 or -1 as orient2d, 0 when it has no area (all corners
// collinear). For a polygon convex only up to rounding (a clipped piece), the winding of its
// largest fan triangle, which a hair of non-convexity cannot flip.
int convex_orientation(std::span<const glm::dvec2> convex);

// Exactly whether the corners in order bound a convex region, either winding: no turn against the
// others, no turn back on itself, winding once. A polygon with no area counts as convex.
bool is_convex(std::span<const glm::dvec2> polygon);

enum class Containment : uint8_t { kOutside, kBoundary, kInside };

// Exact point in polygon (winding number, D. Sunday's crossing rules, decided by orient2d) for a
// simple polygon of either winding; kBoundary when p lies on an edge or is a corner.
Containment point_in_polygon(const glm::dvec2& p, std::span<const glm::dvec2> polygon);

// Whether the closed segments ab and cd have a point in common (exact).
bool segments_meet(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c,
                   const glm::dvec2& d);

// Triangulates a simple polygon into triangles of local corner indices appended to `out`, each
// wound like the polygon: a fan for a convex polygon, otherwise a plane sweep that cuts it into
// y-monotone pieces and triangulates each in linear time, O(n log n) in all (every decision by
// orient2d). Repeated consecutive corners (and a last corner repeating the first) are skipped, so
// a polygon of m distinct corners gets m - 2 triangles; they may have no area where corners are
// collinear. A polygon that is not simple (the sweep finds its boundary crossing or touching
// itself) gets a fan of its distinct corners, which need not cover it.
void triangulate_polygon(std::span<const glm::dvec2> polygon, std::vector<glm::uvec3>& out);

}  // namespace vsd
