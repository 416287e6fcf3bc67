// The rasteriser every scan-converting algorithm shares (the z-buffer, the scan-line, the
// A-buffer, the painter of the list-priority algorithms, the BSP's dynamic objects). It takes
// primitives — triangles, or convex planar polygons fanned from their first corner — in the
// caller's drawing order, clips them in homogeneous space, sets them up with exact edge functions
// and the top-left rule (raster/triangle_setup) and bins them into tiles: bands of whole scan lines
// or 2-D tiles. Each tile's triangles are then visited in drawing order, tiles in parallel, so what
// a caller computes per tile never depends on the thread count.
//
// resolve() is the exact-depth resolve of DESIGN.md's depth convention: where the caller has left
// a primitive index per pixel (its visible primitive), it writes the face id and the view-axis
// depth at which the pixel-centre ray meets the primitive's plane, kept inside the primitive's own
// depth range.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <glm/glm.hpp>

#include "core/huge_pages.hpp"
#include "core/ray_generator.hpp"
#include "raster/scan.hpp"
#include "raster/triangle_setup.hpp"
#include "vsd/camera.hpp"
#include "vsd/frame.hpp"

namespace vsd {

// What to draw, in drawing order.
struct RasterInput {
  std::span<const glm::vec3> positions;  // world space
  // Primitive i has the corners corners[offsets[i] .. offsets[i + 1]) (a convex planar polygon,
  // fanned from its first corner), or corners[3i .. 3i + 3) when `offsets` is empty.
  std::span<const uint32_t> corners;
  std::span<const uint32_t> offsets;
  // The primitives in drawing order (each at most once); empty: 0, 1, 2 ...
  std::span<const uint32_t> order;
  // Primitive i belongs to face[i]; it is skipped where drawn[face[i]] == 0 (culling). Empty
  // `drawn`: every primitive is drawn.
  std::span<const int32_t> face;
  std::span<const uint8_t> drawn;

  size_t primitives() const { return offsets.empty() ? corners.size() / 3 : offsets.size() - 1; }
};

// A primitive's plane in world space: dot(n, p) = d.
struct WorldPlane {
  glm::dvec3 n{0.0};
  double d = 0;
};

// A row's pixel-centre rays: origin and direction at x = 0 (the ray through (0.5, y + 0.5)) and
// their steps per pixel (both are affine in x).
struct RowRays {
  glm::dvec3 origin, origin_x, direction, direction_x;
};
inline RowRays row_rays(const RayGenerator& rays, int y) {
  const PixelRay r00 = rays.at(0.5, y + 0.5), r10 = rays.at(1.5, y + 0.5);
  return {r00.origin, r10.origin - r00.origin, r00.direction, r10.direction - r00.direction};
}

// What the resolve reads of a set-up primitive besides its plane, in one 16-byte record (one
// cache line to gather, where a depth range and a face id held apart took two): its view-axis
// depth range within near and far, and its face id.
struct alignas(16) ResolvePrimitive {
  glm::vec2 range;
  int32_t face;
};
static_assert(sizeof(ResolvePrimitive) == 16);

// The exact-depth resolve of a row's pixels [x0, x1) (DESIGN.md's depth convention): where
// winner[x - x0] is a primitive index (>= 0), face[x] becomes prims[primitive].face and depth[x]
// the view-axis depth at which the pixel-centre ray meets planes[primitive], clamped to
// prims[primitive].range (a primitive seen nearly edge-on covers pixel centres only through
// snapping, and there the ray grazes its plane); the other pixels are left to empty(x). `winner`
// may be `face + x0` itself. Returns the pixels resolved. `rays` is row_rays(RayGenerator(view),
// y). The scalar reference: the rasteriser's resolves use its SIMD form (raster/resolve_simd),
// which gives the same bits.
template <class Empty>
size_t resolve_pixels(const RowRays& rays, std::span<const WorldPlane> planes,
                      std::span<const ResolvePrimitive> prims, int x0, int x1,
                      const int32_t* winner, int32_t* face, float* depth, Empty&& empty) {
  size_t covered = 0;
  const auto won = [&](int x) { return winner[x - x0]; };  // the caller's pointer is to pixel x0
  for (int x = x0; x < x1;) {
    // A run of pixels of one primitive (or of none), then the run in one loop without exits.
    const int32_t prim = won(x);
    int end = x + 1;
    while (end < x1 && won(end) == prim) ++end;
    if (prim < 0) {
      for (; x < end; ++x) empty(x);
      continue;
    }
    // The pixel ray's origin and direction are affine in x (and the direction's view-axis
    // component is 1, so its parameter is view-axis depth), so along the run the plane's
    // numerator d - n.o and denominator n.dir are linear in x.
    const WorldPlane& pl = planes[size_t(prim)];
    const double num0 = pl.d - glm::dot(pl.n, rays.origin), num_x = -glm::dot(pl.n, rays.origin_x);
    const double den0 = glm::dot(pl.n, rays.direction), den_x = glm::dot(pl.n, rays.direction_x);
    const ResolvePrimitive& p = prims[size_t(prim)];
    const float lo = p.range.x, hi = p.range.y;
    covered += size_t(end - x);
    for (; x < end; ++x) {
      const double d = (num0 + num_x * x) / (den0 + den_x * x);
      // NaN (a ray in the plane) and +-inf (parallel to it) take the far end of the range.
      depth[x] = std::isfinite(d) ? float(std::clamp(d, double(lo), double(hi))) : hi;
      face[x] = p.face;
    }
  }
  return covered;
}

// The primitives that won pixels of one tile, each given a slot when it first wins: a depth test
// that fills the table stores slots in its winner buffer instead of primitives, and the resolve
// then reads each winner's plane, depth range and face id from the table's own arrays, which
// Rasterizer::gather_winners fills in slot order. Gathered by primitive in the resolve, these
// missed the cache pixel after pixel in a scene whose order has no locality (the small-triangle
// fill test, 13 of its 50 ms); the gather in slot order reads them ahead, and the resolve finds
// them together.
class WinnerTable {
 public:
  // For a tile depth-testing `triangles` triangles (Rasterizer::tile_triangles).
  void reset(size_t triangles) {
    prim_.resize(triangles + 1);
    size_ = 0;
  }
  // The slot the triangle being tested takes if it wins a pixel.
  int32_t next() const { return int32_t(size_); }
  // The triangle of primitive `prim` was tested: it keeps that slot if it won a pixel (a store
  // either way, no branch: which triangles win is random).
  void claim(uint32_t prim, bool won) {
    prim_[size_] = prim;
    size_ += won;
  }
  size_t size() const { return size_; }
  uint32_t primitive(size_t slot) const { return prim_[slot]; }

 private:
  friend class Rasterizer;
  std::vector<uint32_t> prim_;
  size_t size_ = 0;
  std::vector<WorldPlane> planes_;       // gather_winners(): per slot
  std::vector<ResolvePrimitive> prims_;  // gather_winners(): per slot
};

// A tile: pixels [x0, x1) x [y0, y1).
struct TileRect {
  int x0, y0, x1, y1;
};

class Rasterizer {
 public:
  // Clips, sets up and bins `input` for `view` into tiles of tile_width x tile_height pixels (a
  // tile_width of at least the image width makes bands of scan lines), in parallel in the
  // caller's task arena. Storage is kept from frame to frame. With `reversed_z` the triangles'
  // depth key is 1 - window z (Viewport::reversed); with `area_bounds` triangles are bounded and
  // binned by every pixel their area touches, for sub-pixel coverage (Viewport::area_bounds); a
  // `bin_margin` also bins each triangle into the tiles within that many pixels of it (a caller
  // whose pixels depend on their neighbours', as a filter wider than the pixel).
  void setup(const View& view, const RasterInput& input, int tile_width, int tile_height,
             bool reversed_z = false, bool area_bounds = false, int bin_margin = 0);
  // setup() in its two steps, for a caller that sets up several lists of primitives of the same
  // positions and view one after another (the hierarchical z-buffer's batches): project() the
  // input's vertices once, then setup_primitives() for each list (input.order), with the same
  // view, positions, reversed_z and area_bounds.
  void project(const View& view, const RasterInput& input, bool reversed_z = false,
               bool area_bounds = false);
  // project() of only the vertices of input.order's primitives that no call since the last
  // project_none() projected: for a caller that draws a small part of a big scene in batches
  // (the hierarchical z-buffer), whose other vertices are never looked at. The same bits as
  // project().
  void project_none(const RasterInput& input);
  void project_used(const View& view, const RasterInput& input, bool reversed_z = false,
                    bool area_bounds = false);
  void setup_primitives(const View& view, const RasterInput& input, int tile_width, int tile_height,
                        bool reversed_z = false, bool area_bounds = false, int bin_margin = 0);

  int tiles() const { return tiles_x_ * tiles_y_; }
  TileRect tile(int t) const {
    const int x0 = (t % tiles_x_) * tile_w_, y0 = (t / tiles_x_) * tile_h_;
    return {x0, y0, std::min(width_, x0 + tile_w_), std::min(height_, y0 + tile_h_)};
  }
  const SetupCounts& counts() const { return counts_; }
  // A set-up primitive's view-axis depth range within near and far (of the last setup()).
  glm::vec2 depth_range(uint32_t prim) const { return prims_[prim].range; }
  // The set-up triangles overlapping tile `t` (a tile with none can be skipped).
  size_t tile_triangles(int t) const {
    size_t n = 0;
    for (const Chunk& c : chunks_) n += c.tile_begin[t + 1] - c.tile_begin[t];
    return n;
  }

  // Calls fn(triangle) for every set-up triangle overlapping tile `t`, in drawing order
  // (triangle.prim is the primitive's index in the input).
  template <class Fn>
  void for_each_triangle(int t, Fn&& fn) const {
    for (size_t c = 0; c < chunks_.size(); ++c) {
      const TileRun run = tile_run(c, t);
      for (uint32_t i = run.begin; i < run.end; ++i) fn(run.at(i));
    }
  }
  // The same loop by hand, for code compiled for a SIMD target: GCC does not inline a function
  // of such a target into one of the default target, so for_each_triangle would call fn for
  // every triangle, and read what fn keeps in registers back from memory each time (the
  // z-buffer's depth test). For each chunk c < chunks(), tile_run(c, t) gives its triangles in
  // tile t, run.at(i) for i in [run.begin, run.end).
  struct TileRun {
    const RasterTriangle* triangles;
    const uint32_t* order;
    uint32_t begin, end;

    // Triangle i, and the one a few ahead fetched (a tile's are scattered over the chunk): both
    // cache lines of its 96-byte record.
    const RasterTriangle& at(uint32_t i) const {
      constexpr uint32_t kAhead = 8;
      if (i + kAhead < end) {
        const char* ahead = reinterpret_cast<const char*>(&triangles[order[i + kAhead]]);
        __builtin_prefetch(ahead);
        __builtin_prefetch(ahead + sizeof(RasterTriangle) - 1);
      }
      return triangles[order[i]];
    }
  };
  size_t chunks() const { return chunks_.size(); }
  TileRun tile_run(size_t c, int t) const {
    const Chunk& chunk = chunks_[c];
    return {chunk.triangles.data(), chunk.order.data(), chunk.tile_begin[size_t(t)],
            chunk.tile_begin[size_t(t) + 1]};
  }

  // Calls span(y, x_first, x_last) for every scan line of the tile the triangle covers, with the
  // inclusive range of covered pixels inside the tile.
  template <class SpanFn>
  static void for_each_span(const RasterTriangle& t, const TileRect& r, SpanFn&& span) {
    vsd::for_each_span(t, r.y0, r.y1, [&](int y, int x0, int x1) {
      x0 = std::max(x0, r.x0), x1 = std::min(x1, r.x1 - 1);
      if (x0 <= x1) span(y, x0, x1);
    });
  }

  // The resolve of the tile's pixels: where frame.face holds a primitive index (>= 0) it becomes
  // that primitive's face id, and frame.depth the view-axis depth at which the pixel-centre ray
  // meets planes[primitive], clamped to the primitive's depth range (a primitive seen nearly
  // edge-on covers pixel centres only through snapping, and there the ray grazes its plane);
  // elsewhere face -1 and depth +inf (face ids are those of the last setup()'s input). Returns
  // the pixels covered. `view` is that of the last setup().
  size_t resolve(const View& view, std::span<const WorldPlane> planes, const TileRect& r,
                 Frame& frame) const;
  // The same from primitive indices held apart from the frame, in the tile's own buffer: pixel
  // (x, y)'s at winner[(y - r.y0) * stride + (x - r.x0)].
  size_t resolve(const View& view, std::span<const WorldPlane> planes, const TileRect& r,
                 const int32_t* winner, size_t stride, Frame& frame) const;
  // The same from slots of `winners` (filled by the depth test of tile r, then gathered by
  // gather_winners) held apart from the frame.
  size_t resolve(const View& view, const WinnerTable& winners, const TileRect& r,
                 const int32_t* winner, size_t stride, Frame& frame) const;
  // Copies each slot's plane (from `planes`, by primitive), depth range and face id into the
  // table, in slot order, reading ahead.
  void gather_winners(std::span<const WorldPlane> planes, WinnerTable& winners) const;
  // The same for a pass drawn over a frame another pass resolved: only the pixels where
  // `winner` (the whole picture's, as frame.face is laid out) holds a primitive index change;
  // the others keep their face and depth. Returns the pixels changed.
  size_t resolve_over(const View& view, std::span<const WorldPlane> planes, const TileRect& r,
                      const int32_t* winner, Frame& frame) const;
  // The resolve of a whole row y held apart from any frame (a streamed row): face[x] holds a
  // primitive index or -1 and becomes the face id, depth[x] its depth (+inf for none). `rays` is
  // RayGenerator(view) of the last setup().
  size_t resolve_row(const RayGenerator& rays, std::span<const WorldPlane> planes, int y,
                     int32_t* face, float* depth) const;

 private:
  // Set-up triangles of a run of the drawing order, cut into fixed-size chunks (not per thread).
  struct Chunk {
    RasterTriangles triangles;          // grouped by their first tile (in drawing order in each)
    std::vector<uint32_t> tile_begin;   // tiles + 1 offsets into `order`
    std::vector<uint32_t> order;        // indices into `triangles`, grouped by tile, drawing order
    std::vector<uint32_t> first_begin;  // tiles + 1 offsets into `triangles` (while binning)
  };
  // resolve_pixels of row y's [x0, x1) (raster/resolve_simd); pixels without a primitive become
  // -1 and +inf with `fill_empty`, else stay.
  size_t resolve_span(const RayGenerator& rays, std::span<const WorldPlane> planes,
                      std::span<const ResolvePrimitive> prims, int y, int x0, int x1,
                      const int32_t* winner, int32_t* face, float* depth, bool fill_empty) const;
  size_t resolve_rows(const View& view, std::span<const WorldPlane> planes,
                      std::span<const ResolvePrimitive> prims, const TileRect& r,
                      const int32_t* winner, size_t stride, Frame& frame) const;

  std::vector<Chunk> chunks_;
  tbb::enumerable_thread_specific<RasterTriangles> scratch_;  // a chunk's set-up, before binning
  std::vector<uint8_t> outcode_;      // each vertex's outcode against the view volume
  std::vector<ScreenVertex> screen_;  // each vertex's depth and, inside, its projection
  // project_used(): the vertices projected since project_none(), as a bit each, and those of
  // one call gathered (positions in order, then their results) for the SIMD stage.
  std::vector<uint64_t> projected_;
  std::vector<uint32_t> to_project_;
  std::vector<glm::vec3> gathered_;
  std::vector<uint8_t> gathered_code_;
  std::vector<ScreenVertex> gathered_screen_;
  HugeVector<ResolvePrimitive> prims_;  // per primitive set up: its depth range and face id
  SetupCounts counts_;
  int width_ = 0, height_ = 0, tile_w_ = 1, tile_h_ = 1, tiles_x_ = 0, tiles_y_ = 0;
};

}  // namespace vsd
