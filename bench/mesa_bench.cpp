// vsd's z-buffer against Mesa's llvmpipe (OSMesa) on one mesh, in the same process, on the same
// cores: both render the same view to face ids and view-axis depth, frames alternating.
//
//   vsd_bench_mesa MESH [--width 1920] [--height 1080] [--frames 20] [--threads N] [--json OUT]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_common.hpp"
#include "compare.hpp"
#include "core/triangle_scene.hpp"
#include "mesa_reference.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace {

using vsd::bench::Args;
using vsd::bench::Clock;
using vsd::bench::ms_since;
using vsd::bench::result_json;
using vsd::bench::Timing;
using vsd::bench::write_json;

int run(const Args& args) {
  // llvmpipe sizes its thread pool from this when the first context is created.
  setenv("LP_NUM_THREADS", std::to_string(args.threads).c_str(), 1);

  const vsd::Scene scene = vsd::load_scene(args.mesh);
  const vsd::TriangleScene ts = vsd::triangulate(scene);
  vsd::View view;
  view.width = args.width;
  view.height = args.height;
  view.camera = vsd::frame_bounds(scene.bounds(), static_cast<double>(args.width) / args.height);
  vsd::validate(view);

  auto start = Clock::now();
  auto zbuffer = vsd::make_algorithm("zbuffer");
  zbuffer->build(scene);
  const double vsd_build_ms = ms_since(start);
  start = Clock::now();
  vsd::MesaRenderer mesa(ts, args.width, args.height);
  const double mesa_build_ms = ms_since(start);
  mesa.set_view(view);

  vsd::RenderOptions options;
  options.threads = args.threads;
  // Each side fills a Frame it keeps from frame to frame (ids and view-axis depth in memory).
  auto mesa_frame = [&](vsd::Frame& frame) {
    mesa.draw();
    mesa.read(frame);
  };

  // Warm-up (caches, thread pools, llvmpipe's shader compilation), and a check that both see the
  // same picture, so the race is between equals.
  vsd::Frame ours, theirs;
  for (int i = 0; i < 2; ++i) {
    zbuffer->render(view, options, ours);
    mesa_frame(theirs);
  }
  const vsd::Agreement agreement = vsd::compare(ours, theirs, 1e-3);

  std::vector<double> vsd_ms, mesa_ms;
  for (int i = 0; i < args.frames; ++i) {
    // Alternate who goes first, so neither always runs on a cache the other warmed.
    for (int turn = 0; turn < 2; ++turn) {
      if ((turn == 0) == (i % 2 == 0)) {
        start = Clock::now();
        zbuffer->render(view, options, ours);
        vsd_ms.push_back(ms_since(start));
      } else {
        start = Clock::now();
        mesa_frame(theirs);
        mesa_ms.push_back(ms_since(start));
      }
    }
  }
  const Timing v = vsd::bench::summarise(vsd_ms), m = vsd::bench::summarise(mesa_ms);
  const double ratio = m.median / v.median;

  std::printf("%s: %zu faces, %zu triangles, %dx%d, %d frames, %d threads, %s\n", args.mesh.c_str(),
              scene.face_count(), ts.triangles.size(), args.width, args.height, args.frames,
              args.threads, mesa.gl_renderer().c_str());
  std::printf("agreement: %.4f%% of %zu covered pixels the same face\n", agreement.fraction * 100.0,
              agreement.covered);
  std::printf(
      "vsd zbuffer median %.3f ms (min %.3f) | llvmpipe median %.3f ms (min %.3f) | "
      "ratio llvmpipe/vsd = %.3f (>1 means vsd is faster)\n",
      v.median, v.min, m.median, m.min, ratio);

  if (!args.json.empty()) {
    const size_t faces = scene.face_count();
    nlohmann::ordered_json j;
    j["mesh"] = args.mesh;
    j["threads"] = args.threads;
    j["gl_renderer"] = mesa.gl_renderer();
    j["results"] = {result_json(args, "zbuffer", faces, v, vsd_build_ms),
                    result_json(args, "llvmpipe", faces, m, mesa_build_ms)};
    j["ratio_llvmpipe_over_vsd"] = ratio;
    j["agreement"] = agreement.fraction;
    write_json(args.json, j);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vsd::bench::bench_main<Args>(
      "vsd_bench_mesa",
      "MESH [--width 1920] [--height 1080] [--frames 20] [--threads N] [--json OUT]",
      [&](Args& args) {
        args.frames = 20;
        vsd::bench::parse_args(argc, argv, args);
      },
      run);
}
