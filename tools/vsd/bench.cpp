#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "outputs.hpp"
#include "progress.hpp"
#include "view_flags.hpp"
#include "vsd/vsd.hpp"

namespace vsd::cli {

namespace {

struct BenchFlags {
  std::string scene, algos = "zbuffer", json;
  int frames = 10, warmup = 2;
  bool move_dynamic = false;
  ViewFlags view;
};

// The scene with its dynamic objects turned by `degrees` about the vertical axis through the
// scene's centre (the --move-dynamic animation).
Scene turned(const Scene& scene, double degrees) {
  Scene out = scene;
  const Bounds b = scene.bounds();
  const glm::dvec3 c = b.empty() ? glm::dvec3(0.0) : (b.min + b.max) * 0.5;
  const glm::dmat4 turn = glm::translate(
      glm::rotate(glm::translate(glm::dmat4(1.0), c), glm::radians(degrees), glm::dvec3(0, 1, 0)),
      -c);
  for (Object& o : out.objects) {
    if (o.dynamic) o.transform = glm::mat4(turn * glm::dmat4(o.transform));
  }
  return out;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void run_bench(const BenchFlags& f, Progress& progress) {
  check_outputs({{"--json", f.json, ".json", "JSON"}});
  const RenderOptions options = f.view.options();
  std::vector<std::string> names;
  std::stringstream list(f.algos);
  for (std::string name; std::getline(list, name, ',');) names.push_back(name);
  std::vector<std::unique_ptr<Algorithm>> algos;
  for (const std::string& name : names) {  // fail before loading and timing
    algos.push_back(make_algorithm(name));
    check_options(algos.back()->info(), options);
    check_frame_size(algos.back()->info(), f.view.width, f.view.height);
  }
  progress.update(f.scene.empty() ? "building the default scene" : "loading " + f.scene);
  const Scene scene = f.view.load_scene_or_default(f.scene);
  for (const auto& a : algos) check_scene(a->info(), scene);
  const View view = f.view.view(scene);
  if (f.move_dynamic && std::none_of(scene.objects.begin(), scene.objects.end(),
                                     [](const Object& o) { return o.dynamic; })) {
    throw Error(
        "--move-dynamic: " + (f.scene.empty() ? std::string("the built-in scene") : f.scene) +
        " has no dynamic objects (mark them \"dynamic\": true in a scene JSON)");
  }
  // The animation's scenes, made before timing: frame i shows the dynamic objects turned by
  // 360 i / frames degrees.
  std::vector<Scene> moved;
  if (f.move_dynamic) {
    for (int i = 0; i < f.frames; ++i) moved.push_back(turned(scene, 360.0 * (i + 1) / f.frames));
  }

  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (size_t a = 0; a < algos.size(); ++a) {
    progress.update("building " + names[a]);
    const auto t_build = std::chrono::steady_clock::now();
    algos[a]->build(scene);
    const double build_ms = ms_since(t_build);
    Frame frame;
    for (int i = 0; i < f.warmup; ++i) {
      progress.update(names[a] + " warm-up", i + 1, f.warmup);
      algos[a]->render(view, options, frame);
    }
    std::vector<double> times, updates;
    for (int i = 0; i < f.frames; ++i) {
      progress.update(names[a], i + 1, f.frames);
      if (f.move_dynamic) {
        const auto t_update = std::chrono::steady_clock::now();
        algos[a]->update(moved[size_t(i)]);
        updates.push_back(ms_since(t_update));
      }
      const auto t0 = std::chrono::steady_clock::now();
      algos[a]->render(view, options, frame);
      times.push_back(ms_since(t0));
    }
    // The statistics, with those that count per pixel, from one more frame, untimed.
    RenderOptions with_counts = options;
    with_counts.pixel_counts = true;
    algos[a]->render(view, with_counts, frame);
    progress.done();
    const double median = median_of(times);
    const double min = *std::min_element(times.begin(), times.end());
    char update[64] = "";
    if (f.move_dynamic)
      std::snprintf(update, sizeof update, "  update %.3f ms", median_of(updates));
    // With the JSON on standard output, the summary goes to stderr.
    std::fprintf(
        f.json == "-" ? stderr : stdout,
        "%-10s %dx%d  %zu faces  median %.3f ms  min %.3f ms  build %.1f ms%s  (%d frames)\n",
        names[a].c_str(), view.width, view.height, scene.face_count(), median, min, build_ms,
        update, f.frames);
    nlohmann::ordered_json r;
    r["algo"] = names[a];
    r["frame_ms_median"] = median;
    r["frame_ms_min"] = min;
    r["frames"] = f.frames;
    r["faces"] = scene.face_count();
    r["width"] = view.width;
    r["height"] = view.height;
    r["build_ms"] = build_ms;
    if (f.move_dynamic) r["update_ms_median"] = median_of(updates);
    nlohmann::ordered_json stats;
    for (const auto& [k, v] : frame.stats.entries()) stats[k] = v;
    r["stats"] = stats;
    results.push_back(r);
  }
  if (!f.json.empty()) {
    progress.update("writing " + f.json);
    write_text_file(f.json, nlohmann::ordered_json{{"results", results}}.dump(2) + "\n");
  }
}

}  // namespace

void add_bench(CLI::App& app) {
  auto flags = std::make_shared<BenchFlags>();
  auto* cmd = app.add_subcommand("bench", "time rendering (not loading or building) after warm-up");
  cmd->add_option("scene", flags->scene, "a mesh file or scene JSON (default: the built-in scene)");
  cmd->add_option("--algo", flags->algos, "algorithms, comma-separated")->capture_default_str();
  cmd->add_option("--frames", flags->frames, "timed frames per algorithm")
      ->check(whole_number(1, std::numeric_limits<int>::max()))
      ->capture_default_str();
  cmd->add_option("--warmup", flags->warmup, "untimed frames first")
      ->check(whole_number(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  cmd->add_flag("--move-dynamic", flags->move_dynamic,
                "turn the scene's dynamic objects a little before each timed frame (a full turn "
                "over --frames) and time the update apart (update_ms_median)");
  cmd->add_option("--json", flags->json, "write the results as JSON (- for standard output)");
  flags->view.add_to(*cmd);
  cmd->callback([flags] {
    Progress progress;
    progress.run([&] { run_bench(*flags, progress); });
  });
}

}  // namespace vsd::cli
