#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "commands.hpp"
#include "messages.hpp"
#include "outputs.hpp"
#include "progress.hpp"
#include "view_flags.hpp"
#include "vsd/vsd.hpp"

namespace vsd::cli {

namespace {

struct RenderFlags {
  std::string scene, algo = "zbuffer", out = "vsd.png", ids, depth, svg, visible_polygons, stats,
                     explain;
  std::string color = "lambert";
  int explain_row = -1;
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
  print_message("note", std::to_string(count) + " degenerate face" + (count == 1 ? "" : "s") +
                            " (zero area) kept; they cover no pixel");
}

// Transparent materials are drawn opaque by an algorithm that does not composite: say so once.
void report_transparency(const Scene& scene, const AlgorithmInfo& info, Progress& progress) {
  if (info.capabilities.transparency) return;
  const auto count = std::count_if(scene.materials.begin(), scene.materials.end(),
                                   [](const Material& m) { return m.opacity < 1.0f; });
  if (count == 0) return;
  progress.done();
  print_message("note", std::to_string(count) + " material" + (count == 1 ? "" : "s") +
                            " with opacity < 1; " + info.name + " draws every face opaque");
}

// A rasteriser's depth format that cannot separate depths 0.1% apart between near and far gives
// z-fighting: say so once, with the formats that would do.
void report_depth_precision(const Frame& frame, const View& view, const RenderOptions& options,
                            const AlgorithmInfo& info, Progress& progress) {
  if (frame.stats.get("depth_precision_low") == 0) return;
  std::string better;
  for (DepthFormat d : info.capabilities.depth_formats) {
    if (depth_resolution(d, view.camera) <= kDepthResolutionLimit) {
      better += (better.empty() ? "" : " or ") + std::string(depth_format_name(d));
    }
  }
  progress.done();
  char text[200];
  std::snprintf(text, sizeof text,
                "near %g and far %g exceed the precision of depth format %s (it separates depths "
                "%.2g%% apart, 0.1%% wanted): z-fighting likely; ",
                view.camera.near, view.camera.far,
                std::string(depth_format_name(options.depth_format)).c_str(),
                100 * depth_resolution(options.depth_format, view.camera));
  print_message("warning",
                text + (better.empty() ? std::string("no depth format would do: raise near")
                                       : "--depth-format " + better + " would do"));
}

// A picture with no face in it is rarely what was meant: say so, and why when the algorithm's
// statistics tell (the z-buffer's do; others report what they can).
void report_empty_picture(bool any_face, const Frame& frame, const Scene& scene,
                          const RenderFlags& f, Progress& progress) {
  if (any_face) return;
  const Stats& s = frame.stats;
  const double culled = s.get("faces_culled");
  const std::string cull = "culled (--cull " + f.view.cull + ")";
  std::string why = "no face covers a pixel centre";
  if (scene.face_count() == 0) {
    why = "the scene has no faces";
  } else if (culled > 0 && culled + s.get("faces_degenerate") >= double(scene.face_count())) {
    why = "every face is " + cull;
  } else if (s.has("triangles_rasterized") && s.get("triangles_rasterized") == 0) {
    why = s.get("triangles_degenerate") > 0
              ? "the faces in view are seen edge-on or too small to cover a pixel centre"
              : std::string("every face is ") + (culled > 0 ? cull + " or " : "") +
                    "outside the view (see --eye, --target, --near, --far)";
  }
  progress.done();
  print_message("warning", "nothing is in view: " + why);
}

// A face id >= 0 anywhere, or a finite depth (a depth-only frame, zbuffer's output=depth, has no
// face ids).
bool anything_seen(std::span<const int32_t> ids, std::span<const float> depth) {
  return std::any_of(ids.begin(), ids.end(), [](int32_t id) { return id >= 0; }) ||
         std::any_of(depth.begin(), depth.end(), [](float d) { return std::isfinite(d); });
}

// The pictures (--out, --ids, --depth), written row by row whether the frame streams or not.
// Opened before rendering, so a bad path fails before the long work; a render that fails removes
// them (files, not standard output or devices), so no half-written picture looks whole.
class RowOutputs {
 public:
  RowOutputs(const RenderFlags& f, int width, int height) {
    for (const std::string* p : {&f.out, &f.ids, &f.depth}) {
      if (!p->empty()) names_ += (names_.empty() ? "" : ", ") + *p;
    }
    // Opaque: shading gives alpha 255, and so does the ray tracer's own colour.
    if (!f.out.empty()) png_.emplace(f.out, width, height), color_.resize(size_t(width));
    if (!f.ids.empty()) ids_.emplace(f.ids, width, height, NpyWriter::Type::kInt32);
    if (!f.depth.empty()) depth_.emplace(f.depth, width, height, NpyWriter::Type::kFloat32);
  }
  bool png() const { return png_.has_value(); }
  const std::string& names() const { return names_; }  // "vsd.png, ids.npy"
  // A buffer for the row's colour (the PNG's width).
  std::span<Rgba8> color() { return color_; }
  void write(const FrameRow& row, std::span<const Rgba8> color) {
    if (png_) png_->write_row(color);
    if (ids_) ids_->write_row(row.face);
    if (depth_) depth_->write_row(row.depth);
  }
  void finish() {
    if (png_) png_->finish();
    if (ids_) ids_->finish();
    if (depth_) depth_->finish();
  }

 private:
  std::optional<PngWriter> png_;
  std::optional<NpyWriter> ids_, depth_;
  std::vector<Rgba8> color_;
  std::string names_;
};

void run_render(const RenderFlags& f, Progress& progress) {
  // Everything that can be refused is refused before the (possibly long) load.
  check_outputs({{"--out", f.out, ".png", "PNG"},
                 {"--ids", f.ids, ".npy", "NumPy .npy"},
                 {"--depth", f.depth, ".npy", "NumPy .npy"},
                 {"--svg", f.svg, ".svg", "SVG"},
                 {"--visible-polygons", f.visible_polygons, ".json", "JSON"},
                 {"--stats", f.stats, ".json", "JSON"}});
  std::unique_ptr<Algorithm> algo = make_algorithm(f.algo);
  RenderOptions options = f.view.options();
  options.explain_dir = f.explain;
  options.explain_row = f.explain_row;
  options.pixel_counts = !f.stats.empty();
  if (f.explain_row >= f.view.height) {
    throw Error("--explain-row " + std::to_string(f.explain_row) + ": the picture has rows 0.." +
                std::to_string(f.view.height - 1));
  }
  options.vector_output = !f.svg.empty() || !f.visible_polygons.empty();
  check_options(algo->info(), options);
  const ShadeMode mode = f.color == "ids"     ? ShadeMode::kFaceIds
                         : f.color == "depth" ? ShadeMode::kDepth
                                              : ShadeMode::kLambert;
  // Rows go to the files as the algorithm finishes them when each row can be coloured alone
  // (depth colouring needs the frame's depth range) and nothing needs the whole frame (vector
  // output; the ray tracer colouring the picture itself).
  const bool stream = algo->info().capabilities.streaming_rows && mode != ShadeMode::kDepth &&
                      !options.vector_output && options.samples == 1 && options.max_depth == 0;
  check_frame_size(algo->info(), f.view.width, f.view.height, available_memory(), stream);
  progress.update(f.scene.empty() ? "building the default scene" : "loading " + f.scene);
  const Scene scene = f.view.load_scene_or_default(f.scene);
  report_degenerate_faces(scene, progress);
  report_transparency(scene, algo->info(), progress);
  const View view = f.view.view(scene);
  progress.update("building " + f.algo);
  algo->build(scene);
  // After the load and build, so a bad scene leaves an earlier picture of the same name alone.
  RowOutputs outputs(f, view.width, view.height);
  const std::string rendering =
      "rendering " + std::to_string(view.width) + "x" + std::to_string(view.height);
  progress.update(rendering);
  options.progress = [&](int done, int total) {
    progress.update(rendering + ", rows", done, total);
  };
  std::optional<RowShader> shader;
  bool seen = false;  // anything_seen anywhere
  if (stream) {
    if (outputs.png()) shader.emplace(scene, view, mode);
    options.rows = [&](const FrameRow& row) {
      seen = seen || anything_seen(row.face, row.depth);
      if (shader) shader->shade(row, outputs.color());
      outputs.write(row, outputs.color());
    };
  }
  Frame frame = algo->render(view, options);
  report_depth_precision(frame, view, options, algo->info(), progress);
  if (!stream) seen = anything_seen(frame.face, frame.depth);
  report_empty_picture(seen, frame, scene, f, progress);
  if (!stream) {
    progress.update("shading");
    // A ray-traced frame comes with its colour; depth colouring needs the whole frame's range;
    // the others are coloured a row at a time as they are written.
    const bool own_color = mode == ShadeMode::kLambert && !frame.color.empty();
    if (outputs.png() && mode == ShadeMode::kDepth) {
      shade(frame, scene, view, mode);
    } else if (outputs.png() && !own_color) {
      shader.emplace(scene, view, mode);
    }
    progress.update("writing " + outputs.names());
    const size_t width = size_t(frame.width);
    for (int y = 0; y < frame.height; ++y) {
      const size_t start = size_t(y) * width;
      const FrameRow row{y, std::span(frame.face).subspan(start, width),
                         std::span(frame.depth).subspan(start, width)};
      std::span<const Rgba8> color = outputs.color();
      if (shader) {
        shader->shade(row, outputs.color());
      } else if (outputs.png()) {
        color = std::span(frame.color).subspan(start, width);
      }
      outputs.write(row, color);
    }
  }
  outputs.finish();
  const auto write = [&](const std::string& path, auto&& writer) {
    if (path.empty()) return;
    progress.update("writing " + path);
    writer(path);
  };
  write(f.stats, [&](const std::string& p) { write_stats_json(p, frame, f.algo); });
  write(f.svg, [&](const std::string& p) { write_svg(p, frame, flat_colors(scene, view)); });
  write(f.visible_polygons, [&](const std::string& p) { write_visible_polygons_json(p, frame); });
}

}  // namespace

void add_render(CLI::App& app) {
  auto flags = std::make_shared<RenderFlags>();
  auto* cmd =
      app.add_subcommand("render", "render a scene (or the built-in default scene) to a picture");
  cmd->add_option("scene", flags->scene, "a mesh file (OBJ, OFF, PLY, STL, glTF) or a scene JSON");
  cmd->add_option("--algo", flags->algo, "algorithm (see vsd algos)")->capture_default_str();
  cmd->add_option("--out", flags->out, "colour picture (PNG; - for standard output)")
      ->capture_default_str();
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
  cmd->add_option("--explain-row", flags->explain_row,
                  "the row a scan-line explain describes (default: the middle one)")
      ->check(whole_number(0, std::numeric_limits<int>::max()));
  flags->view.add_to(*cmd);
  cmd->callback([flags] {
    Progress progress;
    progress.run([&] { run_render(*flags, progress); });
  });
}

}  // namespace vsd::cli
