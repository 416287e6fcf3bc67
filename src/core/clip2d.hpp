// Clipping projected convex polygons (Sutherland-Hodgman; I. E. Sutherland and G. W. Hodgman,
// "Reentrant Polygon Clipping", CACM 17(1), 1974): by a half-plane, by another convex polygon, by
// an axis-aligned rectangle, and the difference A \ B as disjoint convex pieces.
//
// Which side a corner is on is decided exactly (orient2d, or a coordinate comparison for the
// rectangle); only the new corners are rounded, each computed once per edge from its inside
// corner towards the outside one, so polygons sharing an edge get bit-identical new corners and
// the two sides of one cut share theirs. A result is empty when no corner lies strictly on the
// kept side: a polygon that only touches the line, or lies beyond it, leaves nothing. Outputs may
// not alias inputs.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/polygon2d.hpp"

namespace vsd {

// The closed half-plane of the points p with orient2d(a, b, p) >= 0 (left of a -> b in a y-up
// frame); a != b.
struct HalfPlane {
  glm::dvec2 a, b;
};

// out = poly clipped to h (poly convex, either winding; out keeps its winding).
void clip_convex(std::span<const glm::dvec2> poly, const HalfPlane& h,
                 std::vector<glm::dvec2>& out);

// Both sides of the cut at once: inside = poly within h, outside = poly within the opposite closed
// half-plane; the corners on the line and the new corners are the same doubles in both.
void split_convex(std::span<const glm::dvec2> poly, const HalfPlane& h,
                  std::vector<glm::dvec2>& inside, std::vector<glm::dvec2>& outside);

// out = a ∩ b for convex a and b (either winding each; out is wound like a), empty unless their
// interiors overlap (decided exactly by convex_overlap).
void intersect_convex(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b,
                      std::vector<glm::dvec2>& out);

// out = poly clipped to the closed rectangle r, side by side (x >= min.x, x <= max.x, y >= min.y,
// y <= max.y). New corners lie exactly on the rectangle's border (their clipped coordinate is the
// border's, only the other is rounded). A non-convex poly gives a weakly simple result: the right
// region and area, its separate pieces joined by zero-width bridges along the border.
void clip_to_rect(std::span<const glm::dvec2> poly, const Rect& r, std::vector<glm::dvec2>& out);

// A piece of a difference thinner than this times the coordinates' magnitude (about 1e-12 M:
// far below anything a picture can show, far above the few 2^-53 M by which rounded corners
// move) is rounding noise, not geometry: such slivers arise where b's edges meet a's corners
// that lie on them, and convex_difference drops them.
inline constexpr double kSliverWidth = 0x1p-40;

// Buffers reused by convex_difference between calls (to keep hot loops free of allocation).
struct ClipScratch {
  std::vector<glm::dvec2> rest, inside, outside;
};

// Appends a \ b (a and b convex, either winding) to `out` as at most |b| convex pieces wound like
// a, with pairwise disjoint interiors, whose union is a minus the interior of b: cut by the line of
// each edge of b in turn, the part outside it is a piece and the part inside goes on. The two
// sides of each cut share their corners on it bit for bit, but pieces from different cuts that
// meet along one line need not (their corners there were rounded apart), so a point exactly on
// such a line can fall into a gap of a few 2^-53 of the coordinates. Being made of rounded
// corners, pieces are convex, disjoint and outside b up to that rounding, and pieces thinner than
// kSliverWidth times the coordinates' magnitude (mean width 2 area / perimeter) are dropped. When
// the interiors do not overlap (exactly, convex_overlap), the result is a itself, as one piece;
// when a lies within b, nothing.
void convex_difference(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b,
                       PolygonList2d& out, ClipScratch& scratch);
void convex_difference(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b,
                       PolygonList2d& out);

}  // namespace vsd
