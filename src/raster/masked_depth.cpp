#include "raster/masked_depth.hpp"

namespace vsd {

void MaskedDepth::reset(int width, int height) {
  width_ = width, height_ = height;
  cells_x_ = (width + kCellWidth - 1) >> kCellWidthLog;
  cells_y_ = (height + kCellHeight - 1) >> kCellHeightLog;
  reference_.assign(size_t(cells_x_) * size_t(cells_y_), -std::numeric_limits<float>::infinity());
  working_.assign(reference_.size(), Working{kEmpty, 0});
}

}  // namespace vsd
