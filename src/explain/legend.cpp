#include "explain/legend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "explain/text.hpp"
#include "vsd/error.hpp"

namespace vsd {

namespace {

constexpr Rgba8 kPanel{40, 42, 48, 255};
constexpr Rgba8 kTick{190, 190, 196, 255};

// Lengths in font units (times the text scale): margins, a line of text and the gap after it, the
// bar and its tick marks, a swatch's square and the gaps around it.
constexpr int kPad = 3, kLine = 9, kLineGap = 3, kBar = 6, kTickMark = 3, kSwatch = 7,
              kSwatchGap = 2, kItemGap = 10;

// The bar with its tick marks and labels, and the gap below.
constexpr int kBarBlock = kBar + kTickMark + 1 + kLine + kLineGap;

struct Placed {
  int x, row;
  int swatch;        // -1 for the legend's label
  std::string text;  // cut with "..." if wider than the picture
};

// The text line's items left to right, wrapping before an item that would pass the right margin.
std::vector<Placed> flow(const Legend& legend, int width, int s) {
  std::vector<Placed> out;
  const int left = kPad * s, room = std::max(0, width - 2 * left);
  int x = left, row = 0;
  auto place = [&](int indent, const std::string& text, int swatch) {
    std::string fitted = fit_text(text, room - indent, s);
    const int w = indent + text_size(fitted, s).width;
    if (x > left && x + w > width - left) x = left, ++row;
    out.push_back({x, row, swatch, std::move(fitted)});
    x += w + kItemGap * s;
  };
  if (!legend.label.empty()) place(0, legend.label, -1);
  for (size_t i = 0; i < legend.swatches.size(); ++i) {
    place((kSwatch + kSwatchGap) * s, legend.swatches[i].label, int(i));
  }
  return out;
}

struct BarSpan {
  int x0, width;
};

BarSpan bar_span(int width, int s) {
  const int x0 = width > 2 * kPad * s ? kPad * s : 0;
  return {x0, width - 2 * x0};
}

int64_t integer_values(const ColorBar& bar) {
  return std::llround(bar.hi) - std::llround(bar.lo) + 1;
}

// The value column i of a bar `w` pixels wide shows: for integers, one equal band per value; else
// lo in the first column and hi in the last.
double bar_value(const ColorBar& bar, int i, int w) {
  if (bar.integer) {
    return std::round(bar.lo) + double(int64_t(i) * std::max<int64_t>(1, integer_values(bar)) / w);
  }
  return w > 1 ? bar.lo + (bar.hi - bar.lo) * i / (w - 1) : bar.lo;
}

// The column of a tick at `value`: the centre of its band, or where the value falls.
int tick_column(const ColorBar& bar, double value, BarSpan span) {
  if (bar.integer) {
    const double n = double(std::max<int64_t>(1, integer_values(bar)));
    return span.x0 + int((value - std::round(bar.lo) + 0.5) * span.width / n);
  }
  if (!(bar.hi > bar.lo)) return span.x0;
  return span.x0 + int(std::lround((value - bar.lo) / (bar.hi - bar.lo) * (span.width - 1)));
}

struct TickLabel {
  int tick, x, width;
  std::string text;
};

// As many tick labels as fit without touching, the bar's ends first.
std::vector<TickLabel> tick_labels(const ColorBar& bar, BarSpan span, int picture_width, int s) {
  std::vector<TickLabel> placed;
  for (int max_ticks = 11; max_ticks >= 2; --max_ticks) {
    const Ticks ticks = bar_ticks(bar.lo, bar.hi, bar.integer, max_ticks);
    const size_t n = ticks.values.size();
    std::vector<size_t> order{0};
    if (n > 1) order.push_back(n - 1);
    for (size_t k = 1; k + 1 < n; ++k) order.push_back(k);
    placed.clear();
    bool all = true;
    for (size_t k : order) {
      TickLabel l;
      l.text = tick_label(ticks.values[k], ticks.step, bar.integer, k == 0 || k + 1 == n);
      l.width = text_size(l.text, s).width;
      l.tick = tick_column(bar, ticks.values[k], span);
      // Centred on the tick (the advance ends in a one-unit gap), inside the bar's margins.
      l.x = std::clamp(l.tick - (l.width - s) / 2, span.x0,
                       std::max(span.x0, picture_width - span.x0 - l.width + s));
      const bool clear = std::none_of(placed.begin(), placed.end(), [&](const TickLabel& o) {
        return l.x < o.x + o.width + 2 * s && o.x < l.x + l.width + 2 * s;
      });
      if (clear) {
        placed.push_back(std::move(l));
      } else {
        all = false;
      }
    }
    if (all) break;
  }
  return placed;
}

void draw_bar(Frame& pic, int y, const ColorBar& bar, int s) {
  const BarSpan span = bar_span(pic.width, s);
  for (int i = 0; i < span.width; ++i) {
    fill_rect(pic, span.x0 + i, y, span.x0 + i + 1, y + kBar * s,
              bar.color(bar_value(bar, i, span.width)));
  }
  const int mark = std::max(1, s / 2);
  for (const TickLabel& l : tick_labels(bar, span, pic.width, s)) {
    fill_rect(pic, l.tick - mark / 2, y + kBar * s, l.tick - mark / 2 + mark,
              y + (kBar + kTickMark) * s, kTick);
    draw_text(pic, l.x, y + (kBar + kTickMark + 1) * s, l.text, TextStyle{s});
  }
}

void draw_title(Frame& pic, std::string_view title, int s) {
  const int header = explain_header_height(pic.width);
  const int left = pic.width > 2 * kPad * s ? kPad * s : 0;
  const int room = pic.width - 2 * left;
  int scale = s;
  while (scale > 1 && text_size(title, scale).width > room) --scale;
  draw_text(pic, left, (header - kLine * scale) / 2, fit_text(title, room, scale),
            TextStyle{scale});
}

}  // namespace

int explain_text_scale(int width) { return std::clamp((width + 200) / 400, 1, 4); }

int explain_header_height(int width) { return (2 * kPad + kLine) * explain_text_scale(width); }

int legend_height(const Legend& legend, int width) {
  const int s = explain_text_scale(width);
  const std::vector<Placed> items = flow(legend, width, s);
  if (!legend.bar && items.empty()) return 0;
  int h = 2 * kPad - kLineGap + (legend.bar ? kBarBlock : 0);
  if (!items.empty()) h += (items.back().row + 1) * (kLine + kLineGap);
  return h * s;
}

Frame explain_picture(const Frame& image, std::string_view title, const Legend& legend) {
  const int w = image.width, s = explain_text_scale(w);
  if (image.color.size() != size_t(w) * size_t(image.height)) {
    throw Error("explain picture: the image has no colour");
  }
  const int top = explain_header_height(w);
  Frame pic(w, top + image.height + legend_height(legend, w));
  pic.color.assign(size_t(w) * size_t(pic.height), kPanel);
  std::copy(image.color.begin(), image.color.end(), pic.color.begin() + ptrdiff_t(top) * w);
  draw_title(pic, title, s);
  int y = top + image.height + kPad * s;
  if (legend.bar) {
    draw_bar(pic, y, *legend.bar, s);
    y += kBarBlock * s;
  }
  const int frame = std::max(1, s / 2);
  for (const Placed& p : flow(legend, w, s)) {
    const int row_y = y + p.row * (kLine + kLineGap) * s;
    if (p.swatch < 0) {
      draw_text(pic, p.x, row_y, p.text, TextStyle{s});
      continue;
    }
    const Swatch& sw = legend.swatches[size_t(p.swatch)];
    // A light frame, so a swatch as dark as the panel still shows.
    fill_rect(pic, p.x, row_y, p.x + kSwatch * s, row_y + kSwatch * s, kTick);
    fill_rect(pic, p.x + frame, row_y + frame, p.x + kSwatch * s - frame,
              row_y + kSwatch * s - frame, sw.color);
    draw_text(pic, p.x + (kSwatch + kSwatchGap) * s, row_y, p.text, TextStyle{s});
  }
  return pic;
}

Ticks bar_ticks(double lo, double hi, bool integer, int max_ticks) {
  if (!(hi > lo)) return {{lo}, 0.0};
  const double raw = (hi - lo) / std::max(1, max_ticks - 1);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / decade;
  double step = (f <= 1 + 1e-9 ? 1 : f <= 2 + 1e-9 ? 2 : f <= 5 + 1e-9 ? 5 : 10) * decade;
  if (integer) step = std::max(step, 1.0);
  Ticks t{{lo}, step};
  // (hi - lo) / step <= max_ticks - 1, so the bounded loop reaches hi even where k * step rounds.
  const double first = std::ceil(lo / step);
  for (int k = 0; k <= max_ticks; ++k) {
    const double v = (first + k) * step;
    if (hi - v < step / 2) break;
    if (v - lo >= step / 2) t.values.push_back(v);
  }
  t.values.push_back(hi);
  return t;
}

std::string tick_label(double value, double step, bool integer, bool end) {
  char buf[64];
  if (integer) {
    std::snprintf(buf, sizeof buf, "%.0f", value);
  } else if (!(step > 0)) {
    std::snprintf(buf, sizeof buf, "%.6g", value);
  } else {
    const int decimals =
        std::clamp(int(-std::floor(std::log10(step) + 1e-9)), 0, 9) + (end ? 1 : 0);
    if (std::fabs(value) < step * 1e-9) value = 0;  // no "-0.00"
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  }
  return buf;
}

}  // namespace vsd
