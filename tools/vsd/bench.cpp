#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "progress.hpp"
#include "view_flags.hpp"
#include "vsd/vsd.hpp"

namespace vsd::cli {

namespace {

struct BenchFlags {
  std::string scene, algos = "zbuffer", json;
  int frames = 10, warmup = 2;
  ViewFlags view;
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void run_bench(const BenchFlags& f) {
  Progress progress;
  const RenderOptions options = f.view.options();
  std::vector<std::string> names;
  std::stringstream list(f.algos);
  for (std::string name; std::getline(list, name, ',');) names.push_back(name);
  std::vector<std::unique_ptr<Algorithm>> algos;
  for (const std::string& name : names) {  // fail before loading and timing
    algos.push_back(make_algorithm(name));
    check_options(algos.back()->info(), options);
  }
  progress.update("loading " + f.scene);
  const Scene scene = f.view.load_scene_or_default(f.scene);
  for (const auto& a : algos) check_scene(a->info(), scene);
  const View view = f.view.view(scene);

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
    std::vector<double> times;
    for (int i = 0; i < f.frames; ++i) {
      progress.update(names[a], i + 1, f.frames);
      const auto t0 = std::chrono::steady_clock::now();
      algos[a]->render(view, options, frame);
      times.push_back(ms_since(t0));
    }
    progress.done();
    std::sort(times.begin(), times.end());
    const double median = times.size() % 2
                              ? times[times.size() / 2]
                              : 0.5 * (times[times.size() / 2 - 1] + times[times.size() / 2]);
    std::printf("%-10s %dx%d  %zu faces  median %.3f ms  min %.3f ms  build %.1f ms  (%d frames)\n",
                names[a].c_str(), view.width, view.height, scene.face_count(), median,
                times.front(), build_ms, f.frames);
    nlohmann::ordered_json r;
    r["algo"] = names[a];
    r["frame_ms_median"] = median;
    r["frame_ms_min"] = times.front();
    r["frames"] = f.frames;
    r["faces"] = scene.face_count();
    r["width"] = view.width;
    r["height"] = view.height;
    r["build_ms"] = build_ms;
    nlohmann::ordered_json stats;
    for (const auto& [k, v] : frame.stats.entries()) stats[k] = v;
    r["stats"] = stats;
    results.push_back(r);
  }
  if (!f.json.empty()) {
    std::ofstream out(f.json);
    out << nlohmann::ordered_json{{"results", results}}.dump(2) << "\n";
    if (!out) throw Error(f.json + ": cannot write");
  }
}

}  // namespace

void add_bench(CLI::App& app) {
  auto flags = std::make_shared<BenchFlags>();
  auto* cmd = app.add_subcommand("bench", "time rendering (not loading or building) after warm-up");
  cmd->add_option("scene", flags->scene, "a mesh file or scene JSON (default: the built-in scene)");
  cmd->add_option("--algo", flags->algos, "algorithms, comma-separated")->capture_default_str();
  cmd->add_option("--frames", flags->frames, "timed frames per algorithm")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--warmup", flags->warmup, "untimed frames first")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--json", flags->json, "write the results as JSON");
  flags->view.add_to(*cmd);
  cmd->callback([flags] { run_bench(*flags); });
}

}  // namespace vsd::cli
