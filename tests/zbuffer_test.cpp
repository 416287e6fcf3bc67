// The z-buffer: visibility, statistics, culling, depth formats and thread independence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "core/backface.hpp"
#include "core/flat_scene.hpp"
#include "core/ray_generator.hpp"
#include "raster/depth_format.hpp"
#include "raster/depth_test_simd.hpp"
#include "raster/rasterizer.hpp"
#include "raster/resolve_simd.hpp"
#include "raster/triangle_input.hpp"
#include "simd_targets.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

Frame render(const Scene& s, const View& v, const RenderOptions& o = {}) {
  return test::render_with("zbuffer", s, v, o);
}

// Two overlapping squares at different depths, the nearer one listed second.
Scene two_squares(double gap) {
  test::MeshBuilder b;
  b.face({b.vertex(2, 2, -5), b.vertex(2, 12, -5), b.vertex(12, 12, -5), b.vertex(12, 2, -5)});
  b.face({b.vertex(6, 6, -5 + gap), b.vertex(6, 16, -5 + gap), b.vertex(16, 16, -5 + gap),
          b.vertex(16, 6, -5 + gap)});
  Scene s;
  test::add_mesh_object(s, b.mesh);
  return s;
}

TEST(ZBuffer, NearerFaceWinsAndOverdrawIsCounted) {
  RenderOptions counted;
  counted.pixel_counts = true;
  const Frame f = render(two_squares(1.0), test::pixel_view(20, 20), counted);
  // Without per-pixel counts the same frame, without the count only they give.
  const Frame plain = render(two_squares(1.0), test::pixel_view(20, 20));
  EXPECT_EQ(plain.face, f.face);
  EXPECT_FALSE(plain.stats.has("depth_complexity_max"));
  EXPECT_EQ(plain.stats.get("fragments_tested"), 200.0);
  EXPECT_EQ(f.face[f.pixel(3, 3)], 0);
  EXPECT_EQ(f.face[f.pixel(8, 8)], 1);  // overlap: face 1 is nearer
  EXPECT_EQ(f.face[f.pixel(14, 14)], 1);
  EXPECT_EQ(f.face[f.pixel(0, 0)], -1);
  EXPECT_TRUE(std::isinf(f.depth[f.pixel(0, 0)]));
  EXPECT_NEAR(f.depth[f.pixel(8, 8)], 14.0, 1e-5);  // eye at z = 10, face at z = -4
  EXPECT_NEAR(f.depth[f.pixel(3, 3)], 15.0, 1e-5);
  EXPECT_EQ(f.stats.get("fragments_tested"), 200.0);
  EXPECT_EQ(f.stats.get("pixels_covered"), 164.0);
  EXPECT_EQ(f.stats.get("depth_complexity_max"), 2.0);
  EXPECT_EQ(f.stats.get("fragments_written"), 200.0);  // back first, then front: every test passes
}

TEST(ZBuffer, InterpenetratingFacesSplitAlongTheirIntersection) {
  // Two squares crossing at x = 10: face 0 tilts from near (left) to far (right), face 1 the other
  // way.
  test::MeshBuilder b;
  b.face({b.vertex(0, 0, 1), b.vertex(0, 20, 1), b.vertex(20, 20, -1), b.vertex(20, 0, -1)});
  b.face({b.vertex(0, 0, -1), b.vertex(0, 20, -1), b.vertex(20, 20, 1), b.vertex(20, 0, 1)});
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const Frame f = render(s, test::pixel_view(20, 20));
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      if (x == 9 || x == 10) continue;  // within half a pixel of the intersection line
      EXPECT_EQ(f.face[f.pixel(x, y)], x < 10 ? 0 : 1) << x << "," << y;
    }
  }
}

TEST(ZBuffer, BackFaceCullingUsesTheEyeToFaceVector) {
  // A face seen from a wide-angle eye: its normal is perpendicular to the view axis (the view-plane
  // shortcut would call it edge-on), but from the eye we see its front.
  Camera c;
  c.eye = {0, 0, 0};
  c.target = {0, 0, -1};
  const glm::dvec3 normal(1, 0, 0);                           // facing +x
  EXPECT_EQ(facing(normal, {-3, 0, -2}, c), Facing::kFront);  // to the left: we see its front
  EXPECT_EQ(facing(normal, {3, 0, -2}, c), Facing::kBack);
  c.projection = Projection::kOrthographic;
  EXPECT_EQ(facing(normal, {-3, 0, -2}, c), Facing::kEdgeOn);
}

// The culling convention itself is checked for every algorithm in conventions_test.cpp; here the
// z-buffer's count of the faces it drops.
TEST(ZBuffer, CullingCountsTheFacesItDrops) {
  test::MeshBuilder b;
  b.face({b.vertex(2, 2), b.vertex(2, 8), b.vertex(8, 8), b.vertex(8, 2)});      // front
  b.face({b.vertex(12, 2), b.vertex(18, 2), b.vertex(18, 8), b.vertex(12, 8)});  // back
  Scene s;
  test::add_mesh_object(s, b.mesh);
  RenderOptions o;
  o.cull = CullMode::kBack;
  EXPECT_EQ(render(s, test::pixel_view(20, 10), o).stats.get("faces_culled"), 1.0);
  o.cull = CullMode::kNone;
  EXPECT_EQ(render(s, test::pixel_view(20, 10), o).stats.get("faces_culled"), 0.0);
}

// Two parallel planes a small gap apart, 50 units away, near plane at 0.01: window z crowds towards
// 1, so float32 window z and 16-bit fixed point cannot separate them (z-fighting) where reversed
// float and 24-bit can. Ties keep the first drawn, the far plane, so every wrong pixel shows.
Frame two_planes(double gap, DepthFormat fmt, double near) {
  test::MeshBuilder b;
  const double zs[2] = {-50 - gap, -50};
  for (double z : zs) {  // tilted a little, so window z varies over the image
    b.face({b.vertex(-10, -10, z - 0.2), b.vertex(-10, 10, z - 0.2), b.vertex(10, 10, z + 0.2),
            b.vertex(10, -10, z + 0.2)});
  }
  Scene s;
  test::add_mesh_object(s, b.mesh);
  View v;
  v.width = v.height = 64;
  v.camera.eye = {0, 0, 0};
  v.camera.target = {0, 0, -1};
  v.camera.fovy = 20;
  v.camera.near = near;
  v.camera.far = 1000;
  RenderOptions o;
  o.depth_format = fmt;
  return render(s, v, o);
}
int wrong_pixels(double gap, DepthFormat fmt, double near = 0.01) {
  int bad = 0;
  for (int32_t id : two_planes(gap, fmt, near).face) bad += id != 1;
  return bad;
}

TEST(ZBuffer, DepthFormatsShowZFighting) {
  EXPECT_EQ(wrong_pixels(0.001, DepthFormat::kReversedFloat32), 0);
  EXPECT_GT(wrong_pixels(0.001, DepthFormat::kFloat32), 64 * 64 / 4);
  EXPECT_EQ(wrong_pixels(0.1, DepthFormat::kUnorm24), 0);
  EXPECT_GT(wrong_pixels(0.1, DepthFormat::kUnorm16), 64 * 64 / 4);
}

// Reversed-Z stores 1 - window z computed from the depth itself (not as 1 minus a window z that
// rounds to 1), so its relative precision does not depend on near / far: 1e-15 / 1000 too.
TEST(ZBuffer, ReversedZSeparatesAtAnyNearFarRatio) {
  for (const double near : {1e-3, 1e-7, 1e-12, 1e-15, 1e-20}) {
    EXPECT_EQ(wrong_pixels(0.001, DepthFormat::kReversedFloat32, near), 0) << "near " << near;
  }
}

// The default depth format gives the right picture with a tiny near plane (float32 window z gave
// the first face drawn everywhere: every fragment rounded to 1).
TEST(ZBuffer, DefaultDepthFormatGivesTheRightIdsWithATinyNear) {
  EXPECT_EQ(wrong_pixels(0.01, RenderOptions{}.depth_format, 1e-7), 0);
}

// Near and far beyond a format's precision: the frame says so, and the formats that separate
// depths 0.1% apart there are the ones that give the right picture.
TEST(ZBuffer, FramesFlagDepthPrecisionBeyondTheFormat) {
  Camera c;
  c.near = 1e-7;
  c.far = 1000;
  for (const DepthFormat f : kDepthFormats) {
    SCOPED_TRACE(std::string(depth_format_name(f)));
    const bool enough = depth_resolution(f, c) <= kDepthResolutionLimit;
    EXPECT_EQ(enough, f == DepthFormat::kReversedFloat32);
    const Frame frame = two_planes(0.01, f, c.near);
    EXPECT_EQ(frame.stats.get("depth_precision_low"), enough ? 0.0 : 1.0);
    EXPECT_EQ(wrong_pixels(0.01, f, c.near) == 0, enough);
  }
  // The default camera (near 0.1, far 100): every format but 16-bit fixed point will do.
  for (const DepthFormat f : kDepthFormats) {
    EXPECT_EQ(depth_resolution(f, Camera{}) <= kDepthResolutionLimit, f != DepthFormat::kUnorm16);
  }
}

TEST(ZBuffer, UnknownAlgorithmIsAnError) { EXPECT_THROW(make_algorithm("nope"), Error); }

bool same_frame(const Frame& a, const Frame& b) {
  return a.face == b.face &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0;
}

TEST(ZBuffer, FrameIsIdenticalForEveryThreadCountAndBinning) {
  Scene s = default_scene();
  const std::string armadillo = std::string(VSD_MESH_DIR) + "/armadillo.off";
  ASSERT_TRUE(std::filesystem::exists(armadillo)) << "run `make deps` to fetch CGAL's meshes";
  Scene arm = load_scene(armadillo);
  for (const Scene* scene : {&s, &arm}) {
    View v;
    v.width = 640;
    v.height = 480;
    v.camera = frame_bounds(scene->bounds(), 640.0 / 480.0);
    auto zb = make_algorithm("zbuffer");
    zb->build(*scene);
    RenderOptions o;
    o.threads = 1;
    const Frame one = zb->render(v, o);
    for (int t : {2, 3, 8}) {
      o.threads = t;
      const Frame many = zb->render(v, o);
      EXPECT_TRUE(same_frame(one, many)) << t << " threads";
      EXPECT_EQ(one.stats.entries(), many.stats.entries());
    }
    // 2-D tiles instead of bands: the same frame.
    o.params["bins"] = "tiles";
    const Frame tiled = zb->render(v, o);
    EXPECT_TRUE(same_frame(one, tiled)) << "tiles";
    EXPECT_EQ(one.stats.entries(), tiled.stats.entries());
  }
}

}  // namespace
}  // namespace vsd

namespace vsd {
namespace {

// Small and large triangles at random, some with corners on pixel centres and edges through them
// (the fill rule's ties), some reaching far outside the picture, at random depths.
Scene depth_test_triangles(int w, int h) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  test::MeshBuilder b;
  for (int n = 0; n < 3000; ++n) {
    const double size = n % 10 == 0 ? 400 * u(rng) : (n % 3 == 0 ? 40 * u(rng) : 6 * u(rng));
    const double cx = -20 + (w + 40) * u(rng), cy = -20 + (h + 40) * u(rng);
    const double z = -5 - 80 * u(rng);
    uint32_t c[3];
    for (uint32_t& k : c) {
      double x = cx + size * (u(rng) - 0.5), y = cy + size * (u(rng) - 0.5);
      if (n % 4 == 0) x = std::floor(x) + 0.5, y = std::floor(y) + 0.5;
      k = b.vertex(x, y, z + 2 * (u(rng) - 0.5));
    }
    b.face({c[0], c[1], c[2]});
  }
  // Triangles inside one pixel with a corner on its centre, both windings: the centre is on two
  // of their edges, where the top-left rule decides.
  for (int n = 0; n < 400; ++n) {
    const double x = std::floor(w * u(rng)) + 0.5, y = std::floor(h * u(rng)) + 0.5;
    const double dx = (n % 2 ? 0.4 : -0.4) * u(rng), dy = (n % 4 < 2 ? 0.4 : -0.4) * u(rng);
    const double z = -5 - 80 * u(rng);
    const uint32_t a = b.vertex(x, y, z), p = b.vertex(x + dx, y, z), q = b.vertex(x, y + dy, z);
    b.face({a, p, q});
  }
  Scene s;
  test::add_mesh_object(s, b.mesh);
  return s;
}

// The triangles above, prepared for the rasteriser, and two views of them: orthographic in
// pixel units and a perspective one from closer than the framing.
struct SimdCase {
  int w = 203, h = 131;
  Scene scene = depth_test_triangles(w, h);
  RasterScene rs;
  std::vector<View> views;
  SimdCase() {
    rs.build(scene, flatten(scene));
    View persp = test::framed(scene, w, h);
    persp.camera.eye = persp.camera.target + (persp.camera.eye - persp.camera.target) * 0.6;
    views = {test::pixel_view(w, h), persp};
  }
};

// The SIMD depth test (raster/depth_test_simd) gives the scalar depth_test_tile's buffers and
// counts bit for bit, on every instruction set this CPU runs, the emulated one included.
TEST(ZBuffer, SimdDepthTestEqualsTheScalarOneOnEveryTarget) {
  const SimdCase c;
  const int w = c.w, h = c.h;
  const RasterScene& rs = c.rs;
  for (const View& v : c.views) {
    for (bool reversed : {true, false}) {
      for (int tile : {16, 64}) {
        Rasterizer raster;
        raster.setup(v, rs.input, tile == 16 ? w : tile, tile, reversed);
        const size_t pixels = size_t(w) * h;
        const float clear = reversed ? -std::numeric_limits<float>::infinity()
                                     : std::numeric_limits<float>::infinity();
        struct Buffers {
          std::vector<float> depth;
          std::vector<int32_t> winner;
          std::vector<uint32_t> tested;
          DepthTestCounts counts;
        };
        const auto fresh = [&] {
          return Buffers{std::vector<float>(pixels, clear),
                         std::vector<int32_t>(pixels, -1),
                         std::vector<uint32_t>(pixels, 0u),
                         {}};
        };
        // The whole picture's buffers (the z-buffer's own are per tile: also tested, through it).
        const auto whole = [&](Buffers& b) {
          return DepthBuffers<float>{b.depth.data(), b.winner.data(), b.tested.data(), 0, 0, w,
                                     pixels};
        };
        Buffers scalar = fresh();
        for (int t = 0; t < raster.tiles(); ++t) {
          if (reversed) {
            depth_test_tile<DepthTraits<DepthFormat::kReversedFloat32>>(
                raster, t, raster.tile(t), whole(scalar), scalar.counts);
          } else {
            depth_test_tile<DepthTraits<DepthFormat::kFloat32>>(raster, t, raster.tile(t),
                                                                whole(scalar), scalar.counts);
          }
        }
        ASSERT_GT(scalar.counts.written, 10000u);
        // Every path of the SIMD test is taken: one-pixel bounds, small triangles a chunk of
        // lanes wide (two pixels, on every target) and wider, and large ones.
        size_t one_pixel = 0, narrow = 0, wide = 0, large = 0;
        for (int t = 0; t < raster.tiles(); ++t) {
          raster.for_each_triangle(t, [&](const RasterTriangle& tri) {
            const int across = tri.xmax - tri.xmin, down = tri.ymax - tri.ymin;
            one_pixel += across == 0 && down == 0;
            narrow += across == 1 && down > 1;
            wide += across > 16 && across < kSmallExtent / 2;
            large += across > kSmallExtent;
          });
        }
        ASSERT_GT(one_pixel, 50u);
        ASSERT_GT(narrow, 50u);
        ASSERT_GT(wide, 50u);
        ASSERT_GT(large, 50u);
        for (const auto& [name, target] : test::simd_targets()) {
          SCOPED_TRACE(name + (reversed ? " reversed" : " float32") + " tile " +
                       std::to_string(tile));
          hwy::SetSupportedTargetsForTest(target);
          Buffers simd = fresh();
          for (int t = 0; t < raster.tiles(); ++t) {
            depth_test_tile_simd(reversed, raster, t, raster.tile(t), whole(simd), simd.counts);
          }
          EXPECT_EQ(simd.winner, scalar.winner);
          EXPECT_EQ(std::memcmp(simd.depth.data(), scalar.depth.data(), pixels * sizeof(float)), 0);
          EXPECT_EQ(simd.tested, scalar.tested);
          EXPECT_EQ(simd.counts.tested, scalar.counts.tested);
          EXPECT_EQ(simd.counts.written, scalar.counts.written);
          // Winners by slot: each pixel's slot names the scalar test's primitive.
          Buffers slots = fresh();
          for (int t = 0; t < raster.tiles(); ++t) {
            WinnerTable table;
            table.reset(raster.tile_triangles(t));
            depth_test_tile_simd(reversed, raster, t, raster.tile(t), whole(slots), slots.counts,
                                 &table);
            const TileRect tr = raster.tile(t);
            for (int y = tr.y0; y < tr.y1; ++y) {
              for (int x = tr.x0; x < tr.x1; ++x) {
                const size_t p = size_t(y) * size_t(w) + size_t(x);
                if (scalar.winner[p] < 0) {
                  ASSERT_EQ(slots.winner[p], -1) << p;
                  continue;
                }
                ASSERT_GE(slots.winner[p], 0) << p;
                ASSERT_LT(size_t(slots.winner[p]), table.size()) << p;
                ASSERT_EQ(table.primitive(size_t(slots.winner[p])), uint32_t(scalar.winner[p]))
                    << p;
              }
            }
            ASSERT_LE(table.size(), raster.tile_triangles(t));
          }
          EXPECT_EQ(slots.counts.written, scalar.counts.written);
        }
        hwy::SetSupportedTargetsForTest(0);
      }
    }
  }
}

// The z-buffer's SIMD depth test and resolve give the frame of the scalar depth test and the plane
// resolve, bit for bit, on every target, in bands and tiles.
TEST(ZBuffer, FramesEqualTheScalarTestAndThePlaneResolve) {
  const SimdCase c;
  const int w = c.w, h = c.h;
  const Scene& s = c.scene;
  const RasterScene& rs = c.rs;
  auto zb = make_algorithm("zbuffer");
  zb->build(s);
  for (const View& v : c.views) {
    for (bool reversed : {true, false}) {
      Rasterizer raster;
      raster.setup(v, rs.input, w, 16, reversed);
      const size_t pixels = size_t(w) * h;
      std::vector<float> depth(pixels, reversed ? -std::numeric_limits<float>::infinity()
                                                : std::numeric_limits<float>::infinity());
      Frame want(w, h);
      DepthTestCounts counts;
      for (int t = 0; t < raster.tiles(); ++t) {
        const DepthBuffers<float> b{depth.data(), want.face.data(), nullptr, 0, 0, w, pixels};
        if (reversed) {
          depth_test_tile<DepthTraits<DepthFormat::kReversedFloat32>>(raster, t, raster.tile(t), b,
                                                                      counts);
        } else {
          depth_test_tile<DepthTraits<DepthFormat::kFloat32>>(raster, t, raster.tile(t), b, counts);
        }
        raster.resolve(v, rs.planes, raster.tile(t), want);
      }
      for (const auto& [name, target] : test::simd_targets()) {
        for (const char* bins : {"bands", "tiles"}) {
          SCOPED_TRACE(name + " " + bins + (reversed ? " reversed" : " float32"));
          hwy::SetSupportedTargetsForTest(target);
          RenderOptions o;
          o.depth_format = reversed ? DepthFormat::kReversedFloat32 : DepthFormat::kFloat32;
          o.params["bins"] = bins;
          const Frame got = zb->render(v, o);
          EXPECT_EQ(got.face, want.face);
          EXPECT_EQ(std::memcmp(got.depth.data(), want.depth.data(), pixels * sizeof(float)), 0);
        }
      }
      hwy::SetSupportedTargetsForTest(0);
    }
  }
}

// The scalar depth test's buffer of the whole picture (window z or 1 - window z, as format F
// stores it) for view v, taken back to view-axis depth (+inf where it stayed clear): what a
// depth-only frame must hold.
template <DepthFormat F>
std::vector<float> depth_of_scalar_buffer(const SimdCase& c, const View& v) {
  using Traits = DepthTraits<F>;
  Rasterizer raster;
  raster.setup(v, c.rs.input, c.w, 16, Traits::kReversed);
  const size_t pixels = size_t(c.w) * size_t(c.h);
  std::vector<typename Traits::Stored> key(pixels, Traits::kClear);
  std::vector<int32_t> winner(pixels, -1);
  DepthTestCounts counts;
  for (int t = 0; t < raster.tiles(); ++t) {
    const DepthBuffers<typename Traits::Stored> b{key.data(), winner.data(), nullptr, 0,
                                                  0,          c.w,           pixels};
    depth_test_tile<Traits>(raster, t, raster.tile(t), b, counts);
  }
  const Viewport vp(v, Traits::kReversed);
  std::vector<float> depth(pixels);
  for (size_t i = 0; i < pixels; ++i) {
    depth[i] = key[i] == Traits::kClear ? std::numeric_limits<float>::infinity()
                                        : float(vp.depth_of_key(Traits::decode(key[i])));
  }
  return depth;
}

// zbuffer's output=depth: the depth buffer alone, bit for bit the scalar test's buffer taken
// back to view-axis depth, on every instruction set and either binning, with no face ids; and
// within the format's step of the full frame's exact depth, over exactly its covered pixels.
TEST(ZBuffer, DepthOnlyFramesHoldTheDepthBufferWithinItsStepOfTheFullFrame) {
  const SimdCase c;
  auto zb = make_algorithm("zbuffer");
  zb->build(c.scene);
  const size_t pixels = size_t(c.w) * size_t(c.h);
  for (const View& v : c.views) {
    for (const DepthFormat f : kDepthFormats) {
      const std::vector<float> want =
          f == DepthFormat::kReversedFloat32
              ? depth_of_scalar_buffer<DepthFormat::kReversedFloat32>(c, v)
          : f == DepthFormat::kFloat32 ? depth_of_scalar_buffer<DepthFormat::kFloat32>(c, v)
          : f == DepthFormat::kUnorm24 ? depth_of_scalar_buffer<DepthFormat::kUnorm24>(c, v)
                                       : depth_of_scalar_buffer<DepthFormat::kUnorm16>(c, v);
      RenderOptions o;
      o.depth_format = f;
      const Frame full = zb->render(v, o);
      o.params["output"] = "depth";
      for (const auto& [name, target] : test::simd_targets()) {
        for (const char* bins : {"bands", "tiles"}) {
          SCOPED_TRACE(name + " " + bins + " " + std::string(depth_format_name(f)));
          hwy::SetSupportedTargetsForTest(target);
          o.params["bins"] = bins;
          const Frame got = zb->render(v, o);
          EXPECT_EQ(std::memcmp(got.depth.data(), want.data(), pixels * sizeof(float)), 0);
          EXPECT_EQ(std::count(got.face.begin(), got.face.end(), -1), std::ptrdiff_t(pixels));
          EXPECT_EQ(got.stats.get("pixels_covered"), full.stats.get("pixels_covered"));
        }
      }
      hwy::SetSupportedTargetsForTest(0);
      // Against the exact depth (the pixel-centre ray on the winner's plane): the buffer holds the
      // plane of the triangle as snapped to 1/256 pixel, rounded to the format's step. On this
      // scene's steepest triangles (depth changing by up to about 1 a pixel at depth 5 to 85) the
      // snap moves depth by up to about 6e-5 of itself: measured, orthographic 6.3e-5 at most
      // (median 1e-7), perspective 1.6e-5 (median 2.5e-6).
      const Viewport vp(v, f == DepthFormat::kReversedFloat32);
      size_t far_off = 0, covered = 0;
      for (size_t i = 0; i < pixels; ++i) {
        ASSERT_EQ(std::isinf(want[i]), std::isinf(full.depth[i])) << "pixel " << i;
        if (std::isinf(want[i])) continue;
        ++covered;
        const double key = vp.depth_key(full.depth[i]);
        const double step = f == DepthFormat::kUnorm24 ? 1.0 / 16777215
                            : f == DepthFormat::kUnorm16
                                ? 1.0 / 65535
                                : std::abs(double(std::nextafter(float(key), 2.0f)) - float(key));
        const double bound = std::abs(vp.depth_of_key(std::clamp(key + 2 * step, 0.0, 1.0)) -
                                      vp.depth_of_key(std::clamp(key - 2 * step, 0.0, 1.0))) +
                             1e-4 * full.depth[i];
        far_off += std::abs(double(want[i]) - full.depth[i]) > bound;
      }
      EXPECT_GT(covered, pixels / 4);
      EXPECT_EQ(far_off, 0u) << depth_format_name(f);
    }
  }
}

// The lowest-id depth test (the hierarchical z-buffer's), drawing in reverse order, gives the
// winners and depths of the scalar test drawing in index order, on every instruction set: of equal
// depths the lowest index wins. Every triangle is there twice, so every covered pixel is a tie.
TEST(ZBuffer, LowestIdDepthTestEqualsDrawingInIndexOrderOnEveryTarget) {
  const int w = 203, h = 131;
  Scene s = depth_test_triangles(w, h);
  s.objects.push_back(s.objects.front());
  RasterScene rs;
  rs.build(s, flatten(s));
  const size_t n = rs.input.primitives(), pixels = size_t(w) * h;
  std::vector<uint32_t> reversed(n);
  for (size_t i = 0; i < n; ++i) reversed[i] = uint32_t(n - 1 - i);
  using Traits = DepthTraits<DepthFormat::kReversedFloat32>;
  for (const View& v : {test::pixel_view(w, h), test::framed(s, w, h)}) {
    Rasterizer raster;
    raster.setup(v, rs.input, w, 16, true);
    std::vector<float> want_depth(pixels, Traits::kClear);
    std::vector<int32_t> want(pixels, -1);
    DepthTestCounts counts;
    for (int t = 0; t < raster.tiles(); ++t) {
      depth_test_tile<Traits>(raster, t, raster.tile(t),
                              {want_depth.data(), want.data(), nullptr, 0, 0, w, pixels}, counts);
    }
    size_t ties_won_by_the_first = 0;
    for (const int32_t p : want) ties_won_by_the_first += p >= 0 && size_t(p) < n / 2;
    EXPECT_GT(ties_won_by_the_first, pixels / 8);
    RasterInput backwards = rs.input;
    backwards.order = reversed;
    for (const auto& [name, target] : test::simd_targets()) {
      SCOPED_TRACE(name);
      hwy::SetSupportedTargetsForTest(target);
      raster.setup(v, backwards, 64, 64, true);
      std::vector<float> depth(pixels, Traits::kClear);
      std::vector<int32_t> got(pixels, -1);
      DepthTestCounts c;
      for (int t = 0; t < raster.tiles(); ++t) {
        depth_test_lowest_id_tile_simd(raster, t, raster.tile(t),
                                       {depth.data(), got.data(), nullptr, 0, 0, w, pixels}, c);
      }
      EXPECT_EQ(got, want);
      EXPECT_EQ(std::memcmp(depth.data(), want_depth.data(), pixels * sizeof(float)), 0);
    }
    hwy::SetSupportedTargetsForTest(0);
  }
}

// The SIMD resolve (raster/resolve_simd) gives resolve_pixels' face ids and depths bit for bit, on
// every instruction set this CPU runs, with and without filling the background.
TEST(ZBuffer, SimdResolveEqualsTheScalarOneOnEveryTarget) {
  const SimdCase c;
  const int w = c.w, h = c.h;
  const RasterScene& rs = c.rs;
  for (const View& v : c.views) {
    Rasterizer raster;
    raster.setup(v, rs.input, w, 16, true);
    const size_t pixels = size_t(w) * h;
    std::vector<float> depth(pixels, -std::numeric_limits<float>::infinity());
    std::vector<int32_t> winner(pixels, -1);
    DepthTestCounts counts;
    for (int t = 0; t < raster.tiles(); ++t) {
      depth_test_tile<DepthTraits<DepthFormat::kReversedFloat32>>(
          raster, t, raster.tile(t), {depth.data(), winner.data(), nullptr, 0, 0, w, pixels},
          counts);
    }
    // Face ids unlike the primitive indices and depths, so that a gather from the wrong lane of
    // a record shows.
    std::vector<ResolvePrimitive> prims(rs.input.primitives());
    for (uint32_t p = 0; p < prims.size(); ++p)
      prims[p] = {raster.depth_range(p), rs.input.face[p] * 3 + 1};
    const RayGenerator rays(v);
    std::vector<int32_t> face(pixels);
    std::vector<float> want(pixels);
    size_t covered = 0;
    for (int y = 0; y < h; ++y) {
      const size_t row = size_t(y) * w;
      covered += resolve_pixels(row_rays(rays, y), rs.planes, prims, 0, w, &winner[row], &face[row],
                                &want[row], [&](int x) {
                                  face[row + size_t(x)] = -1;
                                  want[row + size_t(x)] = std::numeric_limits<float>::infinity();
                                });
    }
    ASSERT_GT(covered, pixels / 4);
    for (const auto& [name, target] : test::simd_targets()) {
      SCOPED_TRACE(name);
      hwy::SetSupportedTargetsForTest(target);
      for (bool fill : {true, false}) {
        std::vector<int32_t> got_face(pixels, -7);
        std::vector<float> got(pixels, 7.0f);
        size_t n = 0;
        for (int y = 0; y < h; ++y) {
          const size_t row = size_t(y) * w;
          // From x = 3, so that chunks do not start at the row's start.
          n += resolve_row_simd(row_rays(rays, y), rs.planes, prims, 3, w, &winner[row + 3],
                                &got_face[row], &got[row], fill);
        }
        for (size_t p = 0; p < pixels; ++p) {
          if (p % size_t(w) < 3) continue;
          if (winner[p] >= 0 || fill) {
            ASSERT_EQ(got_face[p], face[p]) << p;
            ASSERT_EQ(std::memcmp(&got[p], &want[p], sizeof(float)), 0) << p;
          } else {
            ASSERT_EQ(got_face[p], -7) << p;  // left alone
          }
        }
        EXPECT_GT(n, 0u);
      }
    }
    hwy::SetSupportedTargetsForTest(0);
  }
}

}  // namespace
}  // namespace vsd
