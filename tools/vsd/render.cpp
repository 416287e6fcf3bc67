#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "progress.hpp"
#include "view_flags.hpp"
#include "vsd/vsd.hpp"

namespace vsd::cli {

namespace {

struct RenderFlags {
  std::string scene, algo = "zbuffer", out = "vsd.png", ids, depth, svg, visible_polygons, stats,
                     explain;
  std::string color = "lambert";
  ViewFlags view;
};

// Degenerate faces are kept (they keep their ids) but cover nothing: say so once, not silently.
void report_degenerate_faces(const Scene& scene, Progress& progress) {
  size_t count = 0;
  for (const Object& o : scene.objects) {
    if (o.kind == Object::Kind::kMesh) count += scene.meshes[o.mesh].degenerate_faces;
  }
  if (count == 0) return;
  progress.done();
  std::fprintf(stderr, "vsd: note: %zu degenerate face%s (zero area) kept; they cover no pixel\n",
               count, count == 1 ? "" : "s");
}

// Transparent materials are drawn opaque by an algorithm that does not composite: say so once.
void report_transparency(const Scene& scene, const AlgorithmInfo& info, Progress& progress) {
  if (info.capabilities.transparency) return;
  const auto count = std::count_if(scene.materials.begin(), scene.materials.end(),
                                   [](const Material& m) { return m.opacity < 1.0f; });
  if (count == 0) return;
  progress.done();
  std::fprintf(stderr, "vsd: note: %td material%s with opacity < 1; %s draws every face opaque\n",
               count, count == 1 ? "" : "s", info.name.c_str());
}

void run_render(const RenderFlags& f) {
  Progress progress;
  std::unique_ptr<Algorithm> algo = make_algorithm(f.algo);
  RenderOptions options = f.view.options();
  options.explain_dir = f.explain;
  options.vector_output = !f.svg.empty() || !f.visible_polygons.empty();
  check_options(algo->info(), options);  // before the (possibly long) load
  progress.update(f.scene.empty() ? "building the default scene" : "loading " + f.scene);
  const Scene scene = f.view.load_scene_or_default(f.scene);
  report_degenerate_faces(scene, progress);
  report_transparency(scene, algo->info(), progress);
  const View view = f.view.view(scene);
  progress.update("building " + f.algo);
  algo->build(scene);
  const std::string rendering =
      "rendering " + std::to_string(view.width) + "x" + std::to_string(view.height);
  progress.update(rendering);
  options.progress = [&](int done, int total) {
    progress.update(rendering + ", rows", done, total);
  };
  Frame frame = algo->render(view, options);
  progress.update("writing");
  const ShadeMode mode = f.color == "ids"     ? ShadeMode::kFaceIds
                         : f.color == "depth" ? ShadeMode::kDepth
                                              : ShadeMode::kLambert;
  // A ray-traced frame comes with its colour.
  if (mode != ShadeMode::kLambert || frame.color.empty()) shade(frame, scene, view, mode);
  write_png(f.out, frame);
  if (!f.ids.empty()) write_ids_npy(f.ids, frame);
  if (!f.depth.empty()) write_depth_npy(f.depth, frame);
  if (!f.stats.empty()) write_stats_json(f.stats, frame, f.algo);
  if (!f.svg.empty()) write_svg(f.svg, frame, flat_colors(scene, view));
  if (!f.visible_polygons.empty()) write_visible_polygons_json(f.visible_polygons, frame);
}

}  // namespace

void add_render(CLI::App& app) {
  auto flags = std::make_shared<RenderFlags>();
  auto* cmd =
      app.add_subcommand("render", "render a scene (or the built-in default scene) to a picture");
  cmd->add_option("scene", flags->scene, "a mesh file (OBJ, OFF, PLY, STL, glTF) or a scene JSON");
  cmd->add_option("--algo", flags->algo, "algorithm (see vsd algos)")->capture_default_str();
  cmd->add_option("--out", flags->out, "colour picture (PNG)")->capture_default_str();
  cmd->add_option("--color", flags->color,
                  "colouring: lambert, ids (false colour per face) or depth")
      ->check(CLI::IsMember({"lambert", "ids", "depth"}))
      ->capture_default_str();
  cmd->add_option("--ids", flags->ids, "face ids as .npy (<i4, shape (H, W), -1 = background)");
  cmd->add_option("--depth", flags->depth,
                  "view-axis depth as .npy (<f4, shape (H, W), inf = background)");
  cmd->add_option("--svg", flags->svg, "vector output (algorithms with vector output only)");
  cmd->add_option("--visible-polygons", flags->visible_polygons,
                  "JSON: each face's exactly visible region as polygons, and its visible share");
  cmd->add_option("--stats", flags->stats, "statistics as JSON");
  cmd->add_option("--explain", flags->explain, "folder for pictures of the algorithm's inside");
  flags->view.add_to(*cmd);
  cmd->callback([flags] { run_render(*flags); });
}

}  // namespace vsd::cli
