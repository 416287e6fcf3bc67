#include "raster/z_pyramid.hpp"

#include <algorithm>
#include <limits>

namespace vsd {

void ZPyramid::reset(const float* depth, int width, int height) {
  depth_ = depth;
  dims_.clear();
  dims_.push_back({width, height, 0});
  size_t total = 0;
  for (int w = width, h = height; w > 1 || h > 1;) {
    w = (w + 1) / 2, h = (h + 1) / 2;
    dims_.push_back({w, h, total});
    total += size_t(w) * size_t(h);
  }
  cells_.assign(total, -std::numeric_limits<float>::infinity());
}

void ZPyramid::update_levels(int x0, int y0, int x1, int y1, int first, int last) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, width(0)), y1 = std::min(y1, height(0));
  if (x0 >= x1 || y0 >= y1) return;
  // The rectangle at level first - 1, in its cells, half-open.
  const int shift = first - 1;
  int cx0 = x0 >> shift, cy0 = y0 >> shift;
  int cx1 = ((x1 - 1) >> shift) + 1, cy1 = ((y1 - 1) >> shift) + 1;
  for (int l = first; l <= last && l <= levels(); ++l) {
    const int below_w = width(l - 1), below_h = height(l - 1);
    cx0 >>= 1, cy0 >>= 1, cx1 = (cx1 + 1) >> 1, cy1 = (cy1 + 1) >> 1;
    for (int y = cy0; y < cy1; ++y) {
      float* out = row(l, y);
      const int ya = 2 * y, yb = std::min(2 * y + 1, below_h - 1);
      for (int x = cx0; x < cx1; ++x) {
        const int xa = 2 * x, xb = std::min(2 * x + 1, below_w - 1);
        // The farthest of the (up to) four below: an edge cell's missing ones repeat its own.
        out[x] = std::min(std::min(at(l - 1, xa, ya), at(l - 1, xb, ya)),
                          std::min(at(l - 1, xa, yb), at(l - 1, xb, yb)));
      }
    }
  }
}

bool ZPyramid::all_above(int level, int cx0, int cy0, int cx1, int cy1, float key) const {
  cx0 = std::max(cx0, 0), cy0 = std::max(cy0, 0);
  cx1 = std::min(cx1, width(level) - 1), cy1 = std::min(cy1, height(level) - 1);
  for (int y = cy0; y <= cy1; ++y) {
    for (int x = cx0; x <= cx1; ++x) {
      if (!(at(level, x, y) > key)) return false;
    }
  }
  return true;
}

bool ZPyramid::clamp(int& x0, int& y0, int& x1, int& y1) const {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, width(0) - 1), y1 = std::min(y1, height(0) - 1);
  return x0 <= x1 && y0 <= y1 && !dims_.empty();
}

int ZPyramid::coarsest_level(int x0, int y0, int x1, int y1) const {
  int level = 0;
  while (level < levels() &&
         ((x1 >> level) - (x0 >> level) > 1 || (y1 >> level) - (y0 >> level) > 1))
    ++level;
  return level;
}

bool ZPyramid::occluded(int x0, int y0, int x1, int y1, float key) const {
  if (!clamp(x0, y0, x1, y1)) return false;
  // The coarsest useful level, then up to two finer ones (more cells, each nearer the
  // rectangle's own pixels).
  const int level = coarsest_level(x0, y0, x1, y1);
  for (int l = level; l >= std::max(0, level - 2); --l) {
    if (all_above(l, x0 >> l, y0 >> l, x1 >> l, y1 >> l, key)) return true;
  }
  return false;
}

bool ZPyramid::hidden(int x0, int y0, int x1, int y1, float key) const {
  if (!clamp(x0, y0, x1, y1)) return true;
  const int level = coarsest_level(x0, y0, x1, y1);
  return hidden_below(level, x0 >> level, y0 >> level, x1 >> level, y1 >> level, x0, y0, x1, y1,
                      key);
}

bool ZPyramid::hidden_below(int level, int cx0, int cy0, int cx1, int cy1, int x0, int y0, int x1,
                            int y1, float key) const {
  for (int y = cy0; y <= cy1; ++y) {
    for (int x = cx0; x <= cx1; ++x) {
      if (at(level, x, y) > key) continue;
      if (level == 0) return false;
      // The cell's 2 x 2 below, within the rectangle (a cell at the edge of an odd-sized level
      // has fewer).
      const int l = level - 1;
      const int bx0 = std::max(2 * x, x0 >> l), bx1 = std::min(2 * x + 1, x1 >> l);
      const int by0 = std::max(2 * y, y0 >> l), by1 = std::min(2 * y + 1, y1 >> l);
      if (!hidden_below(l, bx0, by0, bx1, by1, x0, y0, x1, y1, key)) return false;
    }
  }
  return true;
}

}  // namespace vsd
