// vsd's z-buffer against Mesa's llvmpipe (OSMesa) on one mesh, in the same process, on the same
// cores: both render the same view to face ids and view-axis depth, frames alternating.
//
//   vsd_bench_mesa MESH [--width 1920] [--height 1080] [--frames 20] [--threads N] [--json OUT]
//                  [--fill] [--random-triangles N [--triangle-area A] [--front-to-back]]
//                  [--city N] [--depth-only] [--hzb] [--png OUT] [--profile-frames N]
//
// The mesh is framed by its bounds (vsd's default camera), or with --fill seen from closer, so
// that it fills the picture's height. --random-triangles N draws N random triangles of A pixels
// (default 10) instead of a mesh, back to front (or front to back): the small-triangle fill test.
// --city N generates a city of N x N blocks (city.hpp) seen from street level; with --dense, the
// dense layout (CityLayout::dense: depth complexity 23.7 at 20 blocks).
// --depth-only races depth alone: vsd's z-buffer with output=depth, llvmpipe with its colour
// writes masked off, each read back as depth only; agreement is then on depth.
// --hzb times vsd's hierarchical z-buffer too, in turn with the z-buffer, checks that its frame is
// the z-buffer's bit for bit and prints zbuffer/hzb (the speed-up occlusion culling gives) and the
// share of triangles it culled, with temporal coherence (the frame after one of the same view) and
// without; --profile-frames then renders hzb frames.
// --profile-frames N renders N more vsd frames alone after the race, for a profiler.
//
// Each side is timed to its ids and depth in memory: vsd's render, llvmpipe's draw, glFinish and
// the read-back of both buffers (llvmpipe renders into its own tiles, so reading them is part of
// having the picture); llvmpipe's draw and glFinish alone are reported too.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_common.hpp"
#include "city.hpp"
#include "compare.hpp"
#include "core/triangle_scene.hpp"
#include "mesa_reference.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace {

struct Args : vsd::bench::Args {
  int random = 0, area = 10, city = 0;
  bool front_to_back = false, fill = false, depth_only = false, hzb = false, dense = false;
};
using vsd::bench::Clock;
using vsd::bench::ms_since;
using vsd::bench::result_json;
using vsd::bench::Timing;
using vsd::bench::write_json;

int run(const Args& args) {
  // llvmpipe sizes its thread pool from this when the first context is created.
  setenv("LP_NUM_THREADS", std::to_string(args.threads).c_str(), 1);

  vsd::View view;
  vsd::Scene scene;
  if (args.random > 0) {
    scene = vsd::bench::random_triangles(args.random, args.area, args.width, args.height,
                                         args.front_to_back, view);
  } else if (args.city > 0) {
    const vsd::bench::CityLayout layout = args.dense ? vsd::bench::CityLayout::dense(args.city)
                                                     : vsd::bench::CityLayout{.blocks = args.city};
    scene = vsd::bench::city(layout);
    view = vsd::bench::city_street_view(layout, args.width, args.height);
  } else {
    scene = vsd::load_scene(args.mesh);
    if (args.fill) {
      view = vsd::bench::close_view(scene.bounds(), args.width, args.height);
    } else {
      view.width = args.width;
      view.height = args.height;
      view.camera =
          vsd::frame_bounds(scene.bounds(), static_cast<double>(args.width) / args.height);
    }
  }
  const vsd::TriangleScene ts = vsd::triangulate(scene);
  vsd::validate(view);

  auto start = Clock::now();
  auto zbuffer = vsd::make_algorithm("zbuffer");
  zbuffer->build(scene);
  const double vsd_build_ms = ms_since(start);
  std::unique_ptr<vsd::Algorithm> hzb;
  double hzb_build_ms = 0;
  if (args.hzb) {
    start = Clock::now();
    hzb = vsd::make_algorithm("hzb");
    hzb->build(scene);
    hzb_build_ms = ms_since(start);
  }
  start = Clock::now();
  vsd::MesaRenderer mesa(ts, args.width, args.height);
  const double mesa_build_ms = ms_since(start);
  mesa.set_view(view);

  vsd::RenderOptions options;
  options.threads = args.threads;
  if (args.depth_only) {
    options.params["output"] = "depth";
    mesa.set_depth_only(true);
  }
  // Each side fills buffers it keeps from frame to frame (ids and depth in memory); llvmpipe's
  // draw (with glFinish) is timed alone too.
  std::vector<uint32_t> mesa_ids(size_t(args.width) * size_t(args.height));
  std::vector<float> mesa_z(mesa_ids.size());
  std::vector<double> vsd_ms, mesa_ms, mesa_draw_ms, hzb_ms, hzb_cold_ms;
  vsd::RenderOptions cold = options;  // hzb without the last frame's triangles drawn first
  cold.params["coherence"] = "off";
  auto mesa_frame = [&](bool timed) {
    const auto t0 = Clock::now();
    mesa.draw();
    const double draw = ms_since(t0);
    mesa.read_raw(mesa_ids.data(), mesa_z.data());
    if (timed) mesa_ms.push_back(ms_since(t0)), mesa_draw_ms.push_back(draw);
  };

  // Warm-up (caches, thread pools, llvmpipe's shader compilation), and a check that both see the
  // same picture, so the race is between equals.
  vsd::Frame ours, theirs;
  for (int i = 0; i < 2; ++i) {
    zbuffer->render(view, options, ours);
    mesa_frame(false);
  }
  mesa.read(theirs);
  vsd::Frame culled;
  bool hzb_equal = true;
  if (hzb) {
    hzb->render(view, options, culled);
    hzb_equal = culled.face == ours.face && std::memcmp(culled.depth.data(), ours.depth.data(),
                                                        ours.depth.size() * sizeof(float)) == 0;
  }
  const vsd::Agreement agreement =
      args.depth_only ? vsd::compare_depth(ours, theirs, 1e-3) : vsd::compare(ours, theirs, 1e-3);
  if (!args.png.empty()) {  // vsd's picture of what was timed
    vsd::Frame picture = ours;
    vsd::shade(picture, scene, view, vsd::ShadeMode::kLambert);
    vsd::write_png(args.png, picture);
  }

  for (int i = 0; i < args.frames; ++i) {
    // Alternate who goes first, so neither always runs on a cache the other warmed.
    for (int turn = 0; turn < 2; ++turn) {
      if ((turn == 0) == (i % 2 == 0)) {
        start = Clock::now();
        zbuffer->render(view, options, ours);
        vsd_ms.push_back(ms_since(start));
      } else {
        mesa_frame(true);
      }
    }
    if (hzb) {
      start = Clock::now();
      hzb->render(view, cold, culled);
      hzb_cold_ms.push_back(ms_since(start));
      start = Clock::now();
      hzb->render(view, options, culled);  // after a frame of the same view
      hzb_ms.push_back(ms_since(start));
    }
  }
  for (int i = 0; i < args.profile_frames; ++i) (hzb ? hzb : zbuffer)->render(view, options, ours);
  const Timing v = vsd::bench::summarise(vsd_ms), m = vsd::bench::summarise(mesa_ms),
               md = vsd::bench::summarise(mesa_draw_ms);
  const double ratio = m.median / v.median, draw_ratio = md.median / v.median;

  const std::string what =
      args.random > 0
          ? std::to_string(args.random) + " random triangles of " + std::to_string(args.area) +
                " pixels, " + (args.front_to_back ? "front to back" : "back to front")
      : args.city > 0 ? "city of " + std::to_string(args.city) + "x" + std::to_string(args.city) +
                            " blocks (street level" + (args.dense ? ", dense)" : ")")
                      : args.mesh + (args.fill ? " (filling the picture)" : " (framed)");
  std::printf("%s: %zu faces, %zu triangles, %dx%d, %d frames, %d threads, %s\n", what.c_str(),
              scene.face_count(), ts.triangles.size(), args.width, args.height, args.frames,
              args.threads, mesa.gl_renderer().c_str());
  // Depth complexity: the fragments the z-buffer tested per pixel of the picture.
  const double complexity =
      ours.stats.get("fragments_tested") / (double(args.width) * double(args.height));
  std::printf(
      "agreement: %.4f%% of %zu covered pixels %s; depth complexity %.1f\n",
      agreement.fraction * 100.0, agreement.covered,
      args.depth_only ? "covered on both sides, depths within 1e-3 relative" : "the same face",
      complexity);
  std::printf(
      "vsd zbuffer median %.3f ms (min %.3f) | llvmpipe draw+finish+read-back median %.3f ms "
      "(min %.3f), draw+finish alone %.3f ms | ratio llvmpipe/vsd = %.2f (draw alone: %.2f; "
      ">1 means vsd is faster)\n",
      v.median, v.min, m.median, m.min, md.median, ratio, draw_ratio);
  const Timing hz = hzb ? vsd::bench::summarise(hzb_ms) : Timing{},
               hc = hzb ? vsd::bench::summarise(hzb_cold_ms) : Timing{};
  if (hzb) {
    std::printf(
        "vsd hzb median %.3f ms (min %.3f), %.2f%% of the triangles culled (%.0f drawn), frame %s "
        "the z-buffer's | ratio zbuffer/hzb = %.2f (target >= 5); without temporal coherence "
        "(coherence=off) %.3f ms, ratio %.2f\n",
        hz.median, hz.min, 100 * culled.stats.get("culled_share"),
        culled.stats.get("triangles_drawn"), hzb_equal ? "equal to" : "DIFFERENT FROM",
        v.median / hz.median, hc.median, v.median / hc.median);
  }

  if (!args.json.empty()) {
    const size_t faces = scene.face_count();
    nlohmann::ordered_json j;
    j["scene"] = what;
    j["threads"] = args.threads;
    j["gl_renderer"] = mesa.gl_renderer();
    j["results"] = {result_json(args, "zbuffer", faces, v, vsd_build_ms),
                    result_json(args, "llvmpipe", faces, m, mesa_build_ms)};
    j["ratio_llvmpipe_over_vsd"] = ratio;
    j["ratio_llvmpipe_draw_over_vsd"] = draw_ratio;
    j["agreement"] = agreement.fraction;
    j["depth_complexity"] = complexity;
    if (hzb) {
      j["results"].push_back(result_json(args, "hzb", faces, hz, hzb_build_ms));
      j["ratio_zbuffer_over_hzb"] = v.median / hz.median;
      j["ratio_zbuffer_over_hzb_without_coherence"] = v.median / hc.median;
      j["hzb_culled_share"] = culled.stats.get("culled_share");
      j["hzb_frame_equal"] = hzb_equal;
    }
    write_json(args.json, j);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vsd::bench::bench_main<Args>(
      "vsd_bench_mesa",
      "MESH [--width 1920] [--height 1080] [--frames 20] [--threads N] [--json OUT] [--fill] "
      "[--random-triangles N [--triangle-area A] [--front-to-back]] [--city N [--dense]] "
      "[--depth-only] "
      "[--hzb] [--png OUT] [--profile-frames N]",
      [&](Args& args) {
        args.frames = 20;
        args.mesh_optional = true;
        vsd::bench::parse_args(argc, argv, args,
                               {{{"--front-to-back", &args.front_to_back},
                                 {"--fill", &args.fill},
                                 {"--depth-only", &args.depth_only},
                                 {"--hzb", &args.hzb},
                                 {"--dense", &args.dense}},
                                {{"--random-triangles", &args.random, 1},
                                 {"--triangle-area", &args.area, 1},
                                 {"--city", &args.city, 1}}});
        if (int(!args.mesh.empty()) + int(args.random > 0) + int(args.city > 0) != 1) {
          throw vsd::Error("give a MESH, --random-triangles N or --city N (one of them)");
        }
      },
      run);
}
