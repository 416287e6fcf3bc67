// Ray casting: one ray through every pixel centre, the nearest hit between the near and far planes.
// This work is based on: A. Appel, "Some Techniques for Shading Machine Renderings of Solids",
// AFIPS 1968 (visibility by casting a ray per pixel), with the watertight ray/triangle test of
// Woop, Benthin and Wald (JCGT 2013) and its extension to planar polygons (see intersect.hpp) and a
// binned SAH BVH (Wald 2007, see bvh/bvh.hpp).
//
// The ray's direction has view-axis component 1 (core/ray_generator), so its parameter t is
// view-axis depth and the near and far planes are t = near and t = far. Rays are cast in 32 x 32
// tiles in parallel; each pixel is written by one ray alone, so the frame does not depend on the
// thread count. It is the reference the other algorithms are checked against. With samples > 1 or
// max_depth > 0 it also resolves colour by recursive ray tracing (trace.hpp).
#include "algorithms/raycast/raycast.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <tbb/task_arena.h>

#include "algorithms/raycast/primary.hpp"
#include "algorithms/raycast/trace.hpp"
#include "core/threads.hpp"
#include "explain/legend.hpp"
#include "explain/pictures.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

using raycast::Cull;
using raycast::Hit;
using raycast::RayCounts;

// bvh.png: the boxes of the top levels in a colour per level, over dim faces and a dark background.
constexpr int kExplainLevels = 6;
constexpr Rgba8 kLevel[kExplainLevels] = {{255, 255, 255, 255}, {255, 220, 60, 255},
                                          {255, 120, 40, 255},  {230, 50, 90, 255},
                                          {150, 80, 230, 255},  {60, 170, 255, 255}};
constexpr Rgba8 kBvhBackground{12, 14, 20, 255};

// A cache line each: neighbouring tiles run on different threads.
struct alignas(64) TileCounts {
  uint64_t hits = 0, nodes = 0, tests = 0;
};

// Writes the primary rays' hits into the frame: face id and view-axis depth per pixel, and with
// `count` the nodes visited. Plain pointers, so the writes do not reload them through a frame;
// a packet is written a row at a time, without the lane-in-block test of every lane (2.5% of a
// big scene's frame).
struct PixelWriter {
  const raycast::RayScene& scene;
  int32_t* face;
  float* depth;
  uint32_t* visited;
  TileCounts* tile_counts;
  size_t width;
  double to_depth;  // exact: the ray space's scale is a power of two
  bool count;

  void write(TileCounts& tc, size_t p, const Hit& hit, const RayCounts& counts) const {
    if (hit.prim != raycast::kTriangle) {
      face[p] = scene.face_of(hit);
      depth[p] = float(double(hit.t) * to_depth);
      ++tc.hits;
    } else {
      face[p] = -1;
      depth[p] = std::numeric_limits<float>::infinity();
    }
    if (count) {
      visited[p] = counts.nodes;
      tc.nodes += counts.nodes;
      tc.tests += counts.tests;
    }
  }
  void operator()(int tile, int x, int y, const Hit& hit, const RayCounts& counts) const {
    write(tile_counts[tile], size_t(y) * width + size_t(x), hit, counts);
  }
  // A packet's pixels a row at a time, its lanes read in place, with selects rather than
  // branches (a packet on a silhouette mixes hits and misses).
  void packet(int tile, int x, int y, int w, int h, const raycast::PacketRays& p) const {
    TileCounts& tc = tile_counts[tile];
    const raycast::Prim* prims = scene.prims();
    const bool csg = scene.csg().size() > 0;
    uint32_t hits = 0;
    for (int r = 0; r < h; ++r) {
      const size_t row = size_t(y + r) * width + size_t(x);
      for (int c = 0; c < w; ++c) {
        const int l = 4 * r + c;
        const bool hit = p.prim[l] != raycast::kTriangle;
        const int32_t f = !hit ? -1 : csg ? scene.face_of(p.hit(l)) : prims[p.prim[l]].face;
        face[row + size_t(c)] = f;
        depth[row + size_t(c)] =
            hit ? float(double(p.t[l]) * to_depth) : std::numeric_limits<float>::infinity();
        hits += hit;
        if (count) {
          visited[row + size_t(c)] = p.nodes[l];
          tc.nodes += p.nodes[l];
          tc.tests += p.tests[l];
        }
      }
    }
    tc.hits += hits;
  }
};

Cull to_cull(CullMode mode) {
  switch (mode) {
    case CullMode::kNone:
      return Cull::kNone;
    case CullMode::kBack:
      return Cull::kBack;
    case CullMode::kFront:
      return Cull::kFront;
  }
  return Cull::kNone;
}

class RayCast final : public Algorithm {
 public:
  RayCast() : Algorithm(raycast_info()) {}

 private:
  void build_scene(const Scene& scene) override {
    const auto start = std::chrono::steady_clock::now();
    scene_.build(scene);
    tracer_.build(scene);
    build_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    const int w = view.width, h = view.height;
    frame.reshape(w, h);
    // Per-pixel traversal counts (the nodes-visited picture and its statistics) cost a tenth of
    // a frame on big scenes, so they are kept only when asked for.
    const bool count = options.pixel_counts || !options.explain_dir.empty();
    if (count) visited_.resize(size_t(w) * h);
    tile_counts_.assign(size_t(raycast::tile_count(view)), TileCounts{});
    const Cull cull = to_cull(options.cull);
    tbb::task_arena& arena = arena_(options.threads);
    const PixelWriter writer{scene_,
                             frame.face.data(),
                             frame.depth.data(),
                             visited_.data(),
                             tile_counts_.data(),
                             size_t(w),
                             1.0 / scene_.space().scale,
                             count};
    arena.execute([&] {
      raycast::cast_primary(scene_, view, cull, writer, option(options, "packets") == "on");
    });

    TileCounts total;
    for (const TileCounts& c : tile_counts_) {
      total.hits += c.hits, total.nodes += c.nodes, total.tests += c.tests;
    }
    const double rays_cast = double(w) * h;
    const bvh::BvhStats& b = scene_.bvh().stats;
    Stats& s = frame.stats;
    s.set("triangles", double(scene_.triangles()));
    s.set("polygons", double(scene_.polygons()));
    s.set("spheres", double(scene_.spheres()));
    s.set("planes", double(scene_.planes()));
    s.set("csg_objects", double(scene_.csg().size()));
    s.set("primitives_skipped", double(scene_.skipped()));
    s.set("bvh_nodes", double(b.nodes));
    s.set("bvh_leaves", double(b.leaves));
    s.set("bvh_depth", double(b.max_depth));
    s.set("bvh_max_leaf", double(b.max_leaf));
    s.set("bvh_sah_cost", b.sah_cost);
    s.set("bvh_build_ms", b.build_ms);
    s.set("bvh_wide_nodes", double(scene_.wide_bvh().nodes.size()));
    s.set("bvh_collapse_ms", scene_.wide_bvh().collapse_ms);
    s.set("build_ms", build_ms_);
    s.set("rays", rays_cast);
    s.set("hits", double(total.hits));
    if (count) {
      s.set("nodes_visited", double(total.nodes));
      s.set("triangle_tests", double(total.tests));
      s.set("nodes_visited_per_ray", double(total.nodes) / rays_cast);
      s.set("triangle_tests_per_ray", double(total.tests) / rays_cast);
    }
    if (options.samples > 1 || options.max_depth > 0) {
      const auto start = std::chrono::steady_clock::now();
      const raycast::TraceCounts traced =
          tracer_.render(scene_, view, options, cull, option(options, "packets") == "on", frame);
      s.set("trace_rays", double(traced.rays));
      s.set("trace_rays_packed", double(traced.packed));
      s.set("trace_ms",
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
    }
    if (!options.explain_dir.empty()) explain(options.explain_dir, view, frame);
  }

  void explain(const std::string& dir, const View& view, const Frame& frame) const {
    make_explain_folder(dir);
    const uint32_t max_visited = *std::max_element(visited_.begin(), visited_.end());
    write_png(dir + "/nodes_visited.png",
              heatmap_picture(view.width, view.height, visited_, max_visited,
                              {"ray casting: BVH nodes visited per pixel",
                               "nodes whose box the pixel's ray entered", "0: no box entered"}));
    Legend legend{std::nullopt, "BVH level:", {}};
    for (int l = 0; l < kExplainLevels; ++l)
      legend.swatches.push_back({kLevel[l], l == 0 ? "0 (root)" : std::to_string(l)});
    legend.swatches.push_back({{85, 85, 85, 255}, "faces (shade per id)"});
    legend.swatches.push_back({kBvhBackground, "background"});
    write_png(dir + "/bvh.png",
              explain_picture(bvh_picture(view, frame),
                              "ray casting: BVH boxes of levels 0-" +
                                  std::to_string(kExplainLevels - 1) + " over the visible faces",
                              legend));
  }

  // The boxes of the top BVH levels, outlined in a colour per level, over a dim face-id picture.
  Frame bvh_picture(const View& view, const Frame& frame) const {
    Frame pic(view.width, view.height);
    pic.color.resize(frame.face.size());
    for (size_t i = 0; i < frame.face.size(); ++i) {
      const int32_t f = frame.face[i];
      if (f < 0) {
        pic.color[i] = kBvhBackground;
        continue;
      }
      const uint32_t hsh = uint32_t(f) * 2654435761u;
      pic.color[i] = {uint8_t(50 + (hsh >> 24) % 70), uint8_t(50 + (hsh >> 16) % 70),
                      uint8_t(50 + (hsh >> 8) % 70), 255};
    }
    const HugeVector<bvh::Node>& nodes = scene_.bvh().nodes;
    if (nodes.empty()) return pic;
    // Deepest levels first, so the coarse boxes stay on top.
    std::vector<std::pair<uint32_t, int>> todo{{0u, 0}}, boxes;
    while (!todo.empty()) {
      const auto [i, level] = todo.back();
      todo.pop_back();
      boxes.emplace_back(i, level);
      if (nodes[i].count == 0 && level + 1 < kExplainLevels) {
        todo.emplace_back(i + 1, level + 1);
        todo.emplace_back(nodes[i].offset, level + 1);
      }
    }
    std::stable_sort(boxes.begin(), boxes.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    const CameraBasis basis = camera_basis(view.camera);
    const bool persp = view.camera.projection == Projection::kPerspective;
    const double half_h =
        persp ? std::tan(glm::radians(view.camera.fovy) * 0.5) : view.camera.ortho;
    const double half_w = half_h * view.width / view.height;
    auto to_view = [&](const glm::dvec3& p) {  // p in the ray space (RayScene::space)
      const glm::dvec3 d = scene_.space().to_world(p) - view.camera.eye;
      return glm::dvec3(glm::dot(d, basis.right), glm::dot(d, basis.up),
                        glm::dot(d, basis.forward));
    };
    auto to_pixel = [&](const glm::dvec3& v) {
      const double s = persp ? 1.0 / v.z : 1.0;
      return glm::dvec2((v.x * s / half_w + 1) * 0.5 * view.width,
                        (1 - v.y * s / half_h) * 0.5 * view.height);
    };
    for (const auto& [i, level] : boxes) {
      const glm::vec3 lo = nodes[i].lo(), hi = nodes[i].hi();
      glm::dvec3 corner[8];
      for (int k = 0; k < 8; ++k) {
        corner[k] =
            to_view(glm::dvec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z));
      }
      for (int a = 0; a < 8; ++a) {
        for (int bit = 1; bit < 8; bit <<= 1) {
          if (a & bit) continue;
          glm::dvec3 p = corner[a], q = corner[a | bit];
          // Keep the part in front of the near plane.
          const double zn = view.camera.near;
          if (p.z < zn && q.z < zn) continue;
          if (p.z < zn) p = q + (p - q) * ((q.z - zn) / (q.z - p.z));
          if (q.z < zn) q = p + (q - p) * ((p.z - zn) / (p.z - q.z));
          draw_line(pic, to_pixel(p), to_pixel(q), kLevel[level]);
        }
      }
    }
    return pic;
  }

  // A line clipped to the image (Liang-Barsky), one pixel wide.
  static void draw_line(Frame& pic, glm::dvec2 a, glm::dvec2 b, Rgba8 color) {
    double t0 = 0, t1 = 1;
    const glm::dvec2 d = b - a;
    const double lim[2] = {double(pic.width), double(pic.height)};
    for (int k = 0; k < 2; ++k) {
      const double p[2] = {-d[k], d[k]}, q[2] = {a[k], lim[k] - a[k]};
      for (int s = 0; s < 2; ++s) {
        if (p[s] == 0) {
          if (q[s] < 0) return;
          continue;
        }
        const double r = q[s] / p[s];
        if (p[s] < 0)
          t0 = std::max(t0, r);
        else
          t1 = std::min(t1, r);
      }
    }
    if (t0 > t1) return;
    const glm::dvec2 s = a + d * t0, e = a + d * t1;
    const int steps = int(std::ceil(std::max(std::fabs(e.x - s.x), std::fabs(e.y - s.y)))) + 1;
    for (int i = 0; i <= steps; ++i) {
      const glm::dvec2 p = s + (e - s) * (double(i) / steps);
      const int x = int(p.x), y = int(p.y);
      if (x >= 0 && y >= 0 && x < pic.width && y < pic.height) pic.color[pic.pixel(x, y)] = color;
    }
  }

  raycast::RayScene scene_;
  raycast::Tracer tracer_;
  double build_ms_ = 0;
  std::vector<uint32_t> visited_;  // nodes visited per pixel
  std::vector<TileCounts> tile_counts_;
  ArenaCache arena_;
};

}  // namespace

const AlgorithmInfo& raycast_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{"raycast",
                    "ray casting: a BVH (binned SAH) and a watertight triangle test; the reference",
                    {}};
    Capabilities& c = i.capabilities;
    c.spheres = c.planes = c.csg = true;
    c.supersampling = c.ray_tracing = true;
    // The frame's; with counts (--stats, --explain) 4 more, the nodes visited per pixel.
    c.bytes_per_pixel = 12;
    c.options = {{"packets",
                  "rays in 4 x 4 SIMD packets (primary rays down the 8-wide tree by their "
                  "frustum; traced rays too where they stay close together), or one at a time "
                  "down the 8-wide tree (the frame and colours are the same; the statistics "
                  "differ)",
                  {"on", "off"},
                  "on"}};
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_raycast() { return std::make_unique<RayCast>(); }

}  // namespace vsd
