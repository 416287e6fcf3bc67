// The row writers (PngWriter, NpyWriter) and the whole-frame writers built on them: pictures
// decode to what was written, at sizes stb's whole-image encoder refused, byte-for-byte the NPY
// format, and every failed write is one clear error that leaves no file behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "png_util.hpp"
#include "test_util.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace {

namespace fs = std::filesystem;
using vsd::test::error_of;
using vsd::test::expect_contains;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vsd_writers_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool same(const std::vector<vsd::Rgba8>& a, const std::vector<vsd::Rgba8>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(vsd::Rgba8)) == 0);
}

vsd::Frame pattern(int w, int h, bool translucent) {
  vsd::Frame f(w, h);
  f.color.resize(size_t(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      f.color[f.pixel(x, y)] = {uint8_t(x * 7 + y), uint8_t(y * 13), uint8_t(x ^ y),
                                uint8_t(translucent ? (x + y) * 5 : 255)};
      f.face[f.pixel(x, y)] = (x + y) % 5 - 1;
      f.depth[f.pixel(x, y)] = f.face[f.pixel(x, y)] < 0 ? INFINITY : float(x) * 0.25f + float(y);
    }
  }
  return f;
}

// IHDR's colour type: 2 RGB, 6 RGBA.
int color_type(const fs::path& png) { return static_cast<unsigned char>(slurp(png).at(25)); }

TEST(Writers, PngRoundTripsRgbAndRgba) {
  for (const bool alpha : {false, true}) {
    SCOPED_TRACE(alpha);
    const vsd::Frame f = pattern(37, 23, alpha);
    const fs::path p = scratch(alpha ? "rgba.png" : "rgb.png");
    vsd::PngWriter png(p.string(), f.width, f.height, alpha);
    for (int y = 0; y < f.height; ++y) {
      png.write_row(std::span(f.color).subspan(size_t(y) * f.width, size_t(f.width)));
    }
    png.finish();
    EXPECT_EQ(color_type(p), alpha ? 6 : 2);
    const vsd::test::Png back = vsd::test::read_png(p);
    ASSERT_EQ(back.width, f.width);
    ASSERT_EQ(back.height, f.height);
    EXPECT_TRUE(same(back.color, f.color));
  }
}

// write_png chooses RGBA only for a translucent frame, and its pixels are those the stb encoder
// (vsd's writer before libpng) gave.
TEST(Writers, WritePngDecodesAsTheStbEncoderDid) {
  for (const bool translucent : {false, true}) {
    SCOPED_TRACE(translucent);
    const vsd::Frame f = pattern(64, 40, translucent);
    const fs::path ours = scratch("ours.png"), stb = scratch("stb.png");
    vsd::write_png(ours.string(), f);
    ASSERT_TRUE(vsd::test::write_png_with_stb(stb, f.width, f.height, f.color));
    EXPECT_EQ(color_type(ours), color_type(stb));
    const vsd::test::Png a = vsd::test::read_png(ours), b = vsd::test::read_png(stb);
    ASSERT_EQ(a.width, f.width);
    EXPECT_TRUE(same(a.color, b.color));
  }
}

// The only limit on a row is the format's (2^31 - 1): libpng's default of a million pixels is
// lifted. (Pictures past the old encoder's 2^30 bytes of rows are too big for a unit test.)
TEST(Writers, PngHasNoWidthLimitButThePngFormats) {
  const int w = 1100000;
  std::vector<vsd::Rgba8> row(w);
  for (int x = 0; x < w; ++x) row[size_t(x)] = {uint8_t(x), uint8_t(x >> 8), uint8_t(x >> 16)};
  {
    const fs::path p = scratch("wide.png");
    vsd::PngWriter png(p.string(), w, 2);
    png.write_row(row);
    png.write_row(row);
    png.finish();
    const vsd::test::Png back = vsd::test::read_png(p);
    ASSERT_EQ(back.width, w);
    ASSERT_EQ(back.height, 2);
    EXPECT_TRUE(same({back.color.begin(), back.color.begin() + w}, row));
    EXPECT_TRUE(same({back.color.begin() + w, back.color.end()}, row));
  }
  {
    const fs::path p = scratch("wide_alpha.png");
    vsd::PngWriter png(p.string(), 70000, 1, true);
    png.write_row(std::span(row).first(70000));
    png.finish();
    EXPECT_EQ(vsd::test::read_png(p).width, 70000);
  }
  expect_contains(error_of([] { vsd::PngWriter("a.png", 0, 5); }), "a.png: cannot write a 0×5 PNG");
}

TEST(Writers, NpyIsTheWholeFrameFormatByteForByte) {
  const vsd::Frame f = pattern(5, 3, false);
  const fs::path whole = scratch("whole.npy"), rows = scratch("rows.npy");
  vsd::write_ids_npy(whole.string(), f);
  {
    vsd::NpyWriter npy(rows.string(), f.width, f.height, vsd::NpyWriter::Type::kInt32);
    for (int y = 0; y < f.height; ++y) npy.write_row(std::span(f.face).subspan(size_t(y) * 5, 5));
    npy.finish();
  }
  // NPY 1.0: magic, version, header length, the dict padded so the data starts at a multiple of 64,
  // the data.
  std::string dict = "{'descr': '<i4', 'fortran_order': False, 'shape': (3, 5), }";
  dict.append(128 - 10 - dict.size() - 1, ' ');
  dict.push_back('\n');
  std::string expected = std::string("\x93NUMPY\x01\x00", 8) + char(dict.size()) + '\0' + dict;
  expected.append(reinterpret_cast<const char*>(f.face.data()), f.face.size() * 4);
  EXPECT_EQ(slurp(whole), expected);
  EXPECT_EQ(slurp(rows), expected);

  vsd::write_depth_npy(whole.string(), f);
  {
    vsd::NpyWriter npy(rows.string(), f.width, f.height, vsd::NpyWriter::Type::kFloat32);
    for (int y = 0; y < f.height; ++y) npy.write_row(std::span(f.depth).subspan(size_t(y) * 5, 5));
    npy.finish();
  }
  const std::string depth = slurp(whole);
  EXPECT_EQ(depth.substr(10, 25), "{'descr': '<f4', 'fortran");
  EXPECT_EQ(depth.size(), 128 + f.depth.size() * 4);
  EXPECT_EQ(depth.substr(128), std::string(reinterpret_cast<const char*>(f.depth.data()), 60));
  EXPECT_EQ(slurp(rows), depth);
}

TEST(Writers, FullDiskIsOneErrorForEveryWriter) {
  const std::string full = "/dev/full: cannot write: No space left on device";
  const vsd::Frame f = pattern(300, 200, false);
  EXPECT_EQ(error_of([&] { vsd::write_png("/dev/full", f); }), full);
  EXPECT_EQ(error_of([&] { vsd::write_ids_npy("/dev/full", f); }), full);
  EXPECT_EQ(error_of([&] { vsd::write_depth_npy("/dev/full", f); }), full);
  // A picture larger than stdio's buffer fails at a row, inside libpng's write callback.
  const std::vector<vsd::Rgba8> row(100000, vsd::Rgba8{1, 2, 3});
  EXPECT_EQ(error_of([&] {
              vsd::PngWriter png("/dev/full", 100000, 50);
              for (int y = 0; y < 50; ++y) png.write_row(row);
              png.finish();
            }),
            full);
  const std::vector<float> depths(100000, 1.0f);
  EXPECT_EQ(error_of([&] {
              vsd::NpyWriter npy("/dev/full", 100000, 50, vsd::NpyWriter::Type::kFloat32);
              for (int y = 0; y < 50; ++y) npy.write_row(depths);
              npy.finish();
            }),
            full);
}

TEST(Writers, UnfinishedOrWrongRowsLeaveNoFile) {
  const fs::path p = scratch("unfinished.png"), q = scratch("unfinished.npy");
  const std::vector<vsd::Rgba8> row(8);
  {
    vsd::PngWriter png(p.string(), 8, 4);
    png.write_row(row);
    EXPECT_TRUE(fs::exists(p));
    EXPECT_EQ(error_of([&] { png.finish(); }), p.string() + ": cannot write: 1 of 4 rows written");
    expect_contains(error_of([&] { png.write_row(std::span(row).first(7)); }), "expected 8");
  }
  EXPECT_FALSE(fs::exists(p));
  {
    vsd::NpyWriter npy(q.string(), 8, 1, vsd::NpyWriter::Type::kInt32);
    expect_contains(error_of([&] { npy.write_row(std::vector<float>(8)); }), "a row of depths");
    npy.write_row(std::vector<int32_t>(8));
    expect_contains(error_of([&] { npy.write_row(std::vector<int32_t>(8)); }), "more rows");
  }
  EXPECT_FALSE(fs::exists(q));
  EXPECT_EQ(error_of([] { vsd::PngWriter("/nonexistent/x.png", 4, 4); }),
            "/nonexistent/x.png: cannot write: No such file or directory");
}

}  // namespace
