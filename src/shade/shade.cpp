#include "vsd/shade.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/face_table.hpp"
#include "core/hash.hpp"
#include "shade/flat.hpp"
#include "vsd/error.hpp"

namespace vsd {
namespace {

uint8_t to_byte(double v) {
  return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

// Hue steps by the golden ratio, which keeps consecutive ids (neighbours in a mesh) far apart on
// the colour wheel; saturation and value vary with a hash so ids a hue-cycle apart still differ.
Rgba8 id_color(int32_t id) {
  const uint64_t h = splitmix64(static_cast<uint64_t>(static_cast<uint32_t>(id)));
  const double hue = std::fmod(static_cast<double>(id) * 0.6180339887498949, 1.0) * 6.0;
  const double s = 0.55 + 0.4 * static_cast<double>(h & 0xff) / 255.0;
  const double v = 0.7 + 0.3 * static_cast<double>((h >> 8) & 0xff) / 255.0;
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  return {to_byte(rgb[sector][0]), to_byte(rgb[sector][1]), to_byte(rgb[sector][2])};
}

// Covered pixels are those with a finite depth (background is +inf): a depth-only frame has no
// face ids.
void shade_depth(Frame& frame) {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (size_t i = 0; i < frame.face.size(); ++i) {
    if (std::isfinite(frame.depth[i])) {
      lo = std::min(lo, frame.depth[i]);
      hi = std::max(hi, frame.depth[i]);
    }
  }
  const double range = static_cast<double>(hi) - static_cast<double>(lo);
  for (size_t i = 0; i < frame.face.size(); ++i) {
    const float d = frame.depth[i];
    if (!std::isfinite(d)) {
      frame.color[i] = Rgba8{0, 0, 0};
      continue;
    }
    const uint8_t g = to_byte(range > 0 ? (static_cast<double>(hi) - d) / range : 1.0);
    frame.color[i] = Rgba8{g, g, g};
  }
}

// Spheres (CSG sphere leaves too) have no face plane: their normal comes from each pixel's hit
// point, taken back into the sphere's object space (so a scaled sphere shades as the ellipsoid it
// is).
struct SphereFace {
  glm::dmat4 to_object;
  glm::dmat3 normal_to_world;
  glm::dvec3 center;
};

// Flat Lambert shading of a face with normal n (either side: the one the viewer sees) under the
// scene's directional light.
class Lambert {
 public:
  Lambert(const std::vector<Material>& materials, const DirectionalLight& light,
          const FaceTable& table)
      : materials_(materials), light_(light), table_(table) {
    const double len = glm::length(glm::dvec3(light.direction));
    to_light_ = len > 0 ? -glm::dvec3(light.direction) / len : glm::dvec3(0.0);
    ambient_ = std::clamp(static_cast<double>(light.ambient), 0.0, 1.0);
  }
  glm::dvec3 linear(size_t face, glm::dvec3 n, const glm::dvec3& to_face) const {
    if (glm::dot(n, to_face) > 0) n = -n;  // the side the viewer sees
    const uint32_t m = table_.material[face];
    const glm::vec3 c = m < materials_.size() ? materials_[m].base_color : Material{}.base_color;
    return glm::dvec3(c) * glm::dvec3(light_.color) *
           (ambient_ + (1.0 - ambient_) * std::max(0.0, glm::dot(n, to_light_)));
  }
  Rgba8 operator()(size_t face, glm::dvec3 n, const glm::dvec3& to_face) const {
    return encode_srgb(linear(face, n, to_face));
  }

 private:
  const std::vector<Material>& materials_;
  const DirectionalLight& light_;
  const FaceTable& table_;
  glm::dvec3 to_light_;
  double ambient_;
};

// Polygons are flat: one colour per face (a sphere's, from its zero normal, is the ambient
// fallback for a pixel without a finite depth), linear.
std::vector<glm::dvec3> face_linear_colors(const View& view, const FaceTable& table,
                                           const Lambert& lit) {
  const bool perspective = view.camera.projection == Projection::kPerspective;
  const glm::dvec3 forward = camera_basis(view.camera).forward;
  std::vector<glm::dvec3> colors(table.normal.size());
  for (size_t f = 0; f < colors.size(); ++f) {
    const glm::dvec3 to_face = perspective ? glm::dvec3(table.point[f]) - view.camera.eye : forward;
    colors[f] = lit.linear(f, glm::dvec3(table.normal[f]), to_face);
  }
  return colors;
}

std::vector<Rgba8> face_colors(const View& view, const FaceTable& table, const Lambert& lit) {
  const std::vector<glm::dvec3> linear = face_linear_colors(view, table, lit);
  std::vector<Rgba8> colors(linear.size());
  for (size_t f = 0; f < colors.size(); ++f) colors[f] = encode_srgb(linear[f]);
  return colors;
}

}  // namespace

std::vector<glm::dvec3> face_linear_colors(const FaceTable& table,
                                           const std::vector<Material>& materials,
                                           const DirectionalLight& light, const View& view) {
  return face_linear_colors(view, table, Lambert(materials, light, table));
}

// What kLambert needs beyond the face ids: each face's flat colour and, for spheres (whose normal
// varies over the face), the sphere each face id belongs to.
struct RowShader::Impl {
  ShadeMode mode;
  View view;
  FaceTable table;
  std::optional<Lambert> lit;
  std::vector<Rgba8> face_color;
  std::vector<int32_t> sphere_of;  // index into `spheres`, -1 for polygons
  std::vector<SphereFace> spheres;
  Rgba8 background;
};

RowShader::RowShader(const Scene& scene, const View& view, ShadeMode mode)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.mode = mode;
  m.view = view;
  if (mode == ShadeMode::kDepth) {
    throw Error("shade: depth colouring needs the whole frame's depth range, not one row");
  }
  if (mode != ShadeMode::kLambert) return;
  m.table = face_table(scene, flatten(scene));
  const size_t faces = m.table.normal.size();
  m.lit.emplace(scene.materials, scene.light, m.table);
  m.face_color = face_colors(view, m.table, *m.lit);
  m.sphere_of.assign(faces, -1);
  const std::vector<int32_t> first = scene.first_face_ids();
  auto add_sphere = [&](size_t face, const glm::dmat4& t, const Sphere& s) {
    m.sphere_of[face] = static_cast<int32_t>(m.spheres.size());
    m.spheres.push_back(
        {glm::inverse(t), glm::inverse(glm::transpose(glm::dmat3(t))), glm::dvec3(s.center)});
  };
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    const glm::dmat4 t(obj.transform);
    if (obj.kind == Object::Kind::kSphere) add_sphere(static_cast<size_t>(first[o]), t, obj.sphere);
    if (obj.kind != Object::Kind::kCsg) continue;
    for (const CsgLeaf& leaf : obj.csg.leaves(scene.meshes)) {
      const CsgNode& n = obj.csg.nodes[leaf.node];
      if (n.op == CsgNode::Op::kSphere) {
        add_sphere(static_cast<size_t>(first[o]) + leaf.first_face, t * leaf.to_object, n.sphere);
      }
    }
  }
  m.background = encode_srgb(glm::dvec3(scene.background));
}

RowShader::~RowShader() = default;

void RowShader::shade(const FrameRow& row, std::span<Rgba8> color) const {
  const Impl& m = *impl_;
  const size_t width = color.size();
  if (row.face.size() != width || row.depth.size() != width) {
    throw Error("shade: row " + std::to_string(row.y) + " has " + std::to_string(row.face.size()) +
                " ids and " + std::to_string(row.depth.size()) + " depths for " +
                std::to_string(width) + " colours");
  }
  if (m.mode == ShadeMode::kFaceIds) {
    for (size_t x = 0; x < width; ++x) {
      color[x] = row.face[x] < 0 ? Rgba8{0, 0, 0} : id_color(row.face[x]);
    }
    return;
  }
  const size_t faces = m.face_color.size();
  for (size_t x = 0; x < width; ++x) {
    const int32_t id = row.face[x];
    if (id < 0) {
      color[x] = m.background;
      continue;
    }
    const size_t f = static_cast<size_t>(id);
    if (f >= faces) {
      throw Error("shade: face id " + std::to_string(id) + " at pixel (" + std::to_string(x) +
                  ", " + std::to_string(row.y) + ") is not in the scene (" + std::to_string(faces) +
                  " faces)");
    }
    const float depth = row.depth[x];
    if (m.sphere_of[f] < 0 || !std::isfinite(depth)) {
      color[x] = m.face_color[f];
      continue;
    }
    const SphereFace& s = m.spheres[static_cast<size_t>(m.sphere_of[f])];
    const PixelRay ray = pixel_ray(m.view, static_cast<double>(x) + 0.5, row.y + 0.5);
    const glm::dvec3 hit = ray.origin + ray.direction * static_cast<double>(depth);
    const glm::dvec3 local = glm::dvec3(s.to_object * glm::dvec4(hit, 1.0));
    const glm::dvec3 n = s.normal_to_world * (local - s.center);
    const double len = glm::length(n);
    color[x] = (*m.lit)(f, len > 0 ? n / len : glm::dvec3(0.0), ray.direction);
  }
}

namespace {

uint8_t encode_srgb_exactly(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return to_byte(linear <= 0.0031308 ? 12.92 * linear
                                     : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055);
}

// The exact encoding rises with its input, so it is known by where it steps: threshold[k - 1] is
// the least linear value that encodes to k (1..255), found once by bisection. A table of the code
// at the start of each of 4096 equal buckets of [0, 1] leaves at most a step or two to check, so
// a pixel's encoding costs a look-up instead of a pow (anti-aliasing encodes every pixel's own
// mixed colour).
struct SrgbTable {
  std::array<double, 255> threshold{};
  std::array<uint8_t, 4097> bucket{};
  SrgbTable() {
    for (int k = 1; k <= 255; ++k) {
      double lo = 0.0, hi = 1.0;  // encode(lo) < k <= encode(hi)
      while (true) {
        const double mid = lo + (hi - lo) / 2;
        if (mid <= lo || mid >= hi) break;
        (encode_srgb_exactly(mid) >= k ? hi : lo) = mid;
      }
      threshold[size_t(k - 1)] = hi;
    }
    for (size_t i = 0; i < bucket.size(); ++i) bucket[i] = encode_srgb_exactly(double(i) / 4096);
  }
};
}  // namespace

uint8_t encode_srgb(double linear) {
  if (!(linear > 0.0)) return 0;  // NaN too
  if (linear >= 1.0) return 255;
  static const SrgbTable t;
  unsigned k = t.bucket[size_t(linear * 4096)];
  while (k < 255 && t.threshold[k] <= linear) ++k;
  return uint8_t(k);
}

Rgba8 encode_srgb(const glm::dvec3& c) {
  return {encode_srgb(c.r), encode_srgb(c.g), encode_srgb(c.b)};
}

FlatColors flat_colors(const Scene& scene, const View& view) {
  const FaceTable table = face_table(scene, flatten(scene));
  return {face_colors(view, table, Lambert(scene.materials, scene.light, table)),
          encode_srgb(glm::dvec3(scene.background))};
}

void shade(Frame& frame, const Scene& scene, const View& view, ShadeMode mode) {
  const size_t pixels = static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height);
  if (frame.face.size() != pixels || frame.depth.size() != pixels) {
    throw Error("shade: the frame's ids or depth do not match its " + std::to_string(frame.width) +
                "x" + std::to_string(frame.height) + " size");
  }
  frame.color.assign(pixels, Rgba8{});
  if (pixels == 0) return;
  if (mode == ShadeMode::kLambert && (view.width != frame.width || view.height != frame.height)) {
    throw Error("shade: the view is " + std::to_string(view.width) + "x" +
                std::to_string(view.height) + " but the frame is " + std::to_string(frame.width) +
                "x" + std::to_string(frame.height));
  }
  if (mode == ShadeMode::kDepth) {
    shade_depth(frame);
    return;
  }
  // Row by row, as a streamed render is shaded, so both give the same colours.
  const RowShader shader(scene, view, mode);
  const size_t width = static_cast<size_t>(frame.width);
  for (int y = 0; y < frame.height; ++y) {
    const size_t start = static_cast<size_t>(y) * width;
    shader.shade({y, std::span(frame.face).subspan(start, width),
                  std::span(frame.depth).subspan(start, width)},
                 std::span(frame.color).subspan(start, width));
  }
}

}  // namespace vsd
