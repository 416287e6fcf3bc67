// The A-buffer: coverage masks from XOR-ed edge masks, the filters' tables, the fragment lists
// (insertion, merges, splits where depths cross, compositing), and whole pictures against
// references made another way: a 64-sample ray-cast picture with the same filter (opaque scenes)
// and per-sample sorted compositing of every surface a ray meets (transparent scenes).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "abuffer_reference.hpp"
#include "algorithms/abuffer/coverage.hpp"
#include "algorithms/abuffer/filter.hpp"
#include "algorithms/abuffer/fragment_buffer.hpp"
#include "core/face_table.hpp"
#include "core/flat_scene.hpp"
#include "core/ray_generator.hpp"
#include "raster/scan.hpp"
#include "raster/triangle_setup.hpp"
#include "shade/flat.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/query.hpp"
#include "vsd/shade.hpp"

namespace vsd {
namespace {

using abuffer::Fragment;
using abuffer::FragmentBuffer;
using abuffer::kFullMask;
using abuffer::Mask;
using abuffer::PixelFilter;

constexpr PixelFilter kFilters[] = {PixelFilter::kBox, PixelFilter::kTent, PixelFilter::kGaussian};

// The masks for_each_sample_span and span_row_mask give a triangle, per pixel of a w x h image.
std::vector<Mask> masks_of(const RasterTriangle& t, int w, int h) {
  std::vector<Mask> m(size_t(w) * h, 0);
  for_each_sample_span<8, 4>(t, 0, h, [&](int row, int first, int last) {
    const int y = row / 4, j = row % 4;
    for (int x = 0; x < w; ++x) {
      m[size_t(y) * w + x] |= Mask{abuffer::span_row_mask(first, last, x)} << (8 * j);
    }
  });
  return m;
}

// The same by evaluating the exact edge functions at every sample.
std::vector<Mask> masks_by_samples(const RasterTriangle& t, int w, int h) {
  std::vector<Mask> m(size_t(w) * h, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 8; ++i) {
          const int64_t sx = int64_t(x) * 256 + 32 * i + 16, sy = int64_t(y) * 256 + 64 * j + 32;
          bool in = true;
          for (int e = 0; e < 3; ++e) in = in && t.ea[e] * sx + t.eb[e] * sy + t.ec[e] >= 0;
          if (in) m[size_t(y) * w + x] |= Mask{1} << (8 * j + i);
        }
      }
    }
  }
  return m;
}

RasterTriangles set_up(const View& v, const glm::dvec3 (&corner)[3]) {
  const Viewport vp(v, true, true);
  const glm::dmat4 mvp =
      projection_matrix(v.camera, double(v.width) / v.height) * view_matrix(v.camera);
  glm::dvec4 clip[3];
  for (int k = 0; k < 3; ++k) clip[k] = mvp * glm::dvec4(corner[k], 1.0);
  RasterTriangles out;
  SetupCounts counts;
  setup_triangle(vp, clip, 0, out, counts);
  return out;
}

// Carpenter's XOR of edge masks is the set of samples inside the triangle, the fill rule applying
// at samples as at pixel centres; triangles that share an edge share none of its samples and miss
// none; a triangle too small to cover any pixel centre still has its samples.
TEST(ABufferMasks, XorOfEdgeMasksIsTheSamplesInside) {
  const int w = 12, h = 10;
  const View v = test::pixel_view(w, h);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-2.0, 14.0);
  size_t samples = 0;
  for (int n = 0; n < 300; ++n) {
    // A quad as two triangles; corners sometimes on the sample grid, so edges pass through samples.
    glm::dvec3 q[4];
    for (auto& c : q) {
      c = {pos(rng), -pos(rng), 0.0};
      if (n % 3 == 0) c = {std::round(c.x * 8) / 8, std::round(c.y * 4) / 4, 0.0};
    }
    const glm::dvec3 a[3] = {q[0], q[1], q[2]}, b[3] = {q[0], q[2], q[3]};
    std::vector<Mask> ma(size_t(w) * h, 0), mb = ma;
    for (const RasterTriangle& t : set_up(v, a)) {
      const std::vector<Mask> m = masks_of(t, w, h);
      ASSERT_EQ(m, masks_by_samples(t, w, h)) << "triangle " << n;
      for (size_t p = 0; p < m.size(); ++p) ma[p] |= m[p];
    }
    for (const RasterTriangle& t : set_up(v, b)) {
      const std::vector<Mask> m = masks_of(t, w, h);
      for (size_t p = 0; p < m.size(); ++p) mb[p] |= m[p];
    }
    // Convex quads only: then the two triangles tile it, and the diagonal's samples go to one.
    const auto cross = [](glm::dvec3 o, glm::dvec3 p, glm::dvec3 r) {
      return (p.x - o.x) * (r.y - o.y) - (p.y - o.y) * (r.x - o.x);
    };
    const double s0 = cross(q[0], q[1], q[2]), s1 = cross(q[0], q[2], q[3]),
                 s2 = cross(q[1], q[2], q[3]), s3 = cross(q[0], q[1], q[3]);
    if (!(s0 * s1 > 0 && s2 * s3 > 0 && s0 * s2 > 0)) continue;
    for (size_t p = 0; p < ma.size(); ++p) {
      ASSERT_EQ(ma[p] & mb[p], 0u) << "quad " << n << " pixel " << p;
      samples += size_t(std::popcount(ma[p] | mb[p]));
    }
  }
  EXPECT_GT(samples, 10000u);
  // A sliver between pixel centres: no centre covered, but samples are.
  const glm::dvec3 sliver[3] = {{2.1, -2.05, 0}, {2.9, -2.05, 0}, {2.5, -2.3, 0}};
  const RasterTriangles t = set_up(v, sliver);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NE(masks_of(t[0], w, h)[size_t(2) * w + 2], 0u);
}

TEST(ABufferMasks, SpanRowMaskIsTheXorOfTwoEdgeMasks) {
  for (int x = 0; x < 3; ++x) {
    for (int first = 0; first < 24; ++first) {
      for (int last = first - 1; last < 24; ++last) {
        uint32_t expect = 0;
        for (int c = std::max(first, 8 * x); c <= std::min(last, 8 * x + 7); ++c) {
          expect |= 1u << (c - 8 * x);
        }
        EXPECT_EQ(abuffer::span_row_mask(first, last, x), expect) << first << " " << last;
      }
    }
  }
}

// The tables: every filter's weights over its reach add up to 1, and are symmetric about the
// centre; the box weighs samples equally; the tent and the Gaussian fall off with distance.
TEST(ABufferFilter, TablesAreNormalisedAndSymmetric) {
  for (PixelFilter f : kFilters) {
    const abuffer::FilterTable t(f);
    double total = 0;
    for (int dy = -t.radius(); dy <= t.radius(); ++dy) {
      for (int dx = -t.radius(); dx <= t.radius(); ++dx) {
        total += t.full(dx, dy);
        EXPECT_NEAR(t.full(dx, dy), t.full(-dx, -dy), 1e-7);
        EXPECT_NEAR(t.full(dx, dy), t.weight(dx, dy, kFullMask), 1e-7);
      }
    }
    EXPECT_NEAR(total, 1.0, 1e-6) << abuffer::filter_name(f);
    if (f == PixelFilter::kBox) {
      EXPECT_FLOAT_EQ(t.weight(0, 0, 0x0000000Fu), 4.0f / 32);
      EXPECT_EQ(t.radius(), 0);
    } else {
      EXPECT_GT(t.full(0, 0), t.full(1, 0));
      EXPECT_GT(t.full(1, 0), t.full(1, 1));
      // Within the pixel, the samples nearest the centre weigh most.
      EXPECT_GT(t.weight(0, 0, 1u << (8 * 1 + 3)), t.weight(0, 0, 1u << 0));
    }
  }
  EXPECT_EQ(abuffer::filter_from_name("tent"), PixelFilter::kTent);
  test::expect_contains(test::error_of([] { abuffer::filter_from_name("lanczos"); }),
                        "unknown filter 'lanczos'");
}

// Terms of one pixel's resolve as (face, light-weighted coverage in samples).
std::vector<std::pair<int32_t, double>> resolve(FragmentBuffer& b, size_t p = 0) {
  std::vector<std::pair<int32_t, double>> terms;
  abuffer::ResolveCounts rc;
  b.resolve(p, rc, [&](const abuffer::Term& t) {
    terms.emplace_back(t.face, double(t.weight) * std::popcount(t.mask));
  });
  return terms;
}

double coverage_of(const std::vector<std::pair<int32_t, double>>& terms, int32_t face) {
  double s = 0;
  for (const auto& [f, c] : terms) s += f == face ? c : 0.0;
  return s;
}

Fragment flat(double z, Mask m, int32_t face) { return Fragment::make(z, 0, 0, m, face); }

TEST(ABufferFragments, InsertionKeepsWhatCanShow) {
  const std::vector<float> opacity = {1.0f, 1.0f, 0.5f, 1.0f};
  FragmentBuffer b;
  b.reset(1, opacity);
  abuffer::InsertCounts c;
  // Opaque and covering: a plain entry, replaced by a nearer one, hiding a farther one.
  b.insert(0, flat(0.5, kFullMask, 0), c);
  EXPECT_EQ(b.fragments(0), 1u);
  b.insert(0, flat(0.6, kFullMask, 1), c);
  b.insert(0, flat(0.4, 0xFFu, 3), c);
  EXPECT_EQ(b.fragments(0), 1u);
  EXPECT_EQ(c.hidden, 2u);
  // A transparent fragment in front keeps what is behind it: half of face 2's light, half face 1.
  b.insert(0, flat(0.7, kFullMask, 2), c);
  EXPECT_EQ(b.fragments(0), 2u);
  auto t = resolve(b);
  EXPECT_NEAR(coverage_of(t, 2), 16.0, 1e-5);
  EXPECT_NEAR(coverage_of(t, 1), 16.0, 1e-5);
  EXPECT_NEAR(coverage_of(t, -1), 0.0, 1e-5);
  // Partial opaque fragments in front: kept, and together with the plain one they leave the
  // transparent one's light to the samples they do not cover.
  b.insert(0, flat(0.8, 0x0000FFFFu, 3), c);
  t = resolve(b);
  EXPECT_NEAR(coverage_of(t, 3), 16.0, 1e-5);
  EXPECT_NEAR(coverage_of(t, 2), 8.0, 1e-5);
  EXPECT_NEAR(coverage_of(t, 1), 8.0, 1e-5);
  // Its other half, from another triangle of the same face: merged, and now it hides the rest.
  b.insert(0, flat(0.8, 0xFFFF0000u, 3), c);
  EXPECT_EQ(c.merges, 1u);
  EXPECT_EQ(b.fragments(0), 1u);
  EXPECT_NEAR(coverage_of(resolve(b), 3), 32.0, 1e-5);
}

// Two faces crossing inside a pixel: each is nearer on its own side of the line where their
// depths are equal, and the resolve splits them there, sample by sample.
TEST(ABufferFragments, CrossingDepthsSplitWhereTheyCross) {
  const std::vector<float> opacity = {1.0f, 1.0f};
  FragmentBuffer b;
  b.reset(1, opacity);
  abuffer::InsertCounts c;
  // Face 0 nearer to the left (key falls with x), face 1 level: equal at x = centre + 0.25.
  b.insert(0, Fragment::make(0.5 + 0.25 * 0.1, -0.1, 0.0, kFullMask, 0), c);
  b.insert(0, Fragment::make(0.5, 0.0, 0.0, kFullMask, 1), c);
  EXPECT_EQ(b.fragments(0), 2u);
  abuffer::ResolveCounts rc;
  Mask of0 = 0, of1 = 0;
  b.resolve(0, rc, [&](const abuffer::Term& t) { (t.face == 0 ? of0 : of1) |= t.mask; });
  EXPECT_EQ(rc.splits, 1u);
  // Sample columns 0..5 (offsets up to +0.1875) are face 0's, 6 and 7 face 1's.
  EXPECT_EQ(of0, 0x3F3F3F3Fu);
  EXPECT_EQ(of1, 0xC0C0C0C0u);
}

// Random lists against compositing every fragment inserted at every sample, sorted by its depth
// there: whatever insertion merged, dropped or reordered, and however the resolve split crossing
// depths, each sample sees every face with the same weight.
TEST(ABufferFragments, ResolveEqualsPerSampleCompositingOfAllFragments) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kFaces = 12;
  for (int trial = 0; trial < 4000; ++trial) {
    // Each face one plane (a face is a planar polygon), level or tilted to cross others.
    std::vector<float> opacity(kFaces);
    std::vector<glm::dvec3> plane(kFaces);
    for (int f = 0; f < kFaces; ++f) {
      opacity[size_t(f)] = unit(rng) < 0.5 ? 1.0f : float(0.2 + 0.7 * unit(rng));
      const double tilt = unit(rng) < 0.5 ? 0.0 : 0.2;
      plane[size_t(f)] = {unit(rng), tilt * (unit(rng) - 0.5), tilt * (unit(rng) - 0.5)};
    }
    FragmentBuffer b;
    b.reset(1, opacity);
    abuffer::InsertCounts c;
    std::vector<Fragment> all;
    const int n = 1 + int(unit(rng) * (trial % 4 == 0 ? 40 : 8));
    for (int k = 0; k < n; ++k) {
      // Full, partial or half-plane masks.
      Mask m = unit(rng) < 0.3 ? kFullMask : Mask(rng()) | Mask(rng());
      if (unit(rng) < 0.3) m = abuffer::positive_mask(float(unit(rng) - 0.5), 1.0f, 0.5f);
      if (!m) continue;
      const auto face = int32_t(rng() % kFaces);
      const glm::dvec3 p = plane[size_t(face)];
      const Fragment f = Fragment::make(p.x, p.y, p.z, m, face);
      // Sometimes in two pieces of one face and plane (a polygon's triangles).
      if (unit(rng) < 0.3 && std::popcount(m) > 1) {
        const Mask low = m & (m - 1) & Mask(rng());
        for (Mask part : {m & ~low, low}) {
          if (!part) continue;
          Fragment piece = f;
          piece.mask = part;
          b.insert(0, piece, c);
          all.push_back(piece);
        }
      } else {
        b.insert(0, f, c);
        all.push_back(f);
      }
    }
    // weight[sample][face + 1]: from the resolve's terms, and by sorting at each sample.
    std::vector<std::array<double, kFaces + 1>> got(32), want(32);
    for (auto& w : got) w.fill(0.0);
    for (auto& w : want) w.fill(0.0);
    abuffer::ResolveCounts rc;
    b.resolve(0, rc, [&](const abuffer::Term& t) {
      for (int s = 0; s < 32; ++s) {
        if ((t.mask >> s) & 1u) got[size_t(s)][size_t(t.face + 1)] += t.weight;
      }
    });
    for (int s = 0; s < 32; ++s) {
      const int i = s % 8, j = s / 8;
      std::vector<std::pair<double, int32_t>> at;
      for (const Fragment& f : all) {
        if ((f.mask >> s) & 1u) {
          at.emplace_back(double(f.z) + double(f.dzdx) * abuffer::sample_dx(i) +
                              double(f.dzdy) * abuffer::sample_dy(j),
                          f.face);
        }
      }
      std::sort(at.begin(), at.end(), [](auto& l, auto& r) { return l.first > r.first; });
      double light = 1;
      for (const auto& [z, face] : at) {
        want[size_t(s)][size_t(face + 1)] += light * opacity[size_t(face)];
        light *= 1 - opacity[size_t(face)];
      }
      want[size_t(s)][0] += light;
      for (int f = 0; f <= kFaces; ++f) {
        ASSERT_NEAR(got[size_t(s)][size_t(f)], want[size_t(s)][size_t(f)], 1e-4)
            << "trial " << trial << " sample " << s << " face " << f - 1 << " of " << all.size();
      }
    }
  }
}

// What the ray caster and Embree check: the ids are those at the pixel centres.
TEST(ABuffer, FaceIdsAreThoseAtPixelCentres) {
  const Scene s = test::small_default_scene();
  const View v = test::framed(s, 320, 240);
  const Frame ours = test::render_with("abuffer", s, v);
  EXPECT_GE(test::face_agreement(ours, test::render_with("raycast", s, v)), 0.999);
  EXPECT_GE(test::face_agreement(ours, test::render_with("zbuffer", s, v)), 0.9999);
  EXPECT_GT(ours.stats.get("pixels_with_lists"), 0.0);
  EXPECT_GT(ours.stats.get("fragment_merges"), 0.0);  // quads' two triangles inside a pixel
  EXPECT_GT(ours.stats.get("fragment_splits"), 0.0);  // the boxes and the sheet interpenetrate
  EXPECT_GE(ours.stats.get("fragments_per_pixel_mean"), 1.0);
  EXPECT_GE(ours.stats.get("fragments_per_pixel_max"), 2.0);
  EXPECT_EQ(ours.color.size(), ours.face.size());
}

// The linear colour of every sample of a 64-sample grid (8 x 8 per pixel), from the ray
// caster's face ids at 8 times the resolution (its pixel centres are those samples).
std::vector<glm::dvec3> ray_cast_samples(const Scene& s, const View& v) {
  View fine = v;
  fine.width *= 8, fine.height *= 8;
  return test::sample_colors(s, v, test::render_with("raycast", s, fine).face);
}

Frame abuffer_frame(const Scene& s, const View& v, PixelFilter f) {
  RenderOptions o;
  o.params["filter"] = std::string(abuffer::filter_name(f));
  return test::render_with("abuffer", s, v, o);
}

// Opaque scenes: the colour is within 2/255 per channel of a 64-sample ray-cast picture with the
// same filter, and clearly closer to it than one sample per pixel is.
TEST(ABuffer, OpaqueColourMatchesSupersampledRayCasting) {
  std::vector<std::pair<std::string, Scene>> scenes = {
      {"small default scene", test::small_default_scene()}};
  const std::filesystem::path mesh = std::filesystem::path(VSD_MESH_DIR) / "fandisk.off";
  if (std::filesystem::exists(mesh)) scenes.emplace_back("fandisk", load_scene(mesh.string()));
  for (const auto& [name, s] : scenes) {
    View v = test::framed(s, 200, 150);
    const std::vector<glm::dvec3> samples = ray_cast_samples(s, v);
    for (PixelFilter f : kFilters) {
      const Frame ours = abuffer_frame(s, v, f);
      test::expect_colour_close(ours.color, test::filtered(samples, v.width, v.height, 8, 8, f),
                                2.0, name + ", " + std::string(abuffer::filter_name(f)));
    }
    // One sample per pixel (the z-buffer, flat shaded) is farther from the same reference.
    Frame z = test::render_with("zbuffer", s, v);
    shade(z, s, v, ShadeMode::kLambert);
    const Frame ours = abuffer_frame(s, v, PixelFilter::kBox);
    const std::vector<Rgba8> ref =
        test::filtered(samples, v.width, v.height, 8, 8, PixelFilter::kBox);
    const glm::dvec3 ez = test::mean_abs_error(z.color, ref),
                     ea = test::mean_abs_error(ours.color, ref);
    EXPECT_LT(ea.x + ea.y + ea.z, 0.5 * (ez.x + ez.y + ez.z)) << name;
  }
}

// Transparent quads over an opaque box: several overlapping, two crossing each other, one
// crossing the box.
Scene transparent_scene() {
  Scene s;
  s.materials = {
      Material{"opaque", {0.8f, 0.75f, 0.7f}, 1.0f}, Material{"red", {0.9f, 0.2f, 0.2f}, 0.5f},
      Material{"green", {0.2f, 0.8f, 0.3f}, 0.35f}, Material{"blue", {0.2f, 0.3f, 0.9f}, 0.7f}};
  test::add_mesh_object(s, test::box_mesh({-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}));
  s.objects.back().material = 0;
  const auto quad = [&](glm::vec3 c, glm::vec3 a, glm::vec3 b, uint32_t m) {
    Mesh q;
    q.positions = {c - a - b, c + a - b, c + a + b, c - a + b};
    q.add_face({0, 1, 2, 3});
    test::add_mesh_object(s, q);
    s.objects.back().material = m;
  };
  quad({0.3f, 0.2f, 1.5f}, {1.4f, 0.0f, 0.0f}, {0.0f, 1.1f, 0.3f}, 1);
  quad({-0.4f, -0.3f, 1.8f}, {1.0f, 0.4f, 0.0f}, {0.0f, 1.0f, -0.6f}, 2);  // crosses the red one
  quad({0.5f, -0.6f, 0.4f}, {1.2f, 0.0f, 0.9f}, {0.0f, 0.8f, 0.0f}, 3);    // crosses the box
  quad({-0.8f, 0.6f, 2.2f}, {0.6f, 0.0f, 0.0f}, {0.0f, 0.6f, 0.0f}, 3);
  return s;
}

// The exact reference: at each of the A-buffer's 8 x 4 sample positions, every surface the ray
// meets between near and far, sorted by distance and composited front to back.
std::vector<glm::dvec3> sorted_compositing_samples(const Scene& s, const View& v) {
  const SceneQuery q(s);
  const RayGenerator rays(v);
  const std::vector<glm::dvec3> color =
      face_linear_colors(face_table(s, flatten(s)), s.materials, s.light, v);
  const FaceTable table = face_table(s, flatten(s));
  std::vector<glm::dvec3> out(size_t(v.width) * 8 * size_t(v.height) * 4);
  std::vector<RayHit> hits;
  for (int sy = 0; sy < v.height * 4; ++sy) {
    for (int sx = 0; sx < v.width * 8; ++sx) {
      const PixelRay r = rays.at((sx + 0.5) / 8, (sy + 0.5) / 4);
      q.all_hits(Ray{r.origin, r.direction, v.camera.near, v.camera.far}, hits);
      glm::dvec3 c(0.0);
      double light = 1;
      for (const RayHit& hit : hits) {
        const double alpha = s.materials[table.material[size_t(hit.face)]].opacity;
        c += light * alpha * color[size_t(hit.face)];
        light *= 1 - alpha;
      }
      out[size_t(sy) * size_t(v.width * 8) + size_t(sx)] = c + light * glm::dvec3(s.background);
    }
  }
  return out;
}

TEST(ABuffer, TransparentColourMatchesSortedCompositing) {
  const Scene s = transparent_scene();
  for (Projection p : {Projection::kPerspective, Projection::kOrthographic}) {
    View v = test::framed(s, 160, 120);
    v.camera.eye = v.camera.target +
                   glm::dvec3(1.5, 1.2, 4.0) * glm::length(v.camera.eye - v.camera.target) / 4.5;
    if (p == Projection::kOrthographic) v.camera.projection = p, v.camera.ortho = 2.2;
    const std::vector<glm::dvec3> samples = sorted_compositing_samples(s, v);
    for (PixelFilter f : kFilters) {
      const Frame ours = abuffer_frame(s, v, f);
      test::expect_colour_close(
          ours.color, test::filtered(samples, v.width, v.height, 8, 4, f), 3.0,
          std::string(p == Projection::kPerspective ? "transparent, perspective, "
                                                    : "transparent, ortho, ") +
              std::string(abuffer::filter_name(f)));
      EXPECT_GT(ours.stats.get("fragment_splits"), 0.0);
    }
    // Face ids stay those of the nearest face, transparent or not.
    EXPECT_GE(test::face_agreement(abuffer_frame(s, v, PixelFilter::kBox),
                                   test::render_with("raycast", s, v)),
              0.999);
  }
}

class ABufferExplain : public test::ScratchDirTest {};

TEST_F(ABufferExplain, DrawsFragmentCountsAndMasks) {
  const Scene s = test::small_default_scene();
  RenderOptions o;
  o.explain_dir = (dir_ / "explain").string();
  test::render_with("abuffer", s, test::framed(s, 160, 120), o);
  for (const char* name : {"fragments_per_pixel.png", "masks.png"}) {
    EXPECT_TRUE(std::filesystem::exists(o.explain_dir + "/" + name)) << name;
  }
}

}  // namespace
}  // namespace vsd
