// Recursive ray tracing for the ray caster (--max-depth, --samples): colour from shadow rays,
// mirror reflection and refraction, and supersampling of each pixel.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "algorithms/raycast/ray_scene.hpp"
#include "core/huge_pages.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/frame.hpp"
#include "vsd/scene.hpp"

namespace vsd::raycast {

// Schlick's approximation of the Fresnel reflectance at an interface from index n1 into n2, with
// cos_i the cosine of the angle of incidence (in n1). Uses the transmitted angle when n1 > n2, and
// is 1 beyond the critical angle (total internal reflection) and 0 for matched indices (there is
// no interface to reflect from).
double schlick_fresnel(double cos_i, double n1, double n2);

// Snell's law: the refracted unit direction of unit `dir` through a surface with unit normal `n`
// facing against `dir`, from index n1 into n2; nullopt on total internal reflection.
std::optional<glm::dvec3> refract(const glm::dvec3& dir, const glm::dvec3& n, double n1, double n2);

class Tracer {
 public:
  // Takes the materials and lights of `scene` (the scene the RayScene given to render() was built
  // from).
  void build(const Scene& scene);
  // Fills frame.color (frame already has the view's size) with options.samples^2 rays per pixel
  // traced to options.max_depth bounces, sRGB-encoded. Returns the number of rays cast (primary,
  // secondary and shadow rays).
  // `cull` applies to the camera's rays. With `packets` and one sample per pixel, the camera's
  // rays go in 4 x 4 packets, and so do the directional light's shadow rays from their hits (the
  // same colours and ray counts as one at a time).
  uint64_t render(const RayScene& rays, const View& view, const RenderOptions& options, Cull cull,
                  bool packets, Frame& frame) const;

 private:
  struct Context;
  // The colour seen along `ray` (prepared with its culling and tnear) up to tmax.
  glm::dvec3 radiance(const Context& c, const Ray& ray, float tmax, int depth) const;
  // The colour at `hit`, which `ray` found (prim kTriangle: none, the background). `sun` >= 0 is
  // the directional light's visibility from the hit, already found (in a packet); < 0 casts its
  // shadow ray here.
  glm::dvec3 shade(const Context& c, const Ray& ray, const Hit& hit, int depth, double sun) const;
  // The Lambert colour at surface point s, lit from the side `n` (s's normal or its negation)
  // faces; `sun` as for shade().
  glm::dvec3 local(const Context& c, const glm::dvec3& base, const SurfacePoint& s,
                   const glm::dvec3& n, double sun) const;
  // Where the directional light's shadow ray from `hit` starts and goes, and whether local()
  // casts it at all (shade() at depth 0 calls local() there, and the light faces the surface).
  bool sun_ray(const Context& c, const Ray& ray, const Hit& hit, Ray& shadow) const;
  // The camera's rays of the 4 x 4 pixels at (x, y) (w x h of them inside the picture), one
  // sample each, into frame.color; false when they cannot go as one packet.
  bool trace_block(const Context& c, const PixelRays& pixel, int x, int y, int w, int h,
                   float tnear, float tmax, Cull cull, Frame& frame) const;

  // A material as the tracer uses it, weights clamped to a valid split.
  struct Surface {
    glm::dvec3 base;
    double kr, kt, ior;
    double diffuse() const { return 1.0 - kr - kt; }
    // Whether a hit at `depth` takes the Lambert colour alone: at the depth limit the mirror and
    // refracted shares fall back to it (so max_depth 0 gives the flat shading with shadows).
    bool local_only(int depth, int max_depth) const { return depth >= max_depth || diffuse() == 1; }
  };
  // Per face id, its surface: an index per face (4 bytes where a Surface takes 48, and the table
  // is made for every scene the ray caster builds, traced or not) into one Surface per material.
  struct FaceSurfaces {
    const Surface& operator[](size_t face) const { return surfaces[index[face]]; }
    // The distinct surfaces.
    auto begin() const { return surfaces.begin(); }
    auto end() const { return surfaces.end(); }
    std::vector<Surface> surfaces;
    HugeVector<uint32_t> index;
  };
  FaceSurfaces face_surface_;
  DirectionalLight light_;
  std::vector<PointLight> point_lights_;
  glm::dvec3 background_{0.0};
  bool any_transmissive_ = false;  // else shadow rays need only an any-hit test
};

}  // namespace vsd::raycast
