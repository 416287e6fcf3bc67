// The z-pyramid of the hierarchical z-buffer: N. Greene, M. Kass, G. Miller, "Hierarchical Z-Buffer
// Visibility", SIGGRAPH 1993. Level 0 is a depth buffer of reversed-Z keys (1 - window z: nearer
// is larger, the clear value -inf); each cell of level l + 1 keeps the farthest (smallest) key of
// the 2 x 2 cells below it, so one look-up tells whether everything drawn over a whole square of
// pixels is nearer than some depth. Boxes and rectangles are tested at the level where they
// cover at most 2 x 2 cells, then, where that is not enough, a level or two finer.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <tbb/parallel_for.h>

#include "raster/rasterizer.hpp"

namespace vsd {

class ZPyramid {
 public:
  // For a width x height depth buffer `depth` (row-major, stride width), which the pyramid reads
  // as level 0 and never writes; every coarser level starts as if nothing were drawn (-inf).
  void reset(const float* depth, int width, int height);

  // Brings the coarser levels up to date over the pixels [x0, x1) x [y0, y1) of level 0, after
  // depth was written there.
  void update(int x0, int y0, int x1, int y1) { update_levels(x0, y0, x1, y1, 1, levels()); }
  // The same for levels [first, last] only, first >= 1. Tiles of 2^k x 2^k pixels aligned to
  // their size share no cell of levels 1 to k, so those can be updated tile by tile on several
  // threads at once, then the levels above k over the tiles' union on one.
  void update_levels(int x0, int y0, int x1, int y1, int first, int last);

  // Whether every pixel centre of [x0, x1] x [y0, y1] (inclusive, clamped to the picture) holds
  // a key strictly larger (nearer) than `key`: then anything at `key` or farther there is hidden.
  // A rectangle wholly outside the picture is not occluded (the caller culls it by the view).
  bool occluded(int x0, int y0, int x1, int y1, float key) const;
  // The same, exactly: true when every cell of level 0 in the rectangle (inclusive, clamped; an
  // empty one is true) is strictly above `key`. From the coarsest level the rectangle spans at most
  // 2 x 2 cells of, each cell not above `key` is looked into, down to level 0, until one there is
  // not: occluded regions cost a few cells, a visible one a path down.
  bool hidden(int x0, int y0, int x1, int y1, float key) const;

  int levels() const { return int(dims_.size()) - 1; }  // coarser than level 0
  int width(int level) const { return dims_[size_t(level)].w; }
  int height(int level) const { return dims_[size_t(level)].h; }
  float at(int level, int x, int y) const {
    return level == 0 ? depth_[size_t(y) * size_t(dims_[0].w) + size_t(x)]
                      : cells_[offset(level) + size_t(y) * size_t(width(level)) + size_t(x)];
  }

 private:
  struct Dims {
    int w, h;
    size_t offset;  // into cells_ (levels >= 1)
  };
  size_t offset(int level) const { return dims_[size_t(level)].offset; }
  float* row(int level, int y) {
    return cells_.data() + offset(level) + size_t(y) * size_t(width(level));
  }
  // Clamps level 0's rectangle [x0, x1] x [y0, y1] to the picture; false if nothing is left.
  bool clamp(int& x0, int& y0, int& x1, int& y1) const;
  // The coarsest level where the rectangle spans at most two cells each way.
  int coarsest_level(int x0, int y0, int x1, int y1) const;
  // All cells of `level` over [cx0, cx1] x [cy0, cy1] (clamped) strictly above `key`.
  bool all_above(int level, int cx0, int cy0, int cx1, int cy1, float key) const;
  // hidden() below level `level`'s cells [cx0, cx1] x [cy0, cy1], within level 0's [x0, x1] x
  // [y0, y1].
  bool hidden_below(int level, int cx0, int cy0, int cx1, int cy1, int x0, int y0, int x1, int y1,
                    float key) const;

  const float* depth_ = nullptr;
  std::vector<Dims> dims_;
  std::vector<float> cells_;
};

// Draws the tiles of `raster` that hold triangles, draw(tile, rect) on the caller's threads in
// parallel, and brings `pyramid` up to date over them: each tile's own levels right after it is
// drawn, on its thread, then the levels above over the tiles' union. Level 0's cells are
// 2^cell_w_log x 2^cell_h_log pixels (1 x 1 for a depth buffer); the tiles, aligned to 2^local
// cells of level 0 each way, alone own levels 1 to `local`.
template <class Draw>
void draw_tiles(const Rasterizer& raster, ZPyramid& pyramid, int cell_w_log, int cell_h_log,
                int local, Draw&& draw) {
  const auto cells = [&](const TileRect& r) {  // the tile's cells of level 0, half-open
    return TileRect{r.x0 >> cell_w_log, r.y0 >> cell_h_log, ((r.x1 - 1) >> cell_w_log) + 1,
                    ((r.y1 - 1) >> cell_h_log) + 1};
  };
  tbb::parallel_for(0, raster.tiles(), [&](int tile) {
    if (raster.tile_triangles(tile) == 0) return;
    const TileRect r = raster.tile(tile);
    draw(tile, r);
    const TileRect c = cells(r);
    pyramid.update_levels(c.x0, c.y0, c.x1, c.y1, 1, local);
  });
  TileRect all{pyramid.width(0), pyramid.height(0), 0, 0};
  for (int t = 0; t < raster.tiles(); ++t) {
    if (raster.tile_triangles(t) == 0) continue;
    const TileRect c = cells(raster.tile(t));
    all = {std::min(all.x0, c.x0), std::min(all.y0, c.y0), std::max(all.x1, c.x1),
           std::max(all.y1, c.y1)};
  }
  pyramid.update_levels(all.x0, all.y0, all.x1, all.y1, local + 1, pyramid.levels());
}

}  // namespace vsd
