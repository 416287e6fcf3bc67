// The A-buffer's anti-aliased colour against Embree: 64 rays per pixel (an 8 x 8 grid, Embree's
// face ids at 8 times the resolution), flat colours filtered with the A-buffer's own filter, on the
// CGAL meshes and the default scene: within a mean absolute error of 2/255 per channel.
#include <string>

#include <gtest/gtest.h>

#include "../abuffer_reference.hpp"
#include "core/triangle_scene.hpp"
#include "embree_reference.hpp"
#include "oracle_views.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

void check_colour(const std::string& name, const Scene& s, const View& v) {
  View fine = v;
  fine.width *= 8, fine.height *= 8;
  const std::vector<glm::dvec3> samples =
      test::sample_colors(s, v, embree_render(triangulate(s), fine).face);
  auto a = make_algorithm("abuffer");
  a->build(s);
  for (abuffer::PixelFilter f :
       {abuffer::PixelFilter::kBox, abuffer::PixelFilter::kTent, abuffer::PixelFilter::kGaussian}) {
    RenderOptions o;
    o.params["filter"] = std::string(abuffer::filter_name(f));
    const Frame ours = a->render(v, o);
    test::expect_colour_close(ours.color, test::filtered(samples, v.width, v.height, 8, 8, f), 2.0,
                              name + " vs embree x64, " + std::string(abuffer::filter_name(f)));
  }
}

class ABufferColour : public testing::TestWithParam<const char*> {};

TEST_P(ABufferColour, MatchesEmbreeSupersampled) {
  const Scene s = load_scene(mesh_path(GetParam()));
  check_colour(GetParam(), s, framed(s, 240, 180));
}

INSTANTIATE_TEST_SUITE_P(Cgal, ABufferColour, testing::ValuesIn(kOracleMeshes));

TEST(ABufferColourScenes, DefaultSceneMatchesEmbreeSupersampled) {
  const Scene s = default_scene();
  check_colour("default scene", s, framed(s, 240, 180));
}

}  // namespace
}  // namespace vsd
