#include "explain/text.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace vsd {

namespace {

constexpr int kLineUnits = 9;         // the font's glyphs span rows [0, 9) of a line
constexpr int kMaxQuadsPerChar = 16;  // the font's busiest glyph has 11 strokes

// The font indexes its tables by character - 32 and reads one entry past it: printable ASCII only.
std::string printable(std::string_view text) {
  std::string s(text);
  for (char& c : s) {
    if (c < 32 || c > 126) c = '?';
  }
  return s;
}

}  // namespace

TextSize text_size(std::string_view text, int scale) {
  std::string s = printable(text);
  return {s.empty() ? 0 : stb_easy_font_width(s.data()) * scale, kLineUnits * scale};
}

void fill_rect(Frame& picture, int x0, int y0, int x1, int y1, Rgba8 color) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, picture.width), y1 = std::min(y1, picture.height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) picture.color[picture.pixel(x, y)] = color;
  }
}

void draw_text(Frame& picture, int x, int y, std::string_view text, const TextStyle& style) {
  std::string s = printable(text);
  if (s.empty()) return;
  const int scale = std::max(1, style.scale);
  const int ring = style.outline ? std::max(1, scale / 2) : 0;
  const TextSize size = text_size(s, scale);
  // The strokes come as axis-aligned quads with integer corners in font units; rasterise them
  // into a mask of the text box (plus the ring), then paint the ring and the strokes.
  std::vector<char> quads(s.size() * kMaxQuadsPerChar * 64);
  const int n = stb_easy_font_print(0, 0, s.data(), nullptr, quads.data(), int(quads.size()));
  const int mw = size.width + 2 * ring, mh = size.height + 2 * ring;
  std::vector<uint8_t> mask(size_t(mw) * mh, 0);  // 0 empty, 1 ring, 2 stroke
  for (int q = 0; q < n; ++q) {
    // Vertices are (x, y, z, rgba) in 16 bytes; the first and third are opposite corners.
    float v0[2], v2[2];
    std::memcpy(v0, quads.data() + q * 64, sizeof v0);
    std::memcpy(v2, quads.data() + q * 64 + 32, sizeof v2);
    const int qx0 = int(v0[0]) * scale + ring, qx1 = int(v2[0]) * scale + ring;
    const int qy0 = int(v0[1]) * scale + ring, qy1 = int(v2[1]) * scale + ring;
    for (int my = std::max(0, qy0 - ring); my < std::min(mh, qy1 + ring); ++my) {
      for (int mx = std::max(0, qx0 - ring); mx < std::min(mw, qx1 + ring); ++mx) {
        const bool stroke = mx >= qx0 && mx < qx1 && my >= qy0 && my < qy1;
        uint8_t& m = mask[size_t(my) * mw + mx];
        m = std::max<uint8_t>(m, stroke ? 2 : 1);
      }
    }
  }
  for (int my = 0; my < mh; ++my) {
    const int py = y - ring + my;
    if (py < 0 || py >= picture.height) continue;
    for (int mx = 0; mx < mw; ++mx) {
      const int px = x - ring + mx;
      const uint8_t m = mask[size_t(my) * mw + mx];
      if (m == 0 || px < 0 || px >= picture.width) continue;
      picture.color[picture.pixel(px, py)] = m == 2 ? style.color : *style.outline;
    }
  }
}

std::string fit_text(std::string_view text, int max_width, int scale) {
  if (text_size(text, scale).width <= max_width) return std::string(text);
  for (size_t n = text.size(); n-- > 0;) {
    std::string cut = std::string(text.substr(0, n)) + "...";
    if (text_size(cut, scale).width <= max_width) return cut;
  }
  return "";
}

}  // namespace vsd
