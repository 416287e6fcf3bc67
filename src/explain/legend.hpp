// The layout every --explain picture shares, so each reads on its own: a title strip above, the
// image's own pixels unchanged (the picture overlays the render, shifted down by the title strip),
// and a legend strip below with a labelled colour bar and/or colour swatches. For an image w x h:
//
//   rows [0, top)                  the title; top = explain_header_height(w) = 15 x scale
//   rows [top, top + h)            the image, pixel for pixel
//   rows [top + h, top + h + leg)  the legend; leg = legend_height(legend, w), 0 if it is empty
//
// and the picture is w wide. scale = explain_text_scale(w), the pixels per font unit: 1 below 600
// pixels wide, 2 below 1000, 3 below 1400, then 4 (so 960 x 720 gets a 30-row title strip). The
// strips are a dark panel, so light text and a picture's black background both stay readable.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vsd/frame.hpp"

namespace vsd {

// A continuous (or per-integer) colour scale, drawn as a bar with ticks labelled by value.
struct ColorBar {
  double lo = 0, hi = 1;               // the values at the bar's left and right ends
  bool integer = false;                // counts: one band per value, integer ticks
  std::function<Rgba8(double)> color;  // a value's colour: the same function as the image's
};

// A discrete colour explained: a square of the colour, then its label.
struct Swatch {
  Rgba8 color;
  std::string label;
};

struct Legend {
  std::optional<ColorBar> bar;   // on top, with tick labels below it
  std::string label;             // then a line of text: what is shown, its unit ...
  std::vector<Swatch> swatches;  // ... followed by the swatches, wrapping onto more lines
};

int explain_text_scale(int width);
int explain_header_height(int width);
int legend_height(const Legend& legend, int width);  // 0 for an empty legend

// The picture: `title` above `image` (its colour, copied pixel for pixel), `legend` below. A title
// too wide for the picture is drawn smaller, then cut with "..." (legend text is cut alone), so a
// tiny image still gets a valid, if terse, picture.
Frame explain_picture(const Frame& image, std::string_view title, const Legend& legend);

// The bar's tick values: lo, round values between (multiples of a step of 1, 2 or 5 times a power
// of ten, at least 1 for integers, none closer than half a step to an end), then hi; about
// max_ticks of them at most. Just {lo} (step 0) when hi <= lo.
struct Ticks {
  std::vector<double> values;
  double step = 0;
};
Ticks bar_ticks(double lo, double hi, bool integer, int max_ticks);

// A tick's label: integers as integers; other values with the decimals the step needs, one more at
// the bar's ends (lo and hi are not round).
std::string tick_label(double value, double step, bool integer, bool end);

}  // namespace vsd
