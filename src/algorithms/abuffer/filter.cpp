#include "algorithms/abuffer/filter.hpp"

#include <cmath>
#include <string>

#include "vsd/error.hpp"

namespace vsd::abuffer {

std::string_view filter_name(PixelFilter f) {
  switch (f) {
    case PixelFilter::kBox:
      return "box";
    case PixelFilter::kTent:
      return "tent";
    case PixelFilter::kGaussian:
      return "gaussian";
  }
  return "box";
}

PixelFilter filter_from_name(std::string_view name) {
  for (PixelFilter f : {PixelFilter::kBox, PixelFilter::kTent, PixelFilter::kGaussian}) {
    if (filter_name(f) == name) return f;
  }
  throw Error("abuffer: unknown filter '" + std::string(name) + "' (known: box, tent, gaussian)");
}

double filter_weight(PixelFilter f, double u, double v) {
  u = std::abs(u), v = std::abs(v);
  switch (f) {
    case PixelFilter::kBox:
      return u <= 0.5 && v <= 0.5 ? 1.0 : 0.0;
    case PixelFilter::kTent:
      return u < 1.5 && v < 1.5 ? (1.0 - u / 1.5) * (1.0 - v / 1.5) : 0.0;
    case PixelFilter::kGaussian:
      return u < 1.5 && v < 1.5 ? std::exp(-(u * u + v * v) / (2 * 0.5 * 0.5)) : 0.0;
  }
  return 0.0;
}

FilterTable::FilterTable(PixelFilter f) : radius_(f == PixelFilter::kBox ? 0 : 1) {
  // Each sample's weight, then normalised over every sample in reach.
  double sample[9][kMaskRows][kMaskColumns] = {};
  double total = 0;
  for (int dy = -radius_; dy <= radius_; ++dy) {
    for (int dx = -radius_; dx <= radius_; ++dx) {
      for (int j = 0; j < kMaskRows; ++j) {
        for (int i = 0; i < kMaskColumns; ++i) {
          const double w = filter_weight(f, dx + double(sample_dx(i)), dy + double(sample_dy(j)));
          sample[offset(dx, dy)][j][i] = w;
          total += w;
        }
      }
    }
  }
  for (int o = 0; o < 9; ++o) {
    for (int j = 0; j < kMaskRows; ++j) {
      for (int byte = 0; byte < 256; ++byte) {
        double w = 0;
        for (int i = 0; i < kMaskColumns; ++i) {
          if (byte & (1 << i)) w += sample[o][j][i];
        }
        table_[size_t(o)][size_t(j)][size_t(byte)] = float(w / total);
      }
    }
    double full = 0;
    for (int j = 0; j < kMaskRows; ++j) full += table_[size_t(o)][size_t(j)][255];
    full_[size_t(o)] = float(full);
  }
}

}  // namespace vsd::abuffer
