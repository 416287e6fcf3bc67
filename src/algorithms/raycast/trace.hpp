// Recursive ray tracing for the ray caster (--max-depth, --samples): colour from shadow rays,
// mirror reflection and refraction, and supersampling of each pixel.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "algorithms/raycast/ray_scene.hpp"
#include "core/huge_pages.hpp"
#include "core/threads.hpp"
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

// The rays a traced frame cast (camera, secondary and shadow rays), and of those the ones that went
// down the tree together with others, as packets.
struct TraceCounts {
  uint64_t rays = 0, packed = 0;
};

class Tracer {
 public:
  // Takes the materials and lights of `scene` (the scene the RayScene given to render() was built
  // from).
  void build(const Scene& scene);
  // Fills frame.color (frame already has the view's size) with options.samples^2 rays per pixel
  // traced to options.max_depth bounces, sRGB-encoded; returns the rays it cast.
  // `cull` applies to the camera's rays. With `packets`, rays go 16 at a time: each sample of a
  // 4 x 4 block of pixels, and every ray those spawn together (shadow rays to each light, the
  // refracted and the reflected rays, level by level), with the same colours and ray counts, bit
  // for bit, as one ray at a time.
  TraceCounts render(const RayScene& rays, const View& view, const RenderOptions& options,
                     Cull cull, bool packets, Frame& frame) const;

 private:
  struct Context;
  struct Surface;
  // The colour seen along `ray` (prepared with its culling and tnear) up to tmax.
  glm::dvec3 radiance(const Context& c, const Ray& ray, float tmax, int depth) const;
  // The colour at `hit`, which `ray` found (prim kTriangle: none, the background).
  glm::dvec3 shade(const Context& c, const Ray& ray, const Hit& hit, int depth) const;
  // The Lambert colour at surface point s, lit from the side `n` (s's normal or its negation)
  // faces.
  glm::dvec3 local(const Context& c, const glm::dvec3& base, const SurfacePoint& s,
                   const glm::dvec3& n) const;
  // The share of the light that reaches `origin` along `to` (t up to tmax) past the surfaces in
  // between: 1 unblocked, 0 behind an opaque surface, the product of the transmissions of the
  // transmissive ones.
  double visible(const Context& c, const glm::vec3& origin, const glm::vec3& to, float tmax) const;

  // The same, 16 rays at a time. The packet's rays have been cast (packet.hit); color[l] is what
  // shade() gives for lane l at `depth`.
  void shade(const Context& c, const Packet& packet, int depth, glm::dvec3* color) const;
  // Casts the packet's rays (hits at their tmax) and shades them at `depth` into color.
  void radiance(const Context& c, Packet& packet, int depth, glm::dvec3* color) const;
  // local() for the lanes with lit[l], whose surface points, facing normals and surfaces are
  // s, nf and m, into color.
  void local(const Context& c, const Surface* const* m, const SurfacePoint* s, const glm::dvec3* nf,
             const bool* lit, int size, glm::dvec3* color) const;
  // visible() for the packet's rays (hits at their tmax) into share, which must start at 1.
  void visible(const Context& c, Packet& shadow, double* share) const;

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
  mutable ArenaCache arena_;  // render() is const
  glm::dvec3 background_{0.0};
  bool any_transmissive_ = false;  // else shadow rays need only an any-hit test
};

}  // namespace vsd::raycast
