// Text for --explain pictures: stb_easy_font's segment font, rasterised at an integer scale so
// every stroke is a whole number of pixels (crisp at any size, no antialiasing to blur over a
// picture).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "vsd/frame.hpp"

namespace vsd {

struct TextStyle {
  int scale = 2;  // pixels per font unit (capitals are 7 units tall)
  Rgba8 color{240, 240, 240, 255};
  std::optional<Rgba8> outline{};  // a ring around the strokes, so text reads over any picture
};

struct TextSize {
  int width = 0, height = 0;
};

// The box one line of text occupies at `scale`: its advance (the last glyph's trailing gap
// included) by 9 font units (capitals, then descenders). Every glyph pixel lies inside it.
TextSize text_size(std::string_view text, int scale);

// Draws one line of text with its box's top-left corner at (x, y), clipped to the picture. An
// outline widens the box by max(1, scale / 2) pixels on every side. Characters outside printable
// ASCII are drawn as '?'.
void draw_text(Frame& picture, int x, int y, std::string_view text, const TextStyle& style);

// `text`, cut at a character and ended with "..." if it is wider than `max_width` at `scale`.
std::string fit_text(std::string_view text, int max_width, int scale);

// Fills the pixels [x0, x1) x [y0, y1), clipped to the picture.
void fill_rect(Frame& picture, int x0, int y0, int x1, int y1, Rgba8 color);

}  // namespace vsd
