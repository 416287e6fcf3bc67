#include "explain/pictures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vsd/io.hpp"

namespace vsd {

Rgba8 heat_color(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // Piecewise-linear through a handful of stops of an "inferno"-like map.
  static constexpr double stops[][3] = {{0.00, 0.00, 0.02}, {0.26, 0.04, 0.41}, {0.58, 0.15, 0.40},
                                        {0.87, 0.32, 0.23}, {0.99, 0.62, 0.07}, {0.98, 0.99, 0.64}};
  constexpr int n = 6;
  const double s = t * (n - 1);
  const int i = std::min(n - 2, static_cast<int>(s));
  const double f = s - i;
  auto mix = [&](int c) {
    return static_cast<uint8_t>(std::lround(255.0 * (stops[i][c] * (1 - f) + stops[i + 1][c] * f)));
  };
  return {mix(0), mix(1), mix(2), 255};
}

void write_heatmap_png(const std::string& path, int width, int height,
                       const std::vector<uint32_t>& counts, uint32_t max_value) {
  Frame f(width, height);
  f.color.resize(counts.size());
  const double scale = max_value > 0 ? 1.0 / max_value : 0.0;
  for (size_t i = 0; i < counts.size(); ++i) f.color[i] = heat_color(counts[i] * scale);
  const int bar = std::max(2, height / 40);
  for (int y = std::max(0, height - bar); y < height; ++y) {
    for (int x = 0; x < width; ++x)
      f.color[f.pixel(x, y)] = heat_color(double(x) / std::max(1, width - 1));
  }
  write_png(path, f);
}

void write_gray_png(const std::string& path, int width, int height,
                    const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  Frame f(width, height);
  f.color.resize(values.size());
  const double range = hi > lo ? hi - lo : 1.0;
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      f.color[i] = {10, 20, 60, 255};
      continue;
    }
    const auto g = static_cast<uint8_t>(std::lround(255.0 * (1.0 - (values[i] - lo) / range)));
    f.color[i] = {g, g, g, 255};
  }
  write_png(path, f);
}

}  // namespace vsd
