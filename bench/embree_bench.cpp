// vsd's ray caster against Embree 3 on one mesh (or a grid of its instances), in the same process,
// on the same cores: both cast one ray per pixel centre and write face ids and view-axis depth,
// frames alternating. Embree runs in its fastest mode for coherent primary rays (static scene,
// default build quality, 4x4 packets with rtcIntersect16, coherent context, 16x16 tiles).
//
//   vsd_bench_embree MESH|--city N [--width 1920] [--height 1080] [--frames 10] [--threads N]
//                         [--grid K] [--embree-only] [--json OUT] [--png OUT]
//                         [--profile-frames N] [--queries]
//
// --grid K places K x K copies of the scene side by side in the world x-z plane (objects that share
// the mesh, translated by 1.1x the scene's extent in x and z), so a real mesh becomes a large
// scene: bunny00.off (75 408 triangles) with --grid 9 has 81 copies, 6.1 million triangles.
// --city N generates a city of N x N blocks instead (city.hpp; N = 8: 3.4 million triangles), seen
// from street level.
// --profile-frames N renders N more vsd frames alone after the race, for a profiler.
// --embree-only runs only the Embree half. Without it, a vsd that has no "raycast" algorithm yet
// still gets the Embree half measured and reported, but the exit status is 1.
// --queries measures batches of query rays instead of frames: vsd::SceneQuery's first_hit and
// occluded batches against Embree's ray streams (rtcIntersect1M, rtcOccluded1M) on the same rays,
// width x height of each kind: the view's camera rays in image order and shuffled, shadow rays from
// the points they hit towards a point light in image order and shuffled, and random rays (origins
// in the scene's box, directions uniform over the sphere).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "bench_common.hpp"
#include "city.hpp"
#include "compare.hpp"
#include "core/ray_generator.hpp"
#include "core/triangle_scene.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/query.hpp"
#include "vsd/shade.hpp"

namespace {

using vsd::bench::Clock;
using vsd::bench::ms_since;
using vsd::bench::result_json;
using vsd::bench::Timing;
using vsd::bench::write_json;

struct Args : vsd::bench::Args {
  int grid = 1, city = 0;
  bool embree_only = false, queries = false;
};

// K x K copies of every object, as instances of the same Scene::meshes entries.
void make_grid(vsd::Scene& scene, int k) {
  const vsd::Bounds b = scene.bounds();
  if (b.empty()) return;
  const glm::dvec3 step = (b.max - b.min) * 1.1;
  const std::vector<vsd::Object> base = std::move(scene.objects);
  scene.objects.clear();
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      const glm::vec3 offset(step.x * i, 0.0, step.z * j);
      for (vsd::Object o : base) {
        o.transform = glm::translate(glm::mat4(1.0f), offset) * o.transform;
        scene.objects.push_back(o);
      }
    }
  }
}

constexpr int kTile = 16;

// What every tile of one Embree frame reads and writes.
struct FrameJob {
  RTCScene scene;
  // Pixel-centre rays are affine in the pixel's coordinates: ray (x, y) has origin
  // org + ox x + oy y and direction dir + dx x + dy y (x, y counted from the first centre), as
  // vsd's PixelRays makes them, so both sides pay the same for their rays.
  glm::dvec3 org, dir, ox, oy, dx, dy;
  const int32_t* tri_face;
  float tnear, tfar;
  vsd::Frame* frame;
};

// Traces one 16x16 tile in PW x PH pixel packets of N = PW * PH rays (lanes off the image are
// masked out), writing every pixel of the tile.
template <int PW, int PH, typename RayHitN,
          void (*Intersect)(const int*, RTCScene, RTCIntersectContext*, RayHitN*)>
void trace_tile(const FrameJob& job, int x0, int y0) {
  constexpr int kN = PW * PH;
  vsd::Frame& frame = *job.frame;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const int x1 = std::min(x0 + kTile, frame.width), y1 = std::min(y0 + kTile, frame.height);
  for (int py = y0; py < y1; py += PH) {
    for (int px = x0; px < x1; px += PW) {
      alignas(64) int valid[kN];
      RayHitN rh;
      for (int i = 0; i < kN; ++i) {
        const int x = px + i % PW, y = py + i / PW;
        valid[i] = x < x1 && y < y1 ? -1 : 0;
        // The direction's view-axis component is 1, so t is view-axis depth and the near/far
        // planes are exactly tnear/tfar, as for vsd's rays.
        const glm::dvec3 o = job.org + job.ox * double(x) + job.oy * double(y);
        const glm::dvec3 d = job.dir + job.dx * double(x) + job.dy * double(y);
        rh.ray.org_x[i] = static_cast<float>(o.x);
        rh.ray.org_y[i] = static_cast<float>(o.y);
        rh.ray.org_z[i] = static_cast<float>(o.z);
        rh.ray.dir_x[i] = static_cast<float>(d.x);
        rh.ray.dir_y[i] = static_cast<float>(d.y);
        rh.ray.dir_z[i] = static_cast<float>(d.z);
        rh.ray.tnear[i] = job.tnear;
        rh.ray.tfar[i] = job.tfar;
        rh.ray.time[i] = 0.0f;
        rh.ray.mask[i] = 0xffffffffu;
        rh.ray.id[i] = 0;
        rh.ray.flags[i] = 0;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      }
      Intersect(valid, job.scene, &context, &rh);
      for (int i = 0; i < kN; ++i) {
        if (valid[i] == 0) continue;
        const size_t p = frame.pixel(px + i % PW, py + i / PW);
        const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        frame.face[p] = hit ? job.tri_face[rh.hit.primID[i]] : -1;
        frame.depth[p] = hit ? rh.ray.tfar[i] : std::numeric_limits<float>::infinity();
      }
    }
  }
}

class EmbreeBench {
 public:
  EmbreeBench(const vsd::TriangleScene& ts, int threads) : ts_(ts) {
    const std::string config = "threads=" + std::to_string(threads);
    device_ = rtcNewDevice(config.c_str());
    if (device_ == nullptr) throw vsd::Error("embree: cannot create a device");
    // The widest packet this Embree build traces natively; wider ones would be split anyway.
    if (rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0) {
      tile_ = trace_tile<4, 4, RTCRayHit16, rtcIntersect16>;
      packets_ = "rtcIntersect16 (4x4)";
    } else if (rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) != 0) {
      tile_ = trace_tile<4, 2, RTCRayHit8, rtcIntersect8>;
      packets_ = "rtcIntersect8 (4x2)";
    } else {
      tile_ = trace_tile<2, 2, RTCRayHit4, rtcIntersect4>;
      packets_ = "rtcIntersect4 (2x2)";
    }
  }
  ~EmbreeBench() {
    if (scene_ != nullptr) rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  EmbreeBench(const EmbreeBench&) = delete;
  EmbreeBench& operator=(const EmbreeBench&) = delete;

  const std::string& packets() const { return packets_; }

  // Builds the BVH from scratch; returns the time of rtcCommitScene alone, the BVH build proper
  // (copying the triangles into Embree's buffers before it is not timed).
  double build() {
    if (scene_ != nullptr) rtcReleaseScene(scene_);
    scene_ = rtcNewScene(device_);
    // Static scene (no DYNAMIC flag), not ROBUST (the fast path), default build quality.
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_NONE);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
    // One geometry with exactly vsd's flattened triangles, so both sides intersect the same
    // triangles and primID indexes tri_face.
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    // New (Embree-owned) buffers get the tail padding Embree's SIMD loads need.
    void* vertices = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                             sizeof(glm::vec3), ts_.flat.positions.size());
    void* indices = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                            sizeof(glm::uvec3), ts_.triangles.size());
    check("allocating buffers");
    std::memcpy(vertices, ts_.flat.positions.data(), ts_.flat.positions.size() * sizeof(glm::vec3));
    std::memcpy(indices, ts_.triangles.data(), ts_.triangles.size() * sizeof(glm::uvec3));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    const auto start = Clock::now();
    rtcCommitScene(scene_);
    const double ms = ms_since(start);
    check("building the BVH");
    return ms;
  }

  // Runs inside the caller's task arena, so it uses the same threads as vsd.
  void render(const vsd::View& view, vsd::Frame& frame) const {
    frame.reshape(view.width, view.height);
    const vsd::RayGenerator rays(view);
    const vsd::PixelRay r00 = rays.at(0.5, 0.5), r10 = rays.at(1.5, 0.5), r01 = rays.at(0.5, 1.5);
    const FrameJob job{scene_,
                       r00.origin,
                       r00.direction,
                       r10.origin - r00.origin,
                       r01.origin - r00.origin,
                       r10.direction - r00.direction,
                       r01.direction - r00.direction,
                       ts_.tri_face.data(),
                       static_cast<float>(view.camera.near),
                       static_cast<float>(view.camera.far),
                       &frame};
    const int tiles_x = (view.width + kTile - 1) / kTile;
    const int tiles = tiles_x * ((view.height + kTile - 1) / kTile);
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles), [&](const tbb::blocked_range<int>& r) {
      for (int t = r.begin(); t != r.end(); ++t)
        tile_(job, t % tiles_x * kTile, t / tiles_x * kTile);
    });
  }

  // A batch of world-space query rays as a user of Embree's ray streams casts it: in chunks, in
  // parallel (in the caller's task arena), each chunk's rays converted to Embree's layout and
  // given to rtcIntersect1M; face[i] the face id hit (-1: none). `coherent` sets the context's
  // hint.
  void first_hit(std::span<const vsd::Ray> rays, std::span<int32_t> face, bool coherent) const {
    stream(rays, coherent, [&](size_t first, std::span<RTCRayHit> chunk, RTCIntersectContext& c) {
      rtcIntersect1M(scene_, &c, chunk.data(), unsigned(chunk.size()), sizeof(RTCRayHit));
      for (size_t k = 0; k < chunk.size(); ++k) {
        const bool hit = chunk[k].hit.geomID != RTC_INVALID_GEOMETRY_ID;
        face[first + k] = hit ? ts_.tri_face[chunk[k].hit.primID] : -1;
      }
    });
  }
  // The same with rtcOccluded1M: out[i] is 1 where ray i is blocked.
  void occluded(std::span<const vsd::Ray> rays, std::span<uint8_t> out, bool coherent) const {
    stream(rays, coherent, [&](size_t first, std::span<RTCRayHit> chunk, RTCIntersectContext& c) {
      // RTCRayHit starts with its RTCRay, so the stride steps over the hits.
      rtcOccluded1M(scene_, &c, &chunk[0].ray, unsigned(chunk.size()), sizeof(RTCRayHit));
      for (size_t k = 0; k < chunk.size(); ++k) out[first + k] = chunk[k].ray.tfar < 0 ? 1 : 0;
    });
  }

 private:
  template <class F>
  void stream(std::span<const vsd::Ray> rays, bool coherent, F&& cast) const {
    constexpr size_t kChunk = 256;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, (rays.size() + kChunk - 1) / kChunk),
                      [&](const tbb::blocked_range<size_t>& r) {
                        RTCIntersectContext context;
                        rtcInitIntersectContext(&context);
                        context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                                 : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
                        RTCRayHit chunk[kChunk];
                        for (size_t c = r.begin(); c != r.end(); ++c) {
                          const size_t first = c * kChunk;
                          const size_t n = std::min(kChunk, rays.size() - first);
                          for (size_t k = 0; k < n; ++k) chunk[k] = embree_ray(rays[first + k]);
                          cast(first, std::span<RTCRayHit>(chunk, n), context);
                        }
                      });
  }
  static RTCRayHit embree_ray(const vsd::Ray& r) {
    RTCRayHit rh{};
    rh.ray.org_x = float(r.origin.x), rh.ray.org_y = float(r.origin.y);
    rh.ray.org_z = float(r.origin.z);
    rh.ray.dir_x = float(r.direction.x), rh.ray.dir_y = float(r.direction.y);
    rh.ray.dir_z = float(r.direction.z);
    rh.ray.tnear = float(r.tnear), rh.ray.tfar = float(r.tmax);
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
  }

  void check(const char* what) const {
    const RTCError err = rtcGetDeviceError(device_);
    if (err != RTC_ERROR_NONE) {
      throw vsd::Error(std::string("embree: ") + what + " failed (error " + std::to_string(err) +
                       ")");
    }
  }

  const vsd::TriangleScene& ts_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  void (*tile_)(const FrameJob&, int, int) = nullptr;
  std::string packets_;
};

// --queries: batches of query rays, vsd::SceneQuery against Embree's streams, each batch
// alternating between the two, `frames` times.
int run_queries(const Args& args, const vsd::Scene& scene, const vsd::View& view,
                const vsd::TriangleScene& ts, tbb::task_arena& arena) {
  EmbreeBench embree(ts, args.threads);
  arena.execute([&] { embree.build(); });
  std::unique_ptr<vsd::SceneQuery> query;
  arena.execute([&] { query = std::make_unique<vsd::SceneQuery>(scene); });

  const size_t n = size_t(view.width) * size_t(view.height);
  std::mt19937 rng(7);
  const auto shuffled = [&](std::vector<vsd::Ray> rays) {
    std::shuffle(rays.begin(), rays.end(), rng);
    return rays;
  };
  std::vector<vsd::Ray> camera;
  camera.reserve(n);
  const vsd::RayGenerator generator(view);
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      const vsd::PixelRay r = generator.at(x + 0.5, y + 0.5);
      camera.push_back({r.origin, r.direction, view.camera.near, view.camera.far});
    }
  }
  // Shadow rays from each point the camera sees, off its surface towards the eye's side, to a
  // point light above the scene (t = 1 at the light).
  const vsd::Bounds b = scene.bounds();
  const double radius = b.radius();
  const glm::dvec3 light = b.center() + glm::dvec3(0.4, 1.5, 0.8) * radius;
  std::vector<vsd::Ray> shadow;
  {
    std::vector<int32_t> face(n);
    std::vector<glm::dvec3> point(n), normal(n);
    arena.execute(
        [&] { query->first_hit(camera, {.face = face, .point = point, .normal = normal}); });
    for (size_t i = 0; i < n; ++i) {
      if (face[i] < 0) continue;
      const glm::dvec3 nf = glm::dot(normal[i], camera[i].direction) < 0 ? normal[i] : -normal[i];
      const glm::dvec3 p = point[i] + nf * (1e-5 * radius);
      shadow.push_back({p, light - p, 0.0, 1.0});
    }
  }
  std::vector<vsd::Ray> random(n);
  {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g;
    for (vsd::Ray& r : random) {
      r.origin = b.min + (b.max - b.min) * glm::dvec3(u(rng), u(rng), u(rng));
      r.direction = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      r.tnear = 0;
    }
  }
  struct Set {
    const char* name;
    std::vector<vsd::Ray> rays;
    bool coherent;  // Embree's hint
  };
  std::vector<Set> sets;
  sets.push_back({"camera", camera, true});
  sets.push_back({"camera_shuffled", shuffled(camera), false});
  sets.push_back({"shadow", shadow, true});
  sets.push_back({"shadow_shuffled", shuffled(shadow), false});
  sets.push_back({"random", std::move(random), false});

  std::printf(
      "%s: %zu triangles, query batches of %zu rays (shadow: %zu), %d threads, %d runs each\n",
      args.city > 0 ? "city" : args.mesh.c_str(), ts.triangles.size(), n, shadow.size(),
      args.threads, args.frames);
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const Set& set : sets) {
    const size_t m = set.rays.size();
    for (const bool any_hit : {false, true}) {
      std::vector<int32_t> ours(m), theirs(m);
      std::vector<uint8_t> ours_occ(m), theirs_occ(m);
      const auto vsd_side = [&] {
        if (any_hit) return query->occluded(set.rays, ours_occ);
        query->first_hit(set.rays, {.face = ours});
      };
      const auto embree_side = [&] {
        if (any_hit) return embree.occluded(set.rays, theirs_occ, set.coherent);
        embree.first_hit(set.rays, theirs, set.coherent);
      };
      arena.execute(vsd_side);  // warm-up
      arena.execute(embree_side);
      std::vector<double> vsd_ms, embree_ms;
      for (int i = 0; i < args.frames; ++i) {
        for (int turn = 0; turn < 2; ++turn) {
          const bool vsd_turn = (turn == 0) == (i % 2 == 0);
          const auto start = Clock::now();
          if (vsd_turn) {
            arena.execute(vsd_side);
          } else {
            arena.execute(embree_side);
          }
          (vsd_turn ? vsd_ms : embree_ms).push_back(ms_since(start));
        }
      }
      size_t same = 0;
      for (size_t i = 0; i < m; ++i)
        same += any_hit ? ours_occ[i] == theirs_occ[i] : ours[i] == theirs[i];
      const Timing v = vsd::bench::summarise(vsd_ms), e = vsd::bench::summarise(embree_ms);
      const double agree = m > 0 ? double(same) / double(m) : 1.0;
      const char* query_name = any_hit ? "occluded" : "first_hit";
      std::printf(
          "  %-16s %-9s vsd %8.2f ms (%6.2f Mrays/s) | embree %8.2f ms (%6.2f Mrays/s) | "
          "throughput vsd/embree = %.3f | agreement %.4f%%\n",
          set.name, query_name, v.median, double(m) / (v.median * 1e3), e.median,
          double(m) / (e.median * 1e3), e.median / v.median, agree * 100.0);
      nlohmann::ordered_json r;
      r["rays"] = set.name;
      r["query"] = query_name;
      r["count"] = m;
      r["vsd_ms_median"] = v.median;
      r["embree_ms_median"] = e.median;
      r["ratio_throughput_vsd_over_embree"] = e.median / v.median;
      r["agreement"] = agree;
      results.push_back(r);
    }
  }
  if (!args.json.empty()) {
    nlohmann::ordered_json j;
    j["mesh"] = args.city > 0 ? "city" : args.mesh;
    j["triangles"] = ts.triangles.size();
    j["threads"] = args.threads;
    j["queries"] = results;
    write_json(args.json, j);
  }
  return 0;
}

int run(const Args& args) {
  vsd::View view;
  vsd::Scene scene;
  const vsd::bench::CityLayout layout{.blocks = args.city};
  if (args.city > 0) {
    scene = vsd::bench::city(layout);
    view = vsd::bench::city_street_view(layout, args.width, args.height);
  } else {
    scene = vsd::load_scene(args.mesh);
    if (args.grid > 1) make_grid(scene, args.grid);
    view.width = args.width;
    view.height = args.height;
    view.camera = vsd::frame_bounds(scene.bounds(), static_cast<double>(args.width) / args.height);
  }
  auto start = Clock::now();
  const vsd::TriangleScene ts = vsd::triangulate(scene);
  const double flatten_ms = ms_since(start);
  vsd::validate(view);

  // Every build and frame of both sides runs in this arena, so both get the same threads.
  tbb::task_arena arena(args.threads);
  if (args.queries) return run_queries(args, scene, view, ts, arena);
  vsd::RenderOptions options;
  options.threads = args.threads;

  std::unique_ptr<vsd::Algorithm> raycast;
  std::string missing;
  if (!args.embree_only) {
    try {
      raycast = vsd::make_algorithm("raycast");
    } catch (const vsd::Error& e) {
      missing = e.what();
    }
  }
  // Each side's build is the median of five, taken in turns (who goes first alternating), so that
  // a slow spell of the machine (a VM's neighbours, the kernel finding huge pages) falls on both
  // sides alike. Each side's first build pays for fresh memory, which on a VM can cost as much as
  // the build itself; the frames run on the memory of the last.
  EmbreeBench embree(ts, args.threads);
  std::vector<double> vsd_builds, builds;
  for (int i = 0; i < 5; ++i) {
    for (int turn = 0; turn < 2; ++turn) {
      if ((turn == 0) == (i % 2 == 0)) {
        if (!raycast) continue;
        start = Clock::now();
        arena.execute([&] { raycast->build(scene); });
        vsd_builds.push_back(ms_since(start));
      } else {
        builds.push_back(arena.execute([&] { return embree.build(); }));
      }
    }
  }
  const double embree_build_ms = vsd::bench::summarise(builds).median;
  const double vsd_build_ms = raycast ? vsd::bench::summarise(vsd_builds).median : 0.0;

  // Warm-up (caches, thread pools), and a check that both see the same picture, so the race is
  // between equals.
  vsd::Frame ours, theirs;
  for (int i = 0; i < 2; ++i) {
    if (raycast) arena.execute([&] { raycast->render(view, options, ours); });
    arena.execute([&] { embree.render(view, theirs); });
  }
  std::optional<vsd::Agreement> agreement;
  if (raycast) agreement = vsd::compare(ours, theirs, 1e-4);
  // The traversal's counts come from one more frame that keeps them (they cost time, so the timed
  // frames do not).
  vsd::Frame counted;
  if (raycast) {
    vsd::RenderOptions with_counts = options;
    with_counts.pixel_counts = true;
    arena.execute([&] { raycast->render(view, with_counts, counted); });
  }
  if (raycast && !args.png.empty()) {
    vsd::Frame picture = ours;
    vsd::shade(picture, scene, view, vsd::ShadeMode::kLambert);
    vsd::write_png(args.png, picture);
  }
  // build() also flattens the scene; the ray caster reports its BVH build alone in its statistics
  // (0 if it does not).
  const double vsd_bvh_ms = raycast ? ours.stats.get("bvh_build_ms") : 0.0;

  std::vector<double> vsd_ms, embree_ms;
  for (int i = 0; i < args.frames; ++i) {
    // Alternate who goes first, so neither always runs on a cache the other warmed.
    for (int turn = 0; turn < 2; ++turn) {
      if ((turn == 0) == (i % 2 == 0)) {
        if (!raycast) continue;
        start = Clock::now();
        arena.execute([&] { raycast->render(view, options, ours); });
        vsd_ms.push_back(ms_since(start));
      } else {
        start = Clock::now();
        arena.execute([&] { embree.render(view, theirs); });
        embree_ms.push_back(ms_since(start));
      }
    }
  }
  for (int i = 0; raycast && i < args.profile_frames; ++i) {
    arena.execute([&] { raycast->render(view, options, ours); });
  }
  const double rays = static_cast<double>(args.width) * args.height;
  auto mrays = [&](const Timing& t) { return rays / (t.median * 1e3); };
  const Timing e = vsd::bench::summarise(embree_ms);
  const Timing v = raycast ? vsd::bench::summarise(vsd_ms) : Timing{};

  const std::string grid =
      args.city > 0
          ? " (" + std::to_string(args.city) + "x" + std::to_string(args.city) + " blocks)"
      : args.grid > 1
          ? " (" + std::to_string(args.grid) + "x" + std::to_string(args.grid) + " grid)"
          : "";
  std::printf("%s%s: %zu faces, %zu triangles, %dx%d, %d frames, %d threads, embree packets: %s\n",
              args.city > 0 ? "city" : args.mesh.c_str(), grid.c_str(), scene.face_count(),
              ts.triangles.size(), args.width, args.height, args.frames, args.threads,
              embree.packets().c_str());
  if (!raycast && !args.embree_only) {
    std::printf("vsd raycast: not available (%s); Embree measured alone\n", missing.c_str());
  }
  if (agreement) {
    std::printf(
        "agreement: %.4f%% of %zu covered pixels the same face, %zu of those with depth off by "
        "more than 1e-4 relative\n",
        agreement->fraction * 100.0, agreement->covered, agreement->depth_bad);
  }
  const double throughput = raycast ? e.median / v.median : 0.0;
  const double build = raycast ? embree_build_ms / vsd_build_ms : 0.0;
  if (raycast) {
    std::printf(
        "vsd raycast median %.3f ms (min %.3f), %.2f Mrays/s, build %.1f ms | embree median %.3f "
        "ms (min %.3f), %.2f Mrays/s, build %.1f ms | throughput vsd/embree = %.3f (target >= "
        "1), build embree/vsd = %.3f (target >= 0.67: vsd build within 1.5x of embree's)\n",
        v.median, v.min, mrays(v), vsd_build_ms, e.median, e.min, mrays(e), embree_build_ms,
        throughput, build);
  } else {
    std::printf("embree median %.3f ms (min %.3f), %.2f Mrays/s, build %.1f ms\n", e.median, e.min,
                mrays(e), embree_build_ms);
  }
  if (raycast) {
    std::printf("vsd traversal: %.1f nodes and %.1f triangle tests per ray\n",
                counted.stats.get("nodes_visited_per_ray"),
                counted.stats.get("triangle_tests_per_ray"));
  }
  std::printf("(flattening the scene takes %.1f ms: in vsd's build time, not in embree's",
              flatten_ms);
  if (vsd_bvh_ms > 0) {
    std::printf("; vsd's first BVH build alone: %.1f ms, its 8-wide collapse %.1f ms", vsd_bvh_ms,
                ours.stats.get("bvh_collapse_ms"));
  }
  std::printf(")\n");
  auto list = [](const std::vector<double>& ms) {
    std::string out;
    char one[32];
    for (const double m : ms) {
      std::snprintf(one, sizeof one, "%s%.1f", out.empty() ? "" : ", ", m);
      out += one;
    }
    return out;
  };
  if (raycast) {
    std::printf("builds, in order: vsd %s ms; embree %s ms\n", list(vsd_builds).c_str(),
                list(builds).c_str());
  }

  if (!args.json.empty()) {
    auto result = [&](const char* algo, const Timing& t, double build_ms) {
      nlohmann::ordered_json r = result_json(args, algo, scene.face_count(), t, build_ms);
      r["mrays_per_s"] = mrays(t);
      return r;
    };
    nlohmann::ordered_json j;
    j["mesh"] = args.city > 0 ? "city" : args.mesh;
    j["grid"] = args.grid;
    if (args.city > 0) j["city_blocks"] = args.city;
    j["triangles"] = ts.triangles.size();
    j["threads"] = args.threads;
    j["embree_packets"] = embree.packets();
    j["flatten_ms"] = flatten_ms;
    j["results"] = nlohmann::ordered_json::array();
    if (raycast) j["results"].push_back(result("raycast", v, vsd_build_ms));
    j["results"].push_back(result("embree", e, embree_build_ms));
    if (raycast) {
      j["ratio_throughput_vsd_over_embree"] = throughput;
      j["ratio_build_embree_over_vsd"] = build;
      j["agreement"] = agreement->fraction;
      j["agreement_depth_bad"] = agreement->depth_bad;
      if (vsd_bvh_ms > 0) j["vsd_bvh_build_ms"] = vsd_bvh_ms;
    } else {
      j["vsd_unavailable"] = args.embree_only ? "--embree-only" : missing;
    }
    write_json(args.json, j);
  }
  return raycast || args.embree_only ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return vsd::bench::bench_main<Args>(
      "vsd_bench_embree",
      "MESH|--city N [--width 1920] [--height 1080] [--frames 10] [--threads N] [--grid K] "
      "[--embree-only] "
      "[--json OUT] [--png OUT] [--profile-frames N] [--queries]",
      [&](Args& args) {
        args.mesh_optional = true;
        vsd::bench::parse_args(
            argc, argv, args,
            {{{"--embree-only", &args.embree_only}, {"--queries", &args.queries}},
             {{"--grid", &args.grid, 1}, {"--city", &args.city, 1}}});
        if (args.mesh.empty() == (args.city == 0))
          throw vsd::Error("give a MESH or --city N (one of them)");
      },
      run);
}
