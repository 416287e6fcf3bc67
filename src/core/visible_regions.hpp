// The visible regions of a painter's list: given projected convex polygons in drawing order (each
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
  PolygonList pieces;                 // convex, wound like their polygon, grouped in list order
  std::vector<int32_t> piece_tag;     // per piece: its polygon's tag
  std::vector<uint32_t> first_piece;  // polygon i's pieces are [first_piece[i], first_piece[i+1])
  std::vector<double> visible_area;   // per polygon: the (unsigned) area of its pieces
};

// `polygons` convex (either winding; collinear and repeated corners allowed), tags.size() ==
// polygons.size() (else std::invalid_argument). A polygon with no area has no pieces and hides
// nothing; one that touches a later polygon only along an edge or at a corner is not cut by it.
VisibleRegions visible_regions(const PolygonList& polygons, std::span<const int32_t> tags);

}  // namespace vsd
