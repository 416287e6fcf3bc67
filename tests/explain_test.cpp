// The --explain pictures' text: glyphs, outlines, clipping.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "explain/text.hpp"

namespace vsd {
namespace {

constexpr Rgba8 kBlack{0, 0, 0, 255};

bool same(Rgba8 a, Rgba8 b) { return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a; }

Frame blank(int w, int h, Rgba8 c = kBlack) {
  Frame f(w, h);
  f.color.assign(size_t(w) * h, c);
  return f;
}

// The pixels of `f` that are not `background`, as a count, and their bounding box.
struct Ink {
  int count = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // box [x0, x1) x [y0, y1)
};
Ink ink(const Frame& f, Rgba8 background = kBlack) {
  Ink k;
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      if (same(f.color[f.pixel(x, y)], background)) continue;
      ++k.count;
      k.x0 = std::min(k.x0, x), k.y0 = std::min(k.y0, y);
      k.x1 = std::max(k.x1, x + 1), k.y1 = std::max(k.y1, y + 1);
    }
  }
  return k;
}

TEST(ExplainText, GlyphStrokesAreWholeScaledPixels) {
  // The font's 'l' is one stroke one unit wide and seven tall: at scale 2 a 2 x 14 block.
  Frame f = blank(40, 40);
  const TextStyle white{2, {255, 255, 255, 255}};
  draw_text(f, 5, 7, "l", white);
  const Ink k = ink(f);
  EXPECT_EQ(k.count, 2 * 14);
  EXPECT_EQ(k.x0, 5);
  EXPECT_EQ(k.x1, 7);
  EXPECT_EQ(k.y0, 7);
  EXPECT_EQ(k.y1, 21);
  EXPECT_TRUE(same(f.color[f.pixel(5, 7)], white.color));
}

TEST(ExplainText, InkStaysInsideTheTextBox) {
  std::string all;
  for (char c = 32; c < 127; ++c) all += c;
  for (int scale : {1, 3}) {
    const TextSize size = text_size(all, scale);
    EXPECT_EQ(size.height, 9 * scale);
    Frame f = blank(size.width + 20, size.height + 20);
    draw_text(f, 10, 10, all, {scale, {255, 255, 255, 255}});
    const Ink k = ink(f);
    EXPECT_GT(k.count, 0);
    EXPECT_GE(k.x0, 10);
    EXPECT_GE(k.y0, 10);
    EXPECT_LE(k.x1, 10 + size.width);
    EXPECT_LE(k.y1, 10 + size.height);
    // Descenders reach the box's last row, and the last glyph ('~') ends near its right side.
    EXPECT_EQ(k.y1, 10 + size.height);
    EXPECT_GE(k.x1, 10 + size.width - 2 * scale);
  }
}

TEST(ExplainText, OutlineRingsTheStrokes) {
  const TextStyle style{2, {255, 255, 255, 255}, Rgba8{1, 2, 3, 255}};
  const TextSize size = text_size("Ag", 2);
  Frame f = blank(60, 40);
  draw_text(f, 10, 10, "Ag", style);
  const Ink k = ink(f);
  // The ring is max(1, scale / 2) = 1 pixel wide, around the strokes and inside the widened box.
  EXPECT_GE(k.x0, 9);
  EXPECT_GE(k.y0, 9);
  EXPECT_LE(k.x1, 10 + size.width + 1);
  EXPECT_EQ(k.y1, 10 + size.height + 1);
  int strokes = 0, ring = 0;
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const Rgba8 c = f.color[f.pixel(x, y)];
      if (same(c, style.color)) {
        ++strokes;
        // Every stroke pixel's neighbours are strokes or ring: never the picture behind.
        for (int d = 0; d < 4; ++d) {
          const int nx = x + (d == 0) - (d == 1), ny = y + (d == 2) - (d == 3);
          EXPECT_FALSE(same(f.color[f.pixel(nx, ny)], kBlack)) << x << "," << y;
        }
      } else if (same(c, *style.outline)) {
        ++ring;
      }
    }
  }
  Frame plain = blank(60, 40);
  draw_text(plain, 10, 10, "Ag", {2, style.color});
  EXPECT_EQ(strokes, ink(plain).count);  // the ring never covers a stroke
  EXPECT_GT(ring, 0);
}

TEST(ExplainText, ClippedDrawingIsAWindowOfTheFullOne) {
  const TextStyle style{2, {255, 255, 255, 255}, kBlack};
  Frame full = blank(100, 40, {9, 9, 9, 255});
  draw_text(full, 10, 10, "Hi!", style);
  // The same text drawn into a 12 x 8 picture whose corner is at (12, 13) of the big one, cut on
  // its left and top, at (2, 3), cut on its right and bottom, and at (30, 14).
  for (const auto& [ox, oy] : {std::pair{-12, -13}, std::pair{-2, -3}, std::pair{-30, -14}}) {
    Frame small = blank(12, 8, {9, 9, 9, 255});
    draw_text(small, 10 + ox, 10 + oy, "Hi!", style);
    for (int y = 0; y < 8; ++y) {
      for (int x = 0; x < 12; ++x) {
        ASSERT_TRUE(same(small.color[small.pixel(x, y)], full.color[full.pixel(x - ox, y - oy)]))
            << ox << "," << oy << ": " << x << "," << y;
      }
    }
  }
}

TEST(ExplainText, NonPrintableCharactersDrawAsQuestionMarks) {
  Frame a = blank(80, 20), b = blank(80, 20);
  draw_text(a, 1, 1, "x\x01\xc3\xa9\x7f", {1});  // a control character, UTF-8 'e' acute, DEL
  draw_text(b, 1, 1, "x????", {1});
  EXPECT_EQ(a.color.size(), b.color.size());
  for (size_t i = 0; i < a.color.size(); ++i) ASSERT_TRUE(same(a.color[i], b.color[i])) << i;
  EXPECT_EQ(text_size("\x01", 2).width, text_size("?", 2).width);
}

TEST(ExplainText, FitTextCutsWithAnEllipsis) {
  EXPECT_EQ(fit_text("short", 1000, 2), "short");
  const std::string cut = fit_text("a rather long title for a tiny picture", 60, 1);
  EXPECT_LE(text_size(cut, 1).width, 60);
  EXPECT_EQ(cut.substr(cut.size() - 3), "...");
  EXPECT_EQ(cut.substr(0, 3), "a r");
  EXPECT_EQ(fit_text("anything", 2, 1), "");
}

TEST(ExplainText, FillRectIsClipped) {
  Frame f = blank(10, 10);
  fill_rect(f, -5, 8, 3, 20, {255, 0, 0, 255});
  const Ink k = ink(f);
  EXPECT_EQ(k.count, 3 * 2);
  EXPECT_EQ(k.x0, 0);
  EXPECT_EQ(k.y0, 8);
  EXPECT_EQ(k.x1, 3);
  EXPECT_EQ(k.y1, 10);
}

}  // namespace
}  // namespace vsd
