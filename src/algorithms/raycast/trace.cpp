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

// A point light's shadow ray runs to t = 1 at the light (its direction is not normalised): it
// stops just short.
constexpr float kToLight = 1.0f - 1e-5f;
// Below this many bounces the secondary rays go in packets; deeper (the library takes any
// max_depth) one at a time, since each level keeps its packets on the stack.
constexpr int kMaxPacketDepth = 16;

// The surface's normal on the side a ray along `dir` arrives from.
glm::dvec3 facing(const glm::dvec3& normal, const glm::dvec3& dir) {
  return glm::dot(normal, dir) < 0 ? normal : -normal;
}

// A ray leaving surface point s along w (culling applies to the camera's rays only: a mirror or a
// lens sees every face).
Ray spawn(const SurfacePoint& s, const glm::dvec3& w) {
  return make_ray(offset_origin(s, w), glm::vec3(w), kLeaving, Cull::kNone);
}

// The mirror direction of unit `d` about the facing normal nf.
glm::dvec3 reflect(const glm::dvec3& d, const glm::dvec3& nf) {
  return d - 2.0 * glm::dot(d, nf) * nf;
}

// Where a ray along unit `d` goes on through a surface of index `ior` with facing normal nf
// (`entering` from the outside), and the Fresnel weight of its reflection; no direction under
// total internal reflection.
struct Refraction {
  std::optional<glm::dvec3> dir;
  double fresnel;
};
Refraction refraction(double ior, const glm::dvec3& d, const glm::dvec3& nf, bool entering) {
  const double n1 = entering ? 1.0 : ior, n2 = entering ? ior : 1.0;
  const double fresnel = schlick_fresnel(-glm::dot(nf, d), n1, n2);
  std::optional<glm::dvec3> t = refract(d, nf, n1, n2);
  if (!(fresnel < 1)) t.reset();
  return {t, fresnel};
}

// The camera's ray through sample (i, j) of the n x n grid in pixel (x, y) (PixelRays puts pixel
// centres at integer coordinates).
Ray sample_ray(const PixelRays& pixel, int x, int y, int i, int j, int n, float tnear, Cull cull) {
  const double sx = x - 0.5 + (i + 0.5) / n, sy = y - 0.5 + (j + 0.5) / n;
  return make_ray(glm::vec3(pixel.origin(sx, sy)), glm::vec3(pixel.direction(sx, sy)), tnear, cull);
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
  uint64_t& count;   // rays cast
  uint64_t& packed;  // of those, the rays that went down the tree together with others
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

double Tracer::visible(const Context& c, const glm::vec3& origin, const glm::vec3& to,
                       float tmax) const {
  double share = 1;
  float from = kLeaving;
  for (int crossings = 0; crossings < kMaxShadowCrossings; ++crossings) {
    ++c.count;
    Hit hit;
    hit.t = tmax;
    RayCounts counts;
    const Ray ray = make_ray(origin, to, from, Cull::kNone);
    if (!any_transmissive_) return c.rays.intersect<true>(ray, hit, counts) ? 0.0 : 1.0;
    if (!c.rays.intersect<false>(ray, hit, counts)) return share;
    share *= face_surface_[size_t(c.rays.face_of(hit))].kt;
    if (share == 0) return 0.0;
    // Past this surface: the next hit is strictly farther along the same ray.
    from = std::nextafter(hit.t, kFar);
  }
  return 0.0;
}

glm::dvec3 Tracer::local(const Context& c, const glm::dvec3& base, const SurfacePoint& s,
                         const glm::dvec3& n) const {
  const double ambient = std::clamp(double(light_.ambient), 0.0, 1.0);
  // Shadow rays leave from off the surface (by its error bound, offset_origin), so they cannot
  // shadow it themselves: the origin is the same for every light, on n's side.
  const glm::vec3 origin = offset_origin(s, n);
  glm::dvec3 light = glm::dvec3(light_.color) * ambient;
  const double len = glm::length(glm::dvec3(light_.direction));
  if (len > 0) {
    const glm::dvec3 to_light = -glm::dvec3(light_.direction) / len;
    const double cos = glm::dot(n, to_light);
    if (cos > 0) {
      light += glm::dvec3(light_.color) * (1 - ambient) * cos *
               visible(c, origin, glm::vec3(to_light), kFar);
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
               visible(c, origin, glm::vec3(d), kToLight);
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
  return shade(c, ray, hit, depth);
}

glm::dvec3 Tracer::shade(const Context& c, const Ray& ray, const Hit& hit, int depth) const {
  if (hit.prim == kTriangle) return background_;
  const SurfacePoint s = c.rays.surface_point(ray, hit);
  const glm::dvec3 d = glm::normalize(glm::dvec3(ray.dir));
  const bool entering = glm::dot(s.normal, d) < 0;
  const glm::dvec3 nf = facing(s.normal, d);
  const Surface& m = face_surface_[size_t(c.rays.face_of(hit))];
  const double kr = m.kr, kt = m.kt, kd = m.diffuse();
  if (m.local_only(depth, c.max_depth)) return local(c, m.base, s, nf);
  glm::dvec3 color(0.0);
  if (kd > 0) color += kd * local(c, m.base, s, nf);
  double reflect_weight = kr;
  if (kt > 0) {
    const Refraction r = refraction(m.ior, d, nf, entering);
    if (r.dir) {
      color += kt * (1 - r.fresnel) * radiance(c, spawn(s, *r.dir), kFar, depth + 1);
      reflect_weight += kt * r.fresnel;
    } else {
      reflect_weight += kt;  // total internal reflection
    }
  }
  if (reflect_weight > 0)
    color += reflect_weight * radiance(c, spawn(s, reflect(d, nf)), kFar, depth + 1);
  return color;
}

void Tracer::visible(const Context& c, Packet& shadow, double* share) const {
  if (!c.rays.coherent(shadow)) {
    if (any_transmissive_) {  // through each transmissive surface, ray by ray
      for (int k = 0; k < shadow.size; ++k)
        share[k] = visible(c, shadow.ray[k].org, shadow.ray[k].dir, shadow.hit[k].t);
      return;
    }
    c.count += uint64_t(shadow.size);
    Packet cast = shadow;  // intersect_many may mark rays it is done with
    c.rays.intersect_many(std::span(cast.ray, size_t(cast.size)),
                          std::span(cast.hit, size_t(cast.size)), true);
    for (int k = 0; k < cast.size; ++k) share[k] = cast.hit[k].prim != kTriangle ? 0.0 : 1.0;
    return;
  }
  // Lane k of the packet cast is lane of[k] of `shadow`.
  int of[kPacket];
  for (int k = 0; k < shadow.size; ++k) of[k] = k;
  Packet cast = shadow;
  for (int crossings = 0; crossings < kMaxShadowCrossings && cast.size > 0; ++crossings) {
    c.count += uint64_t(cast.size);
    if (!any_transmissive_) {
      if (c.rays.occluded(cast)) {
        c.packed += uint64_t(cast.size);
      } else {
        for (int k = 0; k < cast.size; ++k) {
          RayCounts counts;
          c.rays.intersect<true>(cast.ray[k], cast.hit[k], counts);
        }
      }
      for (int k = 0; k < cast.size; ++k) share[of[k]] = cast.hit[k].prim != kTriangle ? 0.0 : 1.0;
      return;
    }
    if (c.rays.intersect(cast, bvh::Entry{})) c.packed += uint64_t(cast.size);
    // The lanes still behind a transmissive surface go on past it.
    int next = 0;
    for (int k = 0; k < cast.size; ++k) {
      if (cast.hit[k].prim == kTriangle) continue;
      double& lane = share[of[k]];
      lane *= face_surface_[size_t(c.rays.face_of(cast.hit[k]))].kt;
      if (lane == 0) continue;
      const Ray& r = shadow.ray[of[k]];
      cast.ray[next] = make_ray(r.org, r.dir, std::nextafter(cast.hit[k].t, kFar), Cull::kNone);
      cast.hit[next] = Hit{};
      cast.hit[next].t = shadow.hit[of[k]].t;
      cast.counts[next] = RayCounts{};
      of[next++] = of[k];
    }
    cast.size = next;
  }
  for (int k = 0; k < cast.size; ++k) share[of[k]] = 0.0;  // too many crossings
}

void Tracer::local(const Context& c, const Surface* const* m, const SurfacePoint* s,
                   const glm::dvec3* nf, const bool* lit, int size, glm::dvec3* color) const {
  const double ambient = std::clamp(double(light_.ambient), 0.0, 1.0);
  glm::vec3 origin[kPacket];
  glm::dvec3 light[kPacket];
  for (int l = 0; l < size; ++l) {
    if (!lit[l]) continue;
    origin[l] = offset_origin(s[l], nf[l]);
    light[l] = glm::dvec3(light_.color) * ambient;
  }
  // One light's shadow rays from every lane it lights (cos > 0), together; `term` its share in
  // lane l's light, given the visibility.
  Packet shadow;
  int lane_of[kPacket];
  double cos[kPacket], share[kPacket];
  const auto add_light = [&](auto&& ray_to, float tmax, auto&& term) {
    shadow.size = 0;
    for (int l = 0; l < size; ++l) {
      if (!lit[l] || !ray_to(l, cos[l])) continue;
      lane_of[shadow.size] = l;
      share[shadow.size] = 1;
      shadow.hit[shadow.size] = Hit{};
      shadow.hit[shadow.size].t = tmax;
      shadow.counts[shadow.size] = RayCounts{};
      ++shadow.size;
    }
    if (shadow.size == 0) return;
    visible(c, shadow, share);
    for (int k = 0; k < shadow.size; ++k) light[lane_of[k]] += term(lane_of[k], share[k]);
  };
  const double len = glm::length(glm::dvec3(light_.direction));
  if (len > 0) {
    const glm::dvec3 to_light = -glm::dvec3(light_.direction) / len;
    add_light(
        [&](int l, double& cos_l) {
          cos_l = glm::dot(nf[l], to_light);
          if (!(cos_l > 0)) return false;
          shadow.ray[shadow.size] = make_ray(origin[l], glm::vec3(to_light), kLeaving, Cull::kNone);
          return true;
        },
        kFar,
        [&](int l, double v) { return glm::dvec3(light_.color) * (1 - ambient) * cos[l] * v; });
  }
  for (const PointLight& pl : point_lights_) {
    const glm::dvec3 at = c.rays.space().to_ray(glm::dvec3(pl.position));
    double dist[kPacket];
    add_light(
        [&](int l, double& cos_l) {
          const glm::dvec3 d = at - glm::dvec3(origin[l]);
          dist[l] = glm::length(d) / c.rays.space().scale;
          if (!(dist[l] > 0)) return false;
          cos_l = glm::dot(nf[l], glm::normalize(d));
          if (!(cos_l > 0)) return false;
          shadow.ray[shadow.size] = make_ray(origin[l], glm::vec3(d), kLeaving, Cull::kNone);
          return true;
        },
        kToLight,
        [&](int l, double v) {
          return glm::dvec3(pl.color) * double(pl.intensity) * cos[l] / (dist[l] * dist[l]) * v;
        });
  }
  for (int l = 0; l < size; ++l) {
    if (lit[l]) color[l] = m[l]->base * light[l];
  }
}

void Tracer::radiance(const Context& c, Packet& packet, int depth, glm::dvec3* color) const {
  c.count += uint64_t(packet.size);
  // Past kMaxPacketDepth each ray alone, since the packets' state is on the stack.
  if (depth > kMaxPacketDepth) {
    for (int l = 0; l < packet.size; ++l) {
      RayCounts counts;
      c.rays.intersect<false>(packet.ray[l], packet.hit[l], counts);
      color[l] = shade(c, packet.ray[l], packet.hit[l], depth);
    }
    return;
  }
  // Rays that spread out (off a curved surface) go faster on their own paths, interleaved; the
  // camera's rays, at depth 0, are a block of pixels: always together.
  if (depth > 0 && !c.rays.coherent(packet)) {
    c.rays.intersect_many(std::span(packet.ray, size_t(packet.size)),
                          std::span(packet.hit, size_t(packet.size)), false);
    shade(c, packet, depth, color);
    return;
  }
  if (c.rays.intersect(packet, bvh::Entry{})) c.packed += uint64_t(packet.size);
  shade(c, packet, depth, color);
}

void Tracer::shade(const Context& c, const Packet& packet, int depth, glm::dvec3* color) const {
  const int size = packet.size;
  SurfacePoint s[kPacket];
  glm::dvec3 d[kPacket], nf[kPacket], local_color[kPacket];
  const Surface* m[kPacket];
  bool lit[kPacket], entering[kPacket];
  for (int l = 0; l < size; ++l) {
    lit[l] = false;
    m[l] = nullptr;
    const Hit& hit = packet.hit[l];
    if (hit.prim == kTriangle) {
      color[l] = background_;
      continue;
    }
    s[l] = c.rays.surface_point(packet.ray[l], hit);
    d[l] = glm::normalize(glm::dvec3(packet.ray[l].dir));
    entering[l] = glm::dot(s[l].normal, d[l]) < 0;
    nf[l] = facing(s[l].normal, d[l]);
    m[l] = &face_surface_[size_t(c.rays.face_of(hit))];
    lit[l] = m[l]->local_only(depth, c.max_depth) || m[l]->diffuse() > 0;
  }
  local(c, m, s, nf, lit, size, local_color);
  // What goes on: the lanes past the depth limit take the Lambert colour alone.
  double reflect_weight[kPacket], fresnel[kPacket];
  Packet next;
  int lane_of[kPacket];
  glm::dvec3 traced[kPacket];
  const auto add = [&](int l, const glm::dvec3& w) {
    lane_of[next.size] = l;
    next.ray[next.size] = spawn(s[l], w);
    next.hit[next.size] = Hit{};
    next.hit[next.size].t = kFar;
    next.counts[next.size] = RayCounts{};
    ++next.size;
  };
  for (int l = 0; l < size; ++l) {
    if (m[l] == nullptr) continue;
    if (m[l]->local_only(depth, c.max_depth)) {
      color[l] = local_color[l];
      m[l] = nullptr;  // done
      continue;
    }
    color[l] = glm::dvec3(0.0);
    if (m[l]->diffuse() > 0) color[l] += m[l]->diffuse() * local_color[l];
    reflect_weight[l] = m[l]->kr;
    fresnel[l] = -1;
    if (m[l]->kt > 0) {
      const Refraction r = refraction(m[l]->ior, d[l], nf[l], entering[l]);
      if (r.dir) {
        fresnel[l] = r.fresnel;
        add(l, *r.dir);
      } else {
        reflect_weight[l] += m[l]->kt;  // total internal reflection
      }
    }
  }
  if (next.size > 0) {
    radiance(c, next, depth + 1, traced);
    for (int k = 0; k < next.size; ++k) {
      const int l = lane_of[k];
      color[l] += m[l]->kt * (1 - fresnel[l]) * traced[k];
      reflect_weight[l] += m[l]->kt * fresnel[l];
    }
  }
  next.size = 0;
  for (int l = 0; l < size; ++l) {
    if (m[l] != nullptr && reflect_weight[l] > 0) add(l, reflect(d[l], nf[l]));
  }
  if (next.size > 0) {
    radiance(c, next, depth + 1, traced);
    for (int k = 0; k < next.size; ++k) color[lane_of[k]] += reflect_weight[lane_of[k]] * traced[k];
  }
}

TraceCounts Tracer::render(const RayScene& rays, const View& view, const RenderOptions& options,
                           Cull cull, bool packets, Frame& frame) const {
  const int w = view.width, h = view.height;
  const int n = std::max(1, options.samples);
  const PixelRays pixel(view, rays.space());
  const auto tnear = float(view.camera.near * rays.space().scale);
  const float tmax = std::nextafter(float(view.camera.far * rays.space().scale), kFar);
  frame.color.resize(size_t(w) * h);
  std::vector<uint64_t> row_rays(size_t(h), 0), row_packed(size_t(h), 0);
  ProgressReporter progress(options.progress, h);
  tbb::task_arena& arena = arena_(options.threads);
  if (packets) {  // strips of four rows, in 4 x 4 blocks, a packet for each sample
    arena.execute([&] {
      tbb::parallel_for(0, (h + 3) / 4, [&](int strip) {
        const int y = strip * 4, bh = std::min(4, h - y);
        const Context c{rays, row_rays[size_t(y)], row_packed[size_t(y)],
                        std::max(0, options.max_depth)};
        for (int x = 0; x < w; x += 4) {
          const int bw = std::min(4, w - x);
          glm::dvec3 sum[kPacket], color[kPacket];
          for (glm::dvec3& v : sum) v = glm::dvec3(0.0);
          for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
              Packet camera;
              for (int l = 0; l < kPacket; ++l) {
                if (!in_block(l, bw, bh)) continue;
                camera.ray[camera.size] =
                    sample_ray(pixel, x + l % 4, y + l / 4, i, j, n, tnear, cull);
                camera.hit[camera.size].t = tmax;
                ++camera.size;
              }
              radiance(c, camera, 0, color);
              for (int k = 0; k < camera.size; ++k) sum[k] += color[k];
            }
          }
          for (int k = 0; k < bw * bh; ++k) {
            frame.color[frame.pixel(x + k % bw, y + k / bw)] = encode_srgb(sum[k] / double(n * n));
          }
        }
        for (int k = 0; k < bh; ++k) progress.step();
      });
    });
  } else {
    arena.execute([&] {
      tbb::parallel_for(0, h, [&](int y) {
        const Context c{rays, row_rays[size_t(y)], row_packed[size_t(y)],
                        std::max(0, options.max_depth)};
        for (int x = 0; x < w; ++x) {
          glm::dvec3 sum(0.0);
          for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i)
              sum += radiance(c, sample_ray(pixel, x, y, i, j, n, tnear, cull), tmax, 0);
          }
          sum /= double(n * n);
          frame.color[frame.pixel(x, y)] = encode_srgb(sum);
        }
        progress.step();
      });
    });
  }
  TraceCounts total;
  for (size_t y = 0; y < row_rays.size(); ++y)
    total.rays += row_rays[y], total.packed += row_packed[y];
  return total;
}

}  // namespace vsd::raycast
