// The painter: draws convex world-space fragments (core/fragments.hpp) in a given order, each over
// the ones before it, with no depth test — the last step of every list-priority algorithm (depth
// sort, BSP trees). Scan conversion is the shared rasteriser's (raster/rasterizer.hpp: clipping,
// the top-left fill rule, tiles in parallel, each in drawing order, so the frame never depends on
// the thread count); where a fragment is the last painted at a pixel, the exact-depth resolve
// gives the pixel its face id and the view-axis depth of the fragment's plane at the pixel centre.
//
// The same order gives the vector output (Frame::polygons): each fragment clipped to the view
// volume and projected to pixel coordinates, in drawing order, for SVG and --visible-polygons.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/fragments.hpp"
#include "raster/rasterizer.hpp"
#include "vsd/camera.hpp"
#include "vsd/frame.hpp"

namespace vsd {

struct PaintCounts {
  uint64_t painted = 0;  // pixels painted, overdraw included
  uint64_t covered = 0;  // pixels some fragment covers (Stats' pixels_covered)
  SetupCounts setup;     // the rasteriser's clipping and set-up counts
};

class Painter {
 public:
  // Takes the fragments to paint (kept until the next call; a BSP sets them once per scene, depth
  // sort once per frame).
  void set_fragments(const Fragments& fragments);

  // Paints fragments `order` (indices into the fragments, back to front) into `frame`, which it
  // reshapes to the view; runs in the caller's task arena. With `front_to_back` the order is
  // nearest first and a pixel keeps the first fragment painted on it (the same frame, painted
  // once per pixel).
  // With `winners`, it also gets per pixel the index of the fragment that shows there (-1: none),
  // for pictures of the algorithm's inside.
  PaintCounts paint(const View& view, std::span<const uint32_t> order, Frame& frame,
                    bool front_to_back = false, std::vector<int32_t>* winners = nullptr);

 private:
  // Corners and planes relative to the fragments' centre, in float: split corners rounded to
  // float in world coordinates far from the origin would move by a float ulp of the offset.
  glm::dvec3 centre_{0.0};
  std::vector<glm::vec3> positions_;
  std::vector<uint32_t> corners_, offsets_;
  std::vector<int32_t> face_;
  std::vector<WorldPlane> planes_;
  Rasterizer raster_;
};

// Appends fragments `order` of `fragments`, clipped to the view volume and projected to pixel
// coordinates with their view-axis depths, to `out` in that order (what is wholly outside is left
// out). The clip is Sutherland-Hodgman in clip space, each edge cut from its inside corner, so
// fragments that share an edge keep sharing it. With `source`, each polygon appended gets there
// the index of the fragment it came from.
void project_fragments(const View& view, const Fragments& fragments,
                       std::span<const uint32_t> order, PolygonList& out,
                       std::vector<uint32_t>* source = nullptr);

}  // namespace vsd
