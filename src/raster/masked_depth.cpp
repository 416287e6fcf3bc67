#include "raster/masked_depth.hpp"

namespace vsd {

void MaskedDepth::reset(int width, int height) {
  width_ = width, height_ = height;
  cells_x_ = (width + kCellWidth - 1) >> kCellWidthLog;
  cells_y_ = (height + kCellHeight - 1) >> kCellHeightLog;
  stride_ = (cells_x_ + kTileCells - 1) / kTileCells * kTileCells;
  const size_t n = size_t(stride_) * size_t(cells_y_);
  reference_.assign(n, -std::numeric_limits<float>::infinity());
  working_depth_.assign(n, kEmpty);
  working_mask_.assign(n, 0);
}

}  // namespace vsd
