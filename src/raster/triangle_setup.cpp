#include "raster/triangle_setup.hpp"

#include <algorithm>
#include <cmath>

namespace vsd {

Viewport::Viewport(const View& view, bool reversed_z, bool area)
    : width(view.width),
      height(view.height),
      planes(view_volume_planes(1.0 + 2.0 * kGuardBandPixels / view.width,
                                1.0 + 2.0 * kGuardBandPixels / view.height)),
      reversed(reversed_z),
      perspective(view.camera.projection == Projection::kPerspective),
      area_bounds(area),
      near(view.camera.near),
      far(view.camera.far) {}

namespace {

// Round half away from zero, inline (std::llround is a library call on baseline x86-64). Defined
// for any input: a camera whose matrices overflow (an eye at 1e300) gives infinities and NaN here,
// and converting those to an integer is undefined; clipped geometry never comes near the clamp.
int64_t round_to_int(double v) {
  constexpr double kLimit = 0x1p62;
  v = v >= -kLimit ? std::min(v, kLimit) : (v < -kLimit ? -kLimit : 0.0);
  return v >= 0 ? static_cast<int64_t>(v + 0.5) : -static_cast<int64_t>(0.5 - v);
}

}  // namespace

ScreenVertex to_screen(const Viewport& vp, const glm::dvec4& c) {
  const double inv_w = 1.0 / c.w;
  const double sx = (c.x * inv_w * 0.5 + 0.5) * vp.width;
  const double sy = (0.5 - c.y * inv_w * 0.5) * vp.height;
  // Perspective: w is the view-axis depth d; 1 - window z = (w - z) / 2w, with w - z written out
  // from the projection so that nothing cancels.
  const double z = !vp.reversed     ? c.z * inv_w * 0.5 + 0.5
                   : vp.perspective ? vp.near * (vp.far - c.w) / ((vp.far - vp.near) * c.w)
                                    : 0.5 - c.z * inv_w * 0.5;
  // Inside the guard band (the only vertices projected), the coordinates fit 32 bits.
  return {int32_t(round_to_int(sx * kSubpixel)), int32_t(round_to_int(sy * kSubpixel)),
          std::clamp(z, 0.0, 1.0), vp.depth_of(c)};
}

void project_vertex(const Viewport& vp, const glm::dmat4& mvp, const glm::vec3& position,
                    glm::dvec4& clip, uint8_t& code, ScreenVertex& screen) {
  clip = mvp * glm::dvec4(glm::dvec3(position), 1.0);
  code = uint8_t(outcode(clip, vp.planes));
  if (code) {
    screen.depth = vp.depth_of(clip);
  } else {
    screen = to_screen(vp, clip);
  }
}

namespace {

int64_t ceil_div(int64_t n, int64_t d) {  // d > 0
  return n >= 0 ? (n + d - 1) / d : -((-n) / d);
}
int64_t floor_div(int64_t n, int64_t d) {  // d > 0
  return n >= 0 ? n / d : -((-n + d - 1) / d);
}

void setup_screen_triangle(const Viewport& vp, ScreenVertex (&s)[3], uint32_t prim,
                           RasterTriangles& out, SetupCounts& counts) {
  // The bounds first: most triangles that are dropped cover no pixel centre (small and far, or
  // off the picture in the guard band), and the bounds find that without the area.
  const int64_t min_x = std::min({s[0].x, s[1].x, s[2].x}),
                max_x = std::max({s[0].x, s[1].x, s[2].x});
  const int64_t min_y = std::min({s[0].y, s[1].y, s[2].y}),
                max_y = std::max({s[0].y, s[1].y, s[2].y});
  const int64_t half = kSubpixel / 2;
  int64_t x0, x1, y0, y1;  // the pixels whose centre lies in the bounding box
  if (vp.area_bounds) {    // or whose square meets its inside
    x0 = floor_div(min_x, kSubpixel), x1 = floor_div(max_x - 1, kSubpixel);
    y0 = floor_div(min_y, kSubpixel), y1 = floor_div(max_y - 1, kSubpixel);
  } else {
    x0 = ceil_div(min_x - half, kSubpixel), x1 = floor_div(max_x - half, kSubpixel);
    y0 = ceil_div(min_y - half, kSubpixel), y1 = floor_div(max_y - half, kSubpixel);
  }
  const auto xmin = int32_t(std::max<int64_t>(0, x0));
  const auto xmax = int32_t(std::min<int64_t>(vp.width - 1, x1));
  const auto ymin = int32_t(std::max<int64_t>(0, y0));
  const auto ymax = int32_t(std::min<int64_t>(vp.height - 1, y1));
  if (xmin > xmax || ymin > ymax) {
    ++counts.degenerate;
    return;
  }
  const int64_t area =
      int64_t(s[1].x - s[0].x) * (s[2].y - s[0].y) - int64_t(s[1].y - s[0].y) * (s[2].x - s[0].x);
  if (area == 0) {
    ++counts.degenerate;
    return;
  }
  if (area < 0) std::swap(s[1], s[2]);  // wind so that the inside is E >= 0 for every edge
  // Written in place: building it on the stack and copying its 120 bytes was a fifth of the setup.
  RasterTriangle& t = out.emplace_back();
  t.xmin = xmin, t.xmax = xmax, t.ymin = ymin, t.ymax = ymax;
  // Window z is anchored at the centre of pixel (xmin, ymin), where the exact integer edge
  // functions give it as barycentric weights E_i / area of the corners' z: its error is a few ulps
  // wherever the triangle lies, and stepping from there adds only the distance within the triangle.
  const int64_t anchor_x = t.xmin * kSubpixel + half, anchor_y = t.ymin * kSubpixel + half;
  const double inv_area = 1.0 / double(area < 0 ? -area : area);
  t.z = {};
  for (int i = 0; i < 3; ++i) {
    const ScreenVertex& a = s[i];
    const ScreenVertex& b = s[(i + 1) % 3];
    const int64_t dx = int64_t(b.x) - a.x, dy = int64_t(b.y) - a.y;
    // E(p) = dx * (p.y - a.y) - dy * (p.x - a.x): positive on the inside for this winding (y down).
    t.ea[i] = int32_t(-dy);
    t.eb[i] = int32_t(dx);
    const int64_t ec = dy * a.x - dx * a.y;
    const bool top_left = dy < 0 || (dy == 0 && dx > 0);
    t.ec[i] = ec - (top_left ? 0 : 1);
    // E_i / area is the weight of the corner opposite edge i.
    const double z = s[(i + 2) % 3].z * inv_area;
    t.z.a += double(t.ea[i] * kSubpixel) * z;
    t.z.b += double(t.eb[i] * kSubpixel) * z;
    t.z.c += double(t.ea[i] * anchor_x + t.eb[i] * anchor_y + ec) * z;
  }
  t.prim = prim;
  t.z_min = corner_key_floor(std::min({s[0].z, s[1].z, s[2].z}));
  ++counts.rasterized;
}

}  // namespace

void setup_projected_triangle(const Viewport& vp, const ScreenVertex (&corner)[3], uint32_t prim,
                              RasterTriangles& out, SetupCounts& counts) {
  ScreenVertex s[3] = {corner[0], corner[1], corner[2]};
  setup_screen_triangle(vp, s, prim, out, counts);
}

void setup_triangle(const Viewport& vp, const glm::dvec4 (&clip)[3], uint32_t prim,
                    RasterTriangles& out, SetupCounts& counts) {
  unsigned all = ~0u, any = 0;
  for (const glm::dvec4& c : clip) {
    const unsigned code = outcode(c, vp.planes);
    all &= code;
    any |= code;
  }
  if (all) {
    ++counts.rejected;
    return;
  }
  if (!any) {
    ScreenVertex s[3] = {to_screen(vp, clip[0]), to_screen(vp, clip[1]), to_screen(vp, clip[2])};
    setup_screen_triangle(vp, s, prim, out, counts);
    return;
  }
  ++counts.clipped;
  ClipPolygon poly;
  poly.n = 3;
  for (int i = 0; i < 3; ++i) poly.v[i] = clip[i];
  for (int p = 0; p < 6 && poly.n >= 3; ++p) {
    if (any & (1u << p)) clip_polygon(poly, vp.planes[p]);
  }
  if (poly.n < 3) {
    ++counts.rejected;
    return;
  }
  const ScreenVertex s0 = to_screen(vp, poly.v[0]);
  for (int i = 1; i + 1 < poly.n; ++i) {
    ScreenVertex s[3] = {s0, to_screen(vp, poly.v[i]), to_screen(vp, poly.v[i + 1])};
    setup_screen_triangle(vp, s, prim, out, counts);
  }
}

}  // namespace vsd
