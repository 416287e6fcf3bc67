#include "explain/pictures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include "explain/legend.hpp"
#include "vsd/error.hpp"

namespace vsd {

namespace {

constexpr Rgba8 kGrayBackground{10, 20, 60, 255};

}  // namespace

void make_explain_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create explain folder: " + ec.message());
}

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

Frame heatmap_picture(int width, int height, const std::vector<uint32_t>& counts,
                      uint32_t max_value, const Caption& caption) {
  const double scale = max_value > 0 ? 1.0 / max_value : 0.0;
  auto color = [scale](double v) { return heat_color(v * scale); };
  Frame image(width, height);
  image.color.resize(counts.size());
  for (size_t i = 0; i < counts.size(); ++i) image.color[i] = color(counts[i]);
  Legend legend{ColorBar{0, double(max_value), true, color},
                caption.quantity,
                {{color(0), caption.background}}};
  return explain_picture(image, caption.title, legend);
}

Frame gray_picture(int width, int height, const std::vector<double>& values, const Caption& caption,
                   GrayScale gray) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  const double range = hi > lo ? hi - lo : 1.0;
  auto color = [=](double v) {
    const double t = (v - lo) / range;
    const auto g = static_cast<uint8_t>(std::lround(255.0 * (gray.high_is_white ? t : 1.0 - t)));
    return Rgba8{g, g, g, 255};
  };
  Frame image(width, height);
  image.color.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    image.color[i] = std::isfinite(values[i]) ? color(values[i]) : kGrayBackground;
  }
  Legend legend{std::nullopt, caption.quantity, {{kGrayBackground, caption.background}}};
  if (lo <= hi) legend.bar = ColorBar{lo, hi, gray.integer, color};  // some value is finite
  return explain_picture(image, caption.title, legend);
}

}  // namespace vsd
