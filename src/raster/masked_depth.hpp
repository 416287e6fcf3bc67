// The masked depth buffer of Masked Software Occlusion Culling: J. Hasselgren, M. Andersson,
// T. Akenine-Möller, "Masked Software Occlusion Culling", HPG 2016. Instead of a depth per pixel,
// each cell of 8 x 4 pixels keeps two layers: a reference depth that everything drawn over the
// whole cell is at least as near as, and a working layer — a coverage mask of the pixels drawn
// since, with the farthest depth drawn over them. When the working layer's mask fills the cell it
// becomes the new reference; a triangle far in front of the working layer (nearer than it by more
// than it is nearer than the reference) starts a new one, the paper's heuristic for keeping the
// nearest occluders when they come after farther ones.
//
// Depth is the reversed-Z key (1 - window z, nearer is larger, nothing drawn -inf), every value a
// lower bound on what it stands for: a triangle's depth over a cell is its plane's smallest key
// over the cell's pixels within the triangle's bounds (at a corner), no smaller than its farthest
// corner's, less a bound on its rounding. So the reference is never nearer than what is drawn at
// any pixel of the cell: a test against it is conservative. Coverage is exact: the rasteriser's
// fill rule, as a mask.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "raster/rasterizer.hpp"
#include "raster/triangle_setup.hpp"

namespace vsd {

class MaskedDepth {
 public:
  static constexpr int kCellWidthLog = 3, kCellHeightLog = 2;
  static constexpr int kCellWidth = 1 << kCellWidthLog, kCellHeight = 1 << kCellHeightLog;
  // A row of cells is stored padded to a whole number of these (a 64-pixel tile's), so that a
  // tile's row of cells is always eight in memory, its own, drawn as vectors (cells past the
  // picture's right edge are never covered).
  static constexpr int kTileCells = 8;

  // Cells for a width x height picture, nothing drawn.
  void reset(int width, int height);
  int cells_x() const { return cells_x_; }
  int cells_y() const { return cells_y_; }
  int stride() const { return stride_; }  // cells_x() padded
  // The reference layer, row-major, stride() a row: what a z-pyramid over it reads as level 0.
  const float* reference() const { return reference_.data(); }
  float reference(int cx, int cy) const { return reference_[cell(cx, cy)]; }
  size_t cell(int cx, int cy) const { return size_t(cy) * size_t(stride_) + size_t(cx); }

  struct Counts {
    uint64_t updates = 0;  // cells a triangle covered pixels of
    uint64_t skipped = 0;  // triangles that changed no cell (behind each reference, or none)
  };
  // Draws the triangles of raster's tile t (pixels r, 64 x 64 but at the picture's edges, its
  // corners on cell boundaries) in drawing order into the cells under it, in SIMD
  // (raster/masked_depth_simd.cpp). raster's last setup was reversed-Z.
  void draw_tile(const Rasterizer& raster, int t, const TileRect& r, Counts& counts);

  // The mask of cell (cx, cy)'s pixels inside the picture (0 past its right edge).
  uint32_t full_mask(int cx, int cy) const {
    if (cx < width_ / kCellWidth && cy < height_ / kCellHeight) return ~0u;  // most
    const int columns = std::min(kCellWidth, width_ - cx * kCellWidth);
    const int rows = std::min(kCellHeight, height_ - cy * kCellHeight);
    if (columns <= 0) return 0;
    const uint32_t row = (1u << columns) - 1;
    return rows == kCellHeight ? row * 0x01010101u : row * (0x01010101u >> (8 * (4 - rows)));
  }

  // The layers, for the drawing (structure of arrays: a row of cells is a vector of each).
  float* reference_data() { return reference_.data(); }
  float* working_depth() { return working_depth_.data(); }   // farthest key of the working layer
  uint32_t* working_mask() { return working_mask_.data(); }  // bit 8 * row + column drawn
  static constexpr float kEmpty = std::numeric_limits<float>::infinity();  // no working layer

 private:
  std::vector<float> reference_, working_depth_;
  std::vector<uint32_t> working_mask_;
  int width_ = 0, height_ = 0, cells_x_ = 0, cells_y_ = 0, stride_ = 0;
};

}  // namespace vsd
