// Recursive ray tracing. This work is based on: T. Whitted, "An Improved Illumination Model for
// Shaded Display", Communications of the ACM 23(6), 1980 — at each hit a local colour lit by the
// lights a shadow ray reaches, plus the colour along the mirror-reflected ray and along the
// refracted ray (Snell's law), recursively to a depth limit; and on C. Schlick, "An Inexpensive
// BRDF Model for Physically-based Rendering", Computer Graphics Forum 13(3), 1994, for the Fresnel
// weight between reflection and refraction.
//
// A hit's colour is (1 - reflectivity - transmission) x Lambert + (reflectivity + transmission F)
// x reflected + transmission (1 - F) x refracted, F = 1 under total internal reflection. The
// Lambert term is the CLI's flat shading (base_color x (ambient + (1 - ambient) cos) under the
// directional light) with the light's share kept only where its shadow ray is unblocked, plus
// each point light's color x intensity / distance^2 x cos, shadowed the same way. Opaque surfaces
// block shadow rays; a transmissive one passes its transmission share of the light, the shadow ray
// going straight through (a filter, as Whitted's paper suggests; no caustics). Whether a ray enters
// or leaves a refracting object is decided by the side of the geometric normal it arrives from
// (outward for spheres and for counter-clockwise faces seen from outside).
//
// Rays leaving a surface (shadow, reflected, refracted) start off it by the error bound of the hit
// point, rounded away from it (offset_origin, ray_scene.hpp: Pharr, Jakob and Humphreys, PBR 4th
// ed.; Waechter and Binder, Ray Tracing Gems 2019), so no fixed epsilon ties them to a scale.
//
// Pixels are sampled on a regular N x N grid at offsets ((i + 0.5) / N) inside the pixel and
// averaged with equal weights (a box filter) in linear RGB. Each pixel is computed by one task from
// its own rays alone, so colours do not depend on the thread count.
#include "algorithms/raycast/trace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/progress.hpp"
#include "core/threads.hpp"
#include "vsd/error.hpp"
#include "vsd/shade.hpp"

namespace vsd::raycast {

namespace {

// The ray parameter of a secondary ray is world distance; this is its upper bound.
constexpr float kFar = std::numeric_limits<float>::infinity();
// Where rays leaving a surface start counting hits: t > 0, strictly (as pbrt's tests do). Where
// the offset of offset_origin() is 0 (a surface in an axis plane through 0, whose point has no
// rounding error), the surface itself is met at t = 0 exactly.
constexpr float kLeaving = std::numeric_limits<float>::denorm_min();
// Transmissive surfaces a shadow ray passes before the light counts as blocked.
constexpr int kMaxShadowCrossings = 16;

// The surface's normal on the side a ray along `dir` arrives from.
glm::dvec3 facing(const glm::dvec3& normal, const glm::dvec3& dir) {
  return glm::dot(normal, dir) < 0 ? normal : -normal;
}

}  // namespace

double schlick_fresnel(double cos_i, double n1, double n2) {
  if (n1 == n2) return 0.0;
  double c = std::clamp(cos_i, 0.0, 1.0);
  if (n1 > n2) {
    // Schlick's formula holds for the cosine on the side of the lower index.
    const double sin2_t = (n1 / n2) * (n1 / n2) * (1.0 - c * c);
    if (sin2_t >= 1.0) return 1.0;
    c = std::sqrt(1.0 - sin2_t);
  }
  const double r0 = ((n1 - n2) / (n1 + n2)) * ((n1 - n2) / (n1 + n2));
  return r0 + (1.0 - r0) * std::pow(1.0 - c, 5.0);
}

std::optional<glm::dvec3> refract(const glm::dvec3& dir, const glm::dvec3& n, double n1,
                                  double n2) {
  const double eta = n1 / n2;
  const double cos_i = -glm::dot(n, dir);
  const double k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
  if (k < 0) return std::nullopt;
  return glm::normalize(eta * dir + (eta * cos_i - std::sqrt(k)) * n);
}

struct Tracer::Context {
  const RayScene& rays;
  uint64_t& count;
  int max_depth;
};

void Tracer::build(const Scene& scene) {
  if (scene.materials.empty()) throw Error("the scene has no materials (not even the default)");
  std::vector<Surface>& surfaces = face_surface_.surfaces;
  surfaces.clear();
  for (const Material& m : scene.materials) {
    const double kr = std::clamp(double(m.reflectivity), 0.0, 1.0);
    surfaces.push_back({glm::dvec3(m.base_color), kr,
                        std::clamp(double(m.transmission), 0.0, 1.0 - kr),
                        std::max(1.0, double(m.ior))});
  }
  const auto surface = [&](uint32_t material) {
    return material < surfaces.size() ? material : uint32_t(0);
  };
  light_ = scene.light;
  point_lights_ = scene.point_lights;
  background_ = glm::dvec3(scene.background);
  HugeVector<uint32_t>& index = face_surface_.index;
  index.assign(scene.face_count(), 0);
  const std::vector<int32_t> first = scene.first_face_ids();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    const auto f0 = size_t(first[o]);
    if (obj.kind == Object::Kind::kCsg) {
      // A leaf's material, else the object's, else a mesh leaf's own.
      for (const CsgLeaf& leaf : obj.csg.leaves(scene.meshes)) {
        const CsgNode& n = obj.csg.nodes[leaf.node];
        for (size_t f = 0; f < leaf.faces; ++f) {
          const uint32_t own =
              n.op == CsgNode::Op::kMesh ? scene.meshes[n.mesh].face_material[f] : 0;
          index[f0 + leaf.first_face + f] =
              surface(n.material.value_or(obj.material.value_or(own)));
        }
      }
      continue;
    }
    if (obj.kind != Object::Kind::kMesh) {  // a sphere or a plane: one face
      index[f0] = surface(obj.material.value_or(0));
      continue;
    }
    const Mesh& mesh = scene.meshes[obj.mesh];
    for (size_t f = 0; f < mesh.face_count(); ++f) {
      index[f0 + f] = surface(obj.material.value_or(mesh.face_material[f]));
    }
  }
  any_transmissive_ = std::any_of(face_surface_.begin(), face_surface_.end(),
                                  [](const Surface& f) { return f.kt > 0; });
}

glm::dvec3 Tracer::local(const Context& c, const glm::dvec3& base, const SurfacePoint& s,
                         const glm::dvec3& n, double sun) const {
  const double ambient = std::clamp(double(light_.ambient), 0.0, 1.0);
  // Shadow rays leave from off the surface (by its error bound, offset_origin), so they cannot
  // shadow it themselves: the origin is the same for every light, on n's side.
  const glm::vec3 origin = offset_origin(s, n);
  // The share of the light that reaches the point: 1 unblocked, 0 behind an opaque surface, and
  // each transmissive surface in between passes its transmission (a filter: the shadow ray goes
  // straight on, no refraction, so no caustics). An opaque-only scene needs one any-hit ray.
  auto visible = [&](const glm::dvec3& to, float tmax) {
    double share = 1;
    float from = kLeaving;
    for (int crossings = 0; crossings < kMaxShadowCrossings; ++crossings) {
      ++c.count;
      Hit hit;
      hit.t = tmax;
      RayCounts counts;
      const Ray ray = make_ray(origin, glm::vec3(to), from, Cull::kNone);
      if (!any_transmissive_) return c.rays.intersect<true>(ray, hit, counts) ? 0.0 : 1.0;
      if (!c.rays.intersect<false>(ray, hit, counts)) return share;
      share *= face_surface_[size_t(c.rays.face_of(hit))].kt;
      if (share == 0) return 0.0;
      // Past this surface: the next hit is strictly farther along the same ray.
      from = std::nextafter(hit.t, kFar);
    }
    return 0.0;
  };
  glm::dvec3 light = glm::dvec3(light_.color) * ambient;
  const double len = glm::length(glm::dvec3(light_.direction));
  if (len > 0) {
    const glm::dvec3 to_light = -glm::dvec3(light_.direction) / len;
    const double cos = glm::dot(n, to_light);
    if (cos > 0) {
      light += glm::dvec3(light_.color) * (1 - ambient) * cos *
               (sun >= 0 ? sun : visible(to_light, kFar));
    }
  }
  for (const PointLight& l : point_lights_) {
    // Light positions are in the world; the tracer works in the ray space (RayScene::space), whose
    // distances are the world's times its scale.
    const glm::dvec3 d = c.rays.space().to_ray(glm::dvec3(l.position)) - glm::dvec3(origin);
    const double dist = glm::length(d) / c.rays.space().scale;
    if (!(dist > 0)) continue;
    const double cos = glm::dot(n, glm::normalize(d));
    // The shadow ray's t runs to the light (the direction is not normalised): stop just short.
    if (cos > 0) {
      light += glm::dvec3(l.color) * double(l.intensity) * cos / (dist * dist) *
               visible(d, 1.0f - 1e-5f);
    }
  }
  return base * light;
}

glm::dvec3 Tracer::radiance(const Context& c, const Ray& ray, float tmax, int depth) const {
  ++c.count;
  Hit hit;
  hit.t = tmax;
  RayCounts counts;
  c.rays.intersect<false>(ray, hit, counts);
  return shade(c, ray, hit, depth, -1);
}

glm::dvec3 Tracer::shade(const Context& c, const Ray& ray, const Hit& hit, int depth,
                         double sun) const {
  if (hit.prim == kTriangle) return background_;
  const SurfacePoint s = c.rays.surface_point(ray, hit);
  const glm::dvec3 d = glm::normalize(glm::dvec3(ray.dir));
  const bool entering = glm::dot(s.normal, d) < 0;
  const glm::dvec3 nf = facing(s.normal, d);
  const Surface& m = face_surface_[size_t(c.rays.face_of(hit))];
  const double kr = m.kr, kt = m.kt, kd = m.diffuse();
  if (m.local_only(depth, c.max_depth)) return local(c, m.base, s, nf, sun);
  glm::dvec3 color(0.0);
  if (kd > 0) color += kd * local(c, m.base, s, nf, sun);
  // Culling applies to the camera's rays only: a mirror or a lens sees every face.
  const auto spawn = [&](const glm::dvec3& w) {
    return make_ray(offset_origin(s, w), glm::vec3(w), kLeaving, Cull::kNone);
  };
  double reflect_weight = kr;
  if (kt > 0) {
    const double n1 = entering ? 1.0 : m.ior, n2 = entering ? m.ior : 1.0;
    const double fresnel = schlick_fresnel(-glm::dot(nf, d), n1, n2);
    const std::optional<glm::dvec3> t = refract(d, nf, n1, n2);
    if (t && fresnel < 1) {
      color += kt * (1 - fresnel) * radiance(c, spawn(*t), kFar, depth + 1);
      reflect_weight += kt * fresnel;
    } else {
      reflect_weight += kt;  // total internal reflection
    }
  }
  if (reflect_weight > 0) {
    const glm::dvec3 r = d - 2.0 * glm::dot(d, nf) * nf;
    color += reflect_weight * radiance(c, spawn(r), kFar, depth + 1);
  }
  return color;
}

bool Tracer::sun_ray(const Context& c, const Ray& ray, const Hit& hit, Ray& shadow) const {
  const double len = glm::length(glm::dvec3(light_.direction));
  if (hit.prim == kTriangle || any_transmissive_ || !(len > 0)) return false;
  // shade()'s way to local() at depth 0, and local()'s to the sun's shadow ray.
  const Surface& m = face_surface_[size_t(c.rays.face_of(hit))];
  if (!m.local_only(0, c.max_depth) && !(m.diffuse() > 0)) return false;
  const SurfacePoint s = c.rays.surface_point(ray, hit);
  const glm::dvec3 nf = facing(s.normal, glm::normalize(glm::dvec3(ray.dir)));
  const glm::dvec3 to_light = -glm::dvec3(light_.direction) / len;
  if (!(glm::dot(nf, to_light) > 0)) return false;
  shadow = make_ray(offset_origin(s, nf), glm::vec3(to_light), kLeaving, Cull::kNone);
  return true;
}

bool Tracer::trace_block(const Context& c, const PixelRays& pixel, int x, int y, int w, int h,
                         float tnear, float tmax, Cull cull, Frame& frame) const {
  PacketRays p;
  if (!pixel_packet(pixel, x, y, w, h, tnear, tmax, cull, p)) return false;
  c.rays.intersect(p, bvh::Entry{});
  c.count += uint64_t(w) * uint64_t(h);
  // The sun's shadow rays from the hits, together: they share a direction and start close.
  double sun[kPacket];
  Packet shadow;
  int lane_of[kPacket];
  for (int l = 0; l < kPacket; ++l) {
    sun[l] = -1;
    Ray r;
    if (l % 4 < w && l / 4 < h && sun_ray(c, p.ray(l), p.hit(l), r)) {
      lane_of[shadow.size] = l;
      shadow.ray[shadow.size] = r;
      shadow.hit[shadow.size].t = kFar;
      ++shadow.size;
    }
  }
  if (shadow.size > 0 && c.rays.occluded(shadow)) {
    c.count += uint64_t(shadow.size);
    for (int k = 0; k < shadow.size; ++k)
      sun[lane_of[k]] = shadow.hit[k].prim != kTriangle ? 0.0 : 1.0;
  }
  for (int l = 0; l < kPacket; ++l) {
    if (l % 4 >= w || l / 4 >= h) continue;
    frame.color[frame.pixel(x + l % 4, y + l / 4)] =
        encode_srgb(shade(c, p.ray(l), p.hit(l), 0, sun[l]));
  }
  return true;
}

uint64_t Tracer::render(const RayScene& rays, const View& view, const RenderOptions& options,
                        Cull cull, bool packets, Frame& frame) const {
  const int w = view.width, h = view.height;
  const int n = std::max(1, options.samples);
  const PixelRays pixel(view, rays.space());
  const auto tnear = float(view.camera.near * rays.space().scale);
  const float tmax = std::nextafter(float(view.camera.far * rays.space().scale), kFar);
  frame.color.resize(size_t(w) * h);
  std::vector<uint64_t> row_rays(size_t(h), 0);
  ProgressReporter progress(options.progress, h);
  tbb::task_arena arena(arena_threads(options.threads));
  if (packets && n == 1) {  // strips of four rows, in 4 x 4 blocks
    arena.execute([&] {
      tbb::parallel_for(0, (h + 3) / 4, [&](int strip) {
        const int y = strip * 4, bh = std::min(4, h - y);
        const Context c{rays, row_rays[size_t(y)], std::max(0, options.max_depth)};
        for (int x = 0; x < w; x += 4) {
          const int bw = std::min(4, w - x);
          if (trace_block(c, pixel, x, y, bw, bh, tnear, tmax, cull, frame)) continue;
          for (int yy = y; yy < y + bh; ++yy) {
            for (int xx = x; xx < x + bw; ++xx) {
              frame.color[frame.pixel(xx, yy)] =
                  encode_srgb(radiance(c, pixel.ray(xx, yy, tnear, cull), tmax, 0));
            }
          }
        }
        for (int k = 0; k < bh; ++k) progress.step();
      });
    });
  } else {
    arena.execute([&] {
      tbb::parallel_for(0, h, [&](int y) {
        const Context c{rays, row_rays[size_t(y)], std::max(0, options.max_depth)};
        for (int x = 0; x < w; ++x) {
          glm::dvec3 sum(0.0);
          for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
              // PixelRays puts pixel centres at integer coordinates.
              const double sx = x - 0.5 + (i + 0.5) / n, sy = y - 0.5 + (j + 0.5) / n;
              const Ray ray = make_ray(glm::vec3(pixel.origin(sx, sy)),
                                       glm::vec3(pixel.direction(sx, sy)), tnear, cull);
              sum += radiance(c, ray, tmax, 0);
            }
          }
          sum /= double(n * n);
          frame.color[frame.pixel(x, y)] = encode_srgb(sum);
        }
        progress.step();
      });
    });
  }
  uint64_t total = 0;
  for (uint64_t r : row_rays) total += r;
  return total;
}

}  // namespace vsd::raycast
