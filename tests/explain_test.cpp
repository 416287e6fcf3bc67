// The --explain pictures: text, the title/image/legend layout, labelled colour bars, and the
// pictures the z-buffer and the ray caster write.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "explain/legend.hpp"
#include "explain/pictures.hpp"
#include "explain/text.hpp"
#include "png_util.hpp"
#include "test_util.hpp"
#include "vsd/error.hpp"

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

TEST(ExplainLegend, TicksAreTheEndsAndRoundValuesBetween) {
  const Ticks counts = bar_ticks(0, 10, true, 11);
  EXPECT_EQ(counts.step, 1.0);
  EXPECT_EQ(counts.values, (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  // Integers never get fractional steps.
  EXPECT_EQ(bar_ticks(0, 1, true, 11).values, (std::vector<double>{0, 1}));
  // No round value within half a step of an end.
  const Ticks visited = bar_ticks(0, 147, true, 8);
  EXPECT_EQ(visited.step, 50.0);
  EXPECT_EQ(visited.values, (std::vector<double>{0, 50, 100, 147}));
  EXPECT_EQ(bar_ticks(0, 121, true, 8).values, (std::vector<double>{0, 20, 40, 60, 80, 100, 121}));
  const Ticks depth = bar_ticks(0.3312, 0.9631, false, 8);
  EXPECT_NEAR(depth.step, 0.1, 1e-12);
  const std::vector<double> want{0.3312, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.9631};
  ASSERT_EQ(depth.values.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(depth.values[i], want[i], 1e-12);
  // Large fixed-point codes, and a single value.
  EXPECT_EQ(bar_ticks(5617265, 16188779, true, 11).values,
            (std::vector<double>{5617265, 8e6, 10e6, 12e6, 14e6, 16188779}));
  const Ticks one = bar_ticks(0.5, 0.5, false, 8);
  EXPECT_EQ(one.values, (std::vector<double>{0.5}));
  EXPECT_EQ(one.step, 0.0);
}

TEST(ExplainLegend, TickLabelsHaveTheirScalesPrecision) {
  EXPECT_EQ(tick_label(10, 1, true, true), "10");
  EXPECT_EQ(tick_label(16188779, 2e6, true, true), "16188779");
  EXPECT_EQ(tick_label(0.4, 0.1, false, false), "0.4");
  EXPECT_EQ(tick_label(0.96312, 0.1, false, true), "0.96");  // an end: one more decimal
  EXPECT_EQ(tick_label(0.9985, 0.0005, false, false), "0.9985");
  EXPECT_EQ(tick_label(-1e-17, 0.1, false, false), "0.0");  // never "-0.0"
  EXPECT_EQ(tick_label(0.123456789, 0, false, true), "0.123457");
}

TEST(ExplainLegend, TextScaleGrowsWithTheWidth) {
  EXPECT_EQ(explain_text_scale(1), 1);
  EXPECT_EQ(explain_text_scale(599), 1);
  EXPECT_EQ(explain_text_scale(600), 2);
  EXPECT_EQ(explain_text_scale(960), 2);
  EXPECT_EQ(explain_text_scale(1000), 3);
  EXPECT_EQ(explain_text_scale(1920), 4);
  EXPECT_EQ(explain_text_scale(32768), 4);
  EXPECT_EQ(explain_header_height(960), 30);
  EXPECT_EQ(explain_header_height(64), 15);
}

Frame checkerboard(int w, int h) {
  Frame f = blank(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      f.color[f.pixel(x, y)] = {uint8_t(x * 7), uint8_t(y * 11), uint8_t((x + y) % 2 * 255), 255};
    }
  }
  return f;
}

// The picture holds the image pixel for pixel between the strips, whose sizes are as documented.
void expect_layout(const Frame& pic, const Frame& image, const Legend& legend) {
  const int top = explain_header_height(image.width);
  EXPECT_EQ(pic.width, image.width);
  EXPECT_EQ(pic.height, top + image.height + legend_height(legend, image.width));
  EXPECT_EQ(pic.color.size(), size_t(pic.width) * pic.height);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      ASSERT_TRUE(same(pic.color[pic.pixel(x, top + y)], image.color[image.pixel(x, y)]))
          << x << "," << y;
    }
  }
}

TEST(ExplainLegend, PictureIsTitleImageLegend) {
  const Frame image = checkerboard(320, 100);
  const Legend none;
  EXPECT_EQ(legend_height(none, 320), 0);
  const Frame pic = explain_picture(image, "a title", none);
  expect_layout(pic, image, none);
  // The title is drawn in the header strip (whose corner is the panel colour).
  Frame header = blank(320, explain_header_height(320), pic.color[0]);
  std::copy_n(pic.color.begin(), header.color.size(), header.color.begin());
  const Ink title = ink(header, pic.color[0]);
  EXPECT_GT(title.count, 0);
  EXPECT_LE(title.x1, text_size("a title", 1).width + 10);

  Legend swatches{std::nullopt, "label:", {}};
  for (int i = 0; i < 12; ++i) swatches.swatches.push_back({{uint8_t(i * 20), 0, 0, 255}, "s"});
  const Frame with = explain_picture(image, "t", swatches);
  expect_layout(with, image, swatches);
  // Twelve swatches wrap onto more lines in a narrow picture, so its legend is taller.
  const Frame narrow_image = checkerboard(40, 10);
  EXPECT_GT(legend_height(swatches, 40), legend_height(swatches, 320));
  expect_layout(explain_picture(narrow_image, "t", swatches), narrow_image, swatches);
}

TEST(ExplainLegend, ImageWithoutColourIsAnError) {
  EXPECT_THROW(explain_picture(Frame(4, 4), "t", {}), Error);
}

// The bar's top row: the footer's first row with a run of non-panel colour over half the width.
struct BarRow {
  int y = -1, x0 = 0, x1 = 0;  // the run [x0, x1)
};
BarRow bar_run(const Frame& pic, int y, Rgba8 panel) {
  int x0 = 0;
  while (x0 < pic.width && same(pic.color[pic.pixel(x0, y)], panel)) ++x0;
  int x1 = x0;
  while (x1 < pic.width && !same(pic.color[pic.pixel(x1, y)], panel)) ++x1;
  return x1 - x0 > pic.width / 2 ? BarRow{y, x0, x1} : BarRow{};
}
BarRow find_bar(const Frame& pic, int footer) {
  for (int y = footer; y < pic.height; ++y) {
    const BarRow bar = bar_run(pic, y, pic.color[pic.pixel(0, footer)]);
    if (bar.y >= 0) return bar;
  }
  return {};
}

// The rows [y0, y1) of the tick labels: the first run of rows with text below the bar.
std::pair<int, int> label_rows(const Frame& pic, const BarRow& bar) {
  auto has_text = [&](int y) {
    for (int x = 0; x < pic.width; ++x) {
      if (same(pic.color[pic.pixel(x, y)], TextStyle{}.color)) return true;
    }
    return false;
  };
  const Rgba8 panel = pic.color[pic.pixel(0, bar.y)];
  int y0 = bar.y;
  while (y0 < pic.height && bar_run(pic, y0, panel).y >= 0) ++y0;  // the bar's rows
  while (y0 < pic.height && !has_text(y0)) ++y0;
  int y1 = y0;
  while (y1 < pic.height && has_text(y1)) ++y1;
  return {y0, y1};
}

// Text-coloured pixels in the columns [x0, x1), rows [y0, y1).
int text_pixels(const Frame& pic, int x0, int x1, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) n += same(pic.color[pic.pixel(x, y)], TextStyle{}.color);
  }
  return n;
}

TEST(ExplainPictures, HeatMapBarRunsFromZeroToMaxWithLabels) {
  const int w = 320, h = 40;
  std::vector<uint32_t> counts(size_t(w) * h);
  for (size_t i = 0; i < counts.size(); ++i) counts[i] = uint32_t(i % w * 4 / w);  // 0..3
  const Frame pic = heatmap_picture(w, h, counts, 3, {"title", "things per pixel", "0: none"});
  const int top = explain_header_height(w), footer = top + h;
  EXPECT_TRUE(same(pic.color[pic.pixel(0, top)], heat_color(0)));
  EXPECT_TRUE(same(pic.color[pic.pixel(w - 1, top + h - 1)], heat_color(1)));
  EXPECT_EQ(pic.width, w);
  EXPECT_GT(pic.height, footer);
  const BarRow bar = find_bar(pic, footer);
  ASSERT_GE(bar.y, 0);
  // One band per count, 0 to 3, in order and of equal widths.
  std::vector<int> band_width(4, 0);
  int value = 0;
  for (int x = bar.x0; x < bar.x1; ++x) {
    const Rgba8 c = pic.color[pic.pixel(x, bar.y)];
    while (value < 3 && !same(c, heat_color(value * (1.0 / 3)))) ++value;
    ASSERT_TRUE(same(c, heat_color(value * (1.0 / 3)))) << x;
    ++band_width[size_t(value)];
  }
  EXPECT_TRUE(same(pic.color[pic.pixel(bar.x0, bar.y)], heat_color(0)));
  EXPECT_TRUE(same(pic.color[pic.pixel(bar.x1 - 1, bar.y)], heat_color(1)));
  for (int bw : band_width) EXPECT_NEAR(bw, (bar.x1 - bar.x0) / 4.0, 1.0);
  // Every band's tick is labelled, below the bar, the first and last included.
  const auto [label_y0, label_y1] = label_rows(pic, bar);
  EXPECT_LT(label_y0, label_y1);
  const int band = (bar.x1 - bar.x0) / 4;
  for (int b = 0; b < 4; ++b) {
    EXPECT_GT(text_pixels(pic, bar.x0 + b * band, bar.x0 + (b + 1) * band, label_y0, label_y1), 0)
        << b;
  }
  // The 0 colour's swatch is below the labels.
  int swatch = 0;
  for (int y = label_y1; y < pic.height; ++y) {
    for (int x = 0; x < w; ++x) swatch += same(pic.color[pic.pixel(x, y)], heat_color(0));
  }
  EXPECT_GT(swatch, 0);
}

TEST(ExplainPictures, GrayMapIsWhiteAtTheNearEnd) {
  const int w = 700, h = 30;
  std::vector<double> values(size_t(w) * h);
  for (size_t i = 0; i < values.size(); ++i) values[i] = 0.9 + 0.0001 * double(i % w);
  values[5] = std::numeric_limits<double>::infinity();  // background
  for (bool high : {false, true}) {
    const Frame pic = gray_picture(w, h, values, {"t", "stored", "background"}, {false, high});
    const int top = explain_header_height(w);
    const Rgba8 white{255, 255, 255, 255};
    const Rgba8 background = pic.color[pic.pixel(5, top)];
    EXPECT_FALSE(same(background, white));
    EXPECT_NE(background.b, background.r);  // blue, not grey
    EXPECT_TRUE(same(pic.color[pic.pixel(0, top)], high ? kBlack : white));
    EXPECT_TRUE(same(pic.color[pic.pixel(w - 1, top)], high ? white : kBlack));
    const BarRow bar = find_bar(pic, top + h);
    ASSERT_GE(bar.y, 0);
    EXPECT_TRUE(same(pic.color[pic.pixel(bar.x0, bar.y)], high ? kBlack : white));
    EXPECT_TRUE(same(pic.color[pic.pixel(bar.x1 - 1, bar.y)], high ? white : kBlack));
    // The lowest and highest values are labelled at the ends.
    const auto [label_y0, label_y1] = label_rows(pic, bar);
    EXPECT_GT(text_pixels(pic, 0, 60, label_y0, label_y1), 0);
    EXPECT_GT(text_pixels(pic, w - 60, w, label_y0, label_y1), 0);
    int swatch = 0;
    for (int y = top + h; y < pic.height; ++y) {
      for (int x = 0; x < w; ++x) swatch += same(pic.color[pic.pixel(x, y)], background);
    }
    EXPECT_GT(swatch, 0);
  }
}

TEST(ExplainPictures, TinyImagesGiveValidPictures) {
  const std::vector<uint32_t> counts(64 * 48, 2);
  const Frame heat =
      heatmap_picture(64, 48, counts, 2, {std::string(200, 'T'), "a long name", "x"});
  EXPECT_EQ(heat.width, 64);
  EXPECT_EQ(heat.color.size(), size_t(64) * heat.height);
  EXPECT_TRUE(same(heat.color[heat.pixel(10, explain_header_height(64))], heat_color(1)));
  for (int w : {1, 2, 3}) {
    const std::vector<uint32_t> c(size_t(w), 7);
    const Frame f = heatmap_picture(w, 1, c, 7, {"t", "q", "b"});
    EXPECT_EQ(f.width, w);
    EXPECT_EQ(f.color.size(), size_t(w) * f.height);
    EXPECT_TRUE(same(f.color[f.pixel(0, explain_header_height(w))], heat_color(1)));
  }
  // Nothing finite: no bar, just the background; one value: a bar of one value.
  const Frame none = gray_picture(1, 1, {std::numeric_limits<double>::infinity()}, {"t", "q", "b"});
  EXPECT_EQ(none.width, 1);
  const Frame flat = gray_picture(3, 2, std::vector<double>(6, 0.5), {"t", "q", "b"});
  EXPECT_TRUE(same(flat.color[flat.pixel(0, explain_header_height(3))], {255, 255, 255, 255}));
  const Frame zero = heatmap_picture(2, 2, std::vector<uint32_t>(4, 0), 0, {"t", "q", "b"});
  EXPECT_TRUE(same(zero.color[zero.pixel(1, explain_header_height(2))], heat_color(0)));
}

class ExplainFiles : public test::ScratchDirTest {};

TEST_F(ExplainFiles, AlgorithmPicturesLineUpWithTheRender) {
  Scene s;
  test::add_mesh_object(s, test::box_mesh());
  const View v = test::framed(s, 64, 48);
  RenderOptions o;
  o.explain_dir = (dir_ / "zbuffer").string();
  const Frame f = test::render_with("zbuffer", s, v, o);
  const int top = explain_header_height(64);
  int background = 0;
  for (const char* name : {"depth_buffer.png", "overdraw.png"}) {
    const test::Png p = test::read_png(dir_ / "zbuffer" / name);
    ASSERT_EQ(p.width, 64) << name;
    ASSERT_GT(p.height, top + 48) << name;
    // The background is one colour, exactly where the render has no face.
    const Rgba8 bg = p.color[size_t(top) * 64];
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 64; ++x) {
        const bool is_bg = same(p.color[size_t(top + y) * 64 + x], bg);
        EXPECT_EQ(is_bg, f.face[f.pixel(x, y)] < 0) << name << " " << x << "," << y;
        background += is_bg;
      }
    }
  }
  EXPECT_GT(background, 0);
  o.explain_dir = (dir_ / "raycast").string();
  test::render_with("raycast", s, v, o);
  for (const char* name : {"bvh.png", "nodes_visited.png"}) {
    const test::Png p = test::read_png(dir_ / "raycast" / name);
    EXPECT_EQ(p.width, 64) << name;
    EXPECT_GT(p.height, top + 48) << name;
  }
}

}  // namespace
}  // namespace vsd
