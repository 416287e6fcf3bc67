// The occlusion-query API's throughput in the units game engines quote: occluder triangles
// rasterised per second and box queries answered per second, in kExact and kFast, on the
// small-triangle test's random triangles (bench_common's random_triangles, 50 pixels by default,
// as Masked Occlusion Culling's figures are quoted) at 1920 x 1080, or with --city N the
// generated city (bench/city.hpp) from the street and boxes on its ground (with --png PREFIX,
// each mode's buffer as a picture). The peer is that figure:
// MOC rasterises 14-23 M 50-pixel triangles a second on one thread of this machine (measured for
// issue 14); kFast's target is within 2x of it (ratio >= 0.5 against 14 M). Also kFast's false-
// visible rate: the share of the boxes kExact calls occluded that kFast calls visible.
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "city.hpp"
#include "vsd/occlusion.hpp"

namespace {

using vsd::Occlusion;
using vsd::OcclusionMode;

struct Args : vsd::bench::Args {
  int occluders = 500000, area = 50, queries = 1000000, city = 0;
  bool front_to_back = false;
};

constexpr double kMocTrianglesPerSecond = 14e6;  // the low end of MOC's 14-23 M/s here

// Boxes of 4 to 64 pixels across and 0.5 to 20 deep, anywhere in the random triangles' view.
std::vector<vsd::Bounds> random_boxes(const Args& args) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<vsd::Bounds> boxes(size_t(args.queries));
  for (vsd::Bounds& b : boxes) {
    const glm::dvec3 c(u(rng) * args.width, -u(rng) * args.height, -5 - 90 * u(rng));
    const glm::dvec3 half(2 + 30 * u(rng), 2 + 30 * u(rng), 0.25 + 10 * u(rng));
    b = {c - half, c + half};
  }
  return boxes;
}

// What a street holds: boxes 0.5 to 5 metres across and up to 4 high, anywhere on the ground.
std::vector<vsd::Bounds> city_boxes(const Args& args, const vsd::Bounds& city) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<vsd::Bounds> boxes(size_t(args.queries));
  for (vsd::Bounds& b : boxes) {
    const glm::dvec3 size(0.5 + 4.5 * u(rng), 0.5 + 3.5 * u(rng), 0.5 + 4.5 * u(rng));
    const glm::dvec3 at(city.min.x + u(rng) * (city.max.x - city.min.x), 0.0,
                        city.min.z + u(rng) * (city.max.z - city.min.z));
    b = {at, at + size};
  }
  return boxes;
}

int run(const Args& args) {
  vsd::View view;
  vsd::Scene scene;
  if (args.city > 0) {
    vsd::bench::CityLayout layout;
    layout.blocks = args.city;
    scene = vsd::bench::city(layout);
    view = vsd::bench::city_street_view(layout, args.width, args.height);
  } else {
    scene = vsd::bench::random_triangles(args.occluders, args.area, args.width, args.height,
                                         args.front_to_back, view);
  }
  const vsd::Mesh& mesh = scene.meshes[0];
  const std::vector<uint32_t> indices = mesh.triangle_indices();
  const size_t triangles = indices.size() / 3;
  const std::vector<vsd::Bounds> boxes =
      args.city > 0 ? city_boxes(args, scene.bounds()) : random_boxes(args);
  if (args.city > 0) {
    std::printf(
        "occlusion queries: the city of %dx%d blocks from the street, %zu occluder "
        "triangles, %d boxes on its ground, %dx%d, %d thread%s\n",
        args.city, args.city, triangles, args.queries, args.width, args.height, args.threads,
        args.threads == 1 ? "" : "s");
  } else {
    std::printf(
        "occlusion queries: %zu occluder triangles of %d pixels (%s), %d boxes, %dx%d, "
        "%d thread%s\n",
        triangles, args.area, args.front_to_back ? "front to back" : "back to front", args.queries,
        args.width, args.height, args.threads, args.threads == 1 ? "" : "s");
  }
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  std::vector<Occlusion> exact_answers;
  for (const OcclusionMode mode : {OcclusionMode::kExact, OcclusionMode::kFast}) {
    const char* name = mode == OcclusionMode::kExact ? "exact" : "fast";
    vsd::OcclusionCuller culler(view, mode, args.threads);
    std::vector<double> draw_ms, query_ms;
    std::vector<Occlusion> answers(boxes.size());
    for (int frame = 0; frame <= args.frames; ++frame) {  // frame 0 warms up
      culler.clear();
      const auto t0 = vsd::bench::Clock::now();
      culler.render_occluders(mesh.positions, indices);
      const double d = vsd::bench::ms_since(t0);
      const auto t1 = vsd::bench::Clock::now();
      culler.test_boxes(boxes, answers);
      const double q = vsd::bench::ms_since(t1);
      if (frame > 0) draw_ms.push_back(d), query_ms.push_back(q);
    }
    const vsd::OcclusionStats s = culler.stats();  // of the last frame
    const vsd::bench::Timing draw = vsd::bench::summarise(draw_ms),
                             query = vsd::bench::summarise(query_ms);
    const double tris_per_s = double(triangles) / (draw.median * 1e-3);
    const double queries_per_s = args.queries / (query.median * 1e-3);
    std::printf("  %-5s occluders %8.2f ms = %6.2f M triangles/s", name, draw.median,
                tris_per_s * 1e-6);
    if (mode == OcclusionMode::kFast && args.city == 0) {
      std::printf(" = %.2fx MOC's 14 M/s (target >= 0.5 on 1 thread)",
                  tris_per_s / kMocTrianglesPerSecond);
    }
    if (!args.png.empty()) culler.write_depth_png(args.png + "_" + name + ".png");
    std::printf(
        "\n        queries   %8.2f ms = %6.2f M boxes/s: %llu visible, %llu occluded, "
        "%llu view-culled, %llu rasterised\n",
        query.median, queries_per_s * 1e-6, (unsigned long long)s.visible,
        (unsigned long long)s.occluded, (unsigned long long)s.view_culled,
        (unsigned long long)s.queries_rasterized);
    nlohmann::ordered_json r;
    r["mode"] = name;
    r["occluder_ms_median"] = draw.median;
    r["occluder_ms_min"] = draw.min;
    r["occluder_triangles_per_s"] = tris_per_s;
    r["query_ms_median"] = query.median;
    r["queries_per_s"] = queries_per_s;
    r["visible"] = s.visible;
    r["occluded"] = s.occluded;
    r["view_culled"] = s.view_culled;
    if (mode == OcclusionMode::kExact) {
      exact_answers = answers;
    } else {
      size_t occluded = 0, false_visible = 0, wrong = 0;
      for (size_t i = 0; i < answers.size(); ++i) {
        occluded += exact_answers[i] == Occlusion::kOccluded;
        false_visible +=
            exact_answers[i] == Occlusion::kOccluded && answers[i] == Occlusion::kVisible;
        wrong += answers[i] == Occlusion::kOccluded && exact_answers[i] == Occlusion::kVisible;
      }
      const double rate = occluded ? double(false_visible) / double(occluded) : 0.0;
      std::printf(
          "        false visible: %zu of the %zu boxes exact calls occluded (%.1f%%); "
          "occluded where exact sees them: %zu\n",
          false_visible, occluded, 100 * rate, wrong);
      r["false_visible_rate"] = rate;
      r["moc_ratio"] = tris_per_s / kMocTrianglesPerSecond;
      if (wrong != 0) throw vsd::Error("kFast called visible boxes occluded");
    }
    results.push_back(r);
  }
  if (!args.json.empty()) {
    nlohmann::ordered_json j;
    j["occluders"] = triangles;
    j["city"] = args.city;
    j["triangle_area"] = args.area;
    j["queries"] = args.queries;
    j["threads"] = args.threads;
    j["results"] = results;
    vsd::bench::write_json(args.json, j);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vsd::bench::bench_main<Args>(
      "vsd_bench_occlusion",
      "[--occluders 500000] [--triangle-area 50] [--front-to-back] [--city N] "
      "[--queries 1000000] [--width 1920] [--height 1080] [--frames 10] [--threads N] "
      "[--json OUT] [--png PREFIX]",
      [&](Args& args) {
        args.mesh_optional = true;
        vsd::bench::parse_args(argc, argv, args,
                               {{{"--front-to-back", &args.front_to_back}},
                                {{"--occluders", &args.occluders, 1},
                                 {"--triangle-area", &args.area, 1},
                                 {"--queries", &args.queries, 1},
                                 {"--city", &args.city, 1}}});
        if (!args.mesh.empty()) throw vsd::Error("takes no MESH (its occluders are generated)");
      },
      run);
}
