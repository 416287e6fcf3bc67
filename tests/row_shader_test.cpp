// vsd::RowShader colours a streamed row exactly as vsd::shade colours the whole frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace {

bool same(const vsd::Rgba8& a, const vsd::Rgba8& b) { return std::memcmp(&a, &b, 4) == 0; }

TEST(RowShader, RowsEqualTheWholeFrameShade) {
  const vsd::Scene scene = vsd::default_scene();
  const vsd::View view = vsd::test::framed(scene, 160, 120);
  const vsd::Frame frame = vsd::test::render_with("zbuffer", scene, view);
  const vsd::FlatColors flat = vsd::flat_colors(scene, view);
  for (const vsd::ShadeMode mode : {vsd::ShadeMode::kLambert, vsd::ShadeMode::kFaceIds}) {
    SCOPED_TRACE(static_cast<int>(mode));
    vsd::Frame whole = frame;
    vsd::shade(whole, scene, view, mode);
    const vsd::RowShader shader(scene, view, mode);
    std::vector<vsd::Rgba8> row(size_t(view.width));
    size_t differ = 0, covered = 0;
    for (int y = 0; y < view.height; ++y) {
      const size_t start = frame.pixel(0, y), w = size_t(view.width);
      shader.shade(
          {y, std::span(frame.face).subspan(start, w), std::span(frame.depth).subspan(start, w)},
          row);
      for (size_t x = 0; x < w; ++x) {
        differ += !same(row[x], whole.color[start + x]);
        const int32_t id = frame.face[start + x];
        covered += id >= 0;
        // Lambert on meshes is flat: the face's colour (vector output's), or the background's.
        if (mode == vsd::ShadeMode::kLambert) {
          EXPECT_TRUE(same(row[x], id < 0 ? flat.background : flat.face[size_t(id)]))
              << x << ", " << y;
        }
      }
    }
    EXPECT_EQ(differ, 0u);
    EXPECT_GT(covered, size_t(view.width * view.height) / 10);
  }
}

TEST(RowShader, DepthNeedsTheWholeFrame) {
  const vsd::Scene scene = vsd::default_scene();
  EXPECT_THROW(vsd::RowShader(scene, vsd::test::framed(scene, 8, 8), vsd::ShadeMode::kDepth),
               vsd::Error);
}

// Depth colouring needs depth alone: a depth-only frame (zbuffer's output=depth, face ids all -1)
// shows the same picture as the full frame, grey levels within one step (its depths are within
// about 1e-5 of the full frame's), background the same.
TEST(Shade, DepthColouringOfADepthOnlyFrame) {
  const vsd::Scene scene = vsd::default_scene();
  const vsd::View view = vsd::test::framed(scene, 160, 120);
  auto zb = vsd::make_algorithm("zbuffer");
  zb->build(scene);
  vsd::RenderOptions o;
  vsd::Frame full = zb->render(view, o);
  o.params["output"] = "depth";
  vsd::Frame depth = zb->render(view, o);
  ASSERT_EQ(std::count(depth.face.begin(), depth.face.end(), -1),
            std::ptrdiff_t(depth.face.size()));
  vsd::shade(full, scene, view, vsd::ShadeMode::kDepth);
  vsd::shade(depth, scene, view, vsd::ShadeMode::kDepth);
  size_t lit = 0;
  for (size_t i = 0; i < full.color.size(); ++i) {
    lit += full.face[i] >= 0;
    EXPECT_LE(std::abs(int(full.color[i].r) - int(depth.color[i].r)), 1) << "pixel " << i;
    EXPECT_EQ(full.face[i] < 0, std::isinf(depth.depth[i])) << "pixel " << i;
  }
  EXPECT_GT(lit, full.color.size() / 8);
}

}  // namespace

// encode_srgb searches a table of the values where the 8-bit code steps: it gives exactly the
// formula's code (IEC 61966-2-1, rounded to the nearest code) everywhere, at the steps too.
TEST(EncodeSrgb, EqualsTheFormula) {
  const auto formula = [](double v) {
    v = std::clamp(v, 0.0, 1.0);
    v = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
    return int(std::lround(v * 255.0));
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  for (int i = 0; i < 200000; ++i) {
    const double v = i % 2 ? u(rng) : std::pow(u(rng), 4);
    ASSERT_EQ(int(vsd::encode_srgb(v)), formula(v)) << v;
  }
  // Around every step, to the last bit.
  for (int k = 1; k <= 255; ++k) {
    double lo = 0, hi = 1;
    for (int n = 0; n < 80; ++n) {
      const double mid = 0.5 * (lo + hi);
      (formula(mid) >= k ? hi : lo) = mid;
    }
    for (double v : {std::nextafter(hi, 0.0), hi, std::nextafter(hi, 1.0)}) {
      ASSERT_EQ(int(vsd::encode_srgb(v)), formula(v)) << k << " " << v;
    }
  }
  EXPECT_EQ(vsd::encode_srgb(std::nan("")), 0);
  EXPECT_EQ(vsd::encode_srgb(1e9), 255);
}
