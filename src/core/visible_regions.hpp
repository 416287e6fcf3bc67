// The visible regions of a painter's list: given projected polygons in drawing order (each
// paints over the ones before it), the part of each that no later polygon covers, as disjoint
// convex pieces, and its visible area. What depth sort's and BSP's display lists become for SVG
// output and `--visible-polygons`: polygon fragments instead of pixels.
//
// Each polygon is cut by the later polygons whose bounding boxes meet its own (found through a
// uniform grid of bounding boxes, so a mesh of many small polygons costs about n times the few
// neighbours of each, not n^2), with convex_difference (core/clip2d.hpp): which polygons overlap
// is decided exactly, the new corners are rounded, so pieces are disjoint and cover the visible
// part up to gaps and overlaps a few 2^-53 of the coordinates wide along cut lines. That is
// invisible in a drawing and in areas; but to decide pixel centres exactly, rasterise the
// painter's list itself. The polygons are independent, so they run in parallel (oneTBB), each in
// a fixed order: the result does not depend on the number of threads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/polygon2d.hpp"

namespace vsd {

struct VisibleRegions {
  PolygonList2d pieces;               // convex, wound like their polygon, grouped in list order
  std::vector<int32_t> piece_tag;     // per piece: its polygon's tag
  std::vector<uint32_t> first_piece;  // polygon i's pieces are [first_piece[i], first_piece[i+1])
  std::vector<double> visible_area;   // per polygon: the (unsigned) area of its pieces
};

// Polygon i has the corners points[offsets[i] .. offsets[i + 1]) (the layout of PolygonList2d and
// of a Frame's display list, vsd::PolygonList) and the tag tags[i]; offsets.size() must be
// tags.size() + 1, from 0, not decreasing, within `points` (else std::invalid_argument). Polygons
// are simple, convex or not, either winding, collinear and repeated corners allowed; a non-convex
// one is cut as its triangles, so its pieces are convex too. A polygon with no area has no pieces
// and hides nothing; one that touches a later polygon only along an edge or at a corner is not
// cut by it.
VisibleRegions visible_regions(std::span<const glm::dvec2> points,
                               std::span<const uint32_t> offsets, std::span<const int32_t> tags);
inline VisibleRegions visible_regions(const PolygonList2d& polygons,
                                      std::span<const int32_t> tags) {
  return visible_regions(polygons.points, polygons.offsets, tags);
}

}  // namespace vsd
