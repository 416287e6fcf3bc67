// The A-buffer's pixel filters, applied to coverage masks through look-up tables (Carpenter 1984;
// notes 003: "a fragment under a wider filter is weighted by distance from the centre of the
// filter ... by a look-up table for each filter").
//
// A pixel's colour is the filter-weighted mean of the samples of the pixels around it. The box
// filter weighs the pixel's own 32 samples equally; the tent and the Gaussian reach over the 3 x 3
// pixels around it. Each filter is tabled once, per neighbour offset and mask row, as the weight of
// every byte of a mask, so the weight of a fragment's samples is four look-ups.
#pragma once

#include <array>
#include <string_view>

#include "algorithms/abuffer/coverage.hpp"

namespace vsd::abuffer {

enum class PixelFilter { kBox, kTent, kGaussian };

// The filter's name as the option `filter` spells it, and back (throws vsd::Error for others).
std::string_view filter_name(PixelFilter f);
PixelFilter filter_from_name(std::string_view name);

// The filter's (unnormalised) weight at (u, v) pixels from the centre of the pixel it is for:
// box 1 inside the pixel; tent (1 - |u| / 1.5) (1 - |v| / 1.5); Gaussian exp(-(u^2 + v^2) /
// (2 * 0.5^2)); zero beyond 1.5 pixels in x or y (box: beyond 0.5).
double filter_weight(PixelFilter f, double u, double v);

class FilterTable {
 public:
  explicit FilterTable(PixelFilter f);

  // Pixels of reach around the pixel: 0 for the box, 1 for the others (3 x 3 pixels).
  int radius() const { return radius_; }
  // The weight the pixel q gives to the samples `m` of pixel q + (dx, dy) (|dx|, |dy| <= radius);
  // the weights of all samples of the (2 radius + 1)^2 pixels add up to 1.
  float weight(int dx, int dy, Mask m) const {
    const auto& t = table_[offset(dx, dy)];
    return t[0][m & 0xFFu] + t[1][(m >> 8) & 0xFFu] + t[2][(m >> 16) & 0xFFu] + t[3][m >> 24];
  }
  float full(int dx, int dy) const { return full_[offset(dx, dy)]; }

 private:
  static int offset(int dx, int dy) { return (dy + 1) * 3 + dx + 1; }
  int radius_ = 0;
  std::array<std::array<std::array<float, 256>, kMaskRows>, 9> table_{};
  std::array<float, 9> full_{};
};

}  // namespace vsd::abuffer
