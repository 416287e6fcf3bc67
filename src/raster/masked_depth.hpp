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
// corner's, rounded down. So the
// reference is never nearer than what is drawn at any pixel of the cell: a test against it is
// conservative. Coverage is exact: the rasteriser's spans (the top-left rule), as a mask.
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

  // Cells for a width x height picture, nothing drawn.
  void reset(int width, int height);
  int cells_x() const { return cells_x_; }
  int cells_y() const { return cells_y_; }
  // The reference layer, row-major, cells_x() a row: what a z-pyramid over it reads as level 0.
  const float* reference() const { return reference_.data(); }
  float reference(int cx, int cy) const { return reference_[cell(cx, cy)]; }
  size_t cell(int cx, int cy) const { return size_t(cy) * size_t(cells_x_) + size_t(cx); }

  struct Counts {
    uint64_t updates = 0;  // cells a triangle covered pixels of
    uint64_t skipped = 0;  // triangles that changed no cell (behind each reference, or none)
  };
  // Draws the triangles of raster's tile t (pixels r, its corners on cell boundaries, at most
  // 64 x 64) in drawing order into the cells under it, in SIMD (raster/masked_depth_simd.cpp).
  // raster's last setup was reversed-Z.
  void draw_tile(const Rasterizer& raster, int t, const TileRect& r, Counts& counts);

  // The mask of cell (cx, cy)'s pixels inside the picture.
  uint32_t full_mask(int cx, int cy) const {
    if (cx < width_ / kCellWidth && cy < height_ / kCellHeight) return ~0u;  // most
    const int columns = std::min(kCellWidth, width_ - cx * kCellWidth);
    const int rows = std::min(kCellHeight, height_ - cy * kCellHeight);
    const uint32_t row = (1u << columns) - 1;
    return rows == kCellHeight ? row * 0x01010101u : row * (0x01010101u >> (8 * (4 - rows)));
  }
  // Merges a triangle's coverage `mask` (within full_mask) of cell i at farthest key `key`, if
  // that is nearer than the cell's reference; returns whether it was. Without branches: which
  // case a cell is in follows no pattern (a fifth of the time went to mispredicted branches).
  bool merge(size_t i, uint32_t mask, float key, uint32_t full) {
    const float reference = reference_[i];
    const Working w = working_[i];
    const bool nearer = key > reference;
    // Alone over the whole cell: a reference of its own (the paper merges it into the working
    // layer, whose farther depth it then takes; this keeps the nearer bound), and the working
    // layer kept only if it is nearer still.
    const bool alone = mask == full;
    const bool stale = w.depth <= key;
    // Otherwise the paper's heuristic: much nearer than the working layer, it starts a new one;
    // merged, the working layer becomes the reference when it fills the cell.
    const bool discard = w.mask != 0 && key - w.depth > w.depth - reference;
    const float depth = std::min(discard ? kEmpty : w.depth, key);
    const uint32_t covered = (discard ? 0u : w.mask) | mask;
    const bool filled = covered == full;
    Working merged = filled ? Working{kEmpty, 0} : Working{depth, covered};
    float raised = filled ? std::max(reference, depth) : reference;
    if (alone) raised = key, merged = stale ? Working{kEmpty, 0} : w;
    reference_[i] = nearer ? raised : reference;
    working_[i] = nearer ? merged : w;
    return nearer;
  }

 private:
  static constexpr float kEmpty = std::numeric_limits<float>::infinity();
  struct Working {
    float depth;    // the farthest key drawn over `mask` since the reference (+inf: none)
    uint32_t mask;  // bit 8 * row + column of the cell's pixels drawn
  };

  std::vector<float> reference_;
  std::vector<Working> working_;
  int width_ = 0, height_ = 0, cells_x_ = 0, cells_y_ = 0;
};

}  // namespace vsd
