// vsd::RowShader colours a streamed row exactly as vsd::shade colours the whole frame.
#include <gtest/gtest.h>

#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "test_util.hpp"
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

}  // namespace
