// What the side-by-side benchmarks share: timing, medians and their command line
// (MESH [--width W] [--height H] [--frames N] [--threads N] [--json OUT] [--png OUT]
// [--profile-frames N] plus a program's own flags).
#pragma once

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "vsd/camera.hpp"
#include "vsd/error.hpp"
#include "vsd/scene.hpp"

namespace vsd::bench {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Timing {
  double median = 0, min = 0;
};

inline Timing summarise(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  const size_t n = ms.size();
  return {n % 2 == 1 ? ms[n / 2] : (ms[n / 2 - 1] + ms[n / 2]) * 0.5, ms.front()};
}

struct Args {
  std::string mesh, json, png;  // png: the first vsd frame, to see what was timed
  int width = 1920, height = 1080, frames = 10, threads = 0;
  // --profile-frames N: N more vsd frames alone after the race, untimed, so that a profiler
  // (perf record) sees vsd's frame rather than the set-up and the peer.
  int profile_frames = 0;
  bool mesh_optional = false;  // a program that can make its scene instead
};

// A program's own flags: switches (--name) and integers (--name N, at least `min`).
struct ExtraFlags {
  std::vector<std::pair<std::string, bool*>> switches;
  struct Int {
    std::string name;
    int* value;
    int min;
  };
  std::vector<Int> ints;
};

inline int parse_int(const std::string& flag, const char* text, int lo) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > 1 << 20) {
    throw Error(flag + ": expected an integer >= " + std::to_string(lo) + ", got '" + text + "'");
  }
  return static_cast<int>(v);
}

// Throws vsd::Error naming the bad flag. `args` holds the defaults on entry.
inline void parse_args(int argc, char** argv, Args& args, const ExtraFlags& extra = {}) {
  std::vector<ExtraFlags::Int> ints = extra.ints;
  ints.push_back({"--width", &args.width, 1});
  ints.push_back({"--height", &args.height, 1});
  ints.push_back({"--frames", &args.frames, 1});
  ints.push_back({"--threads", &args.threads, 1});
  ints.push_back({"--profile-frames", &args.profile_frames, 0});
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) {
      if (!args.mesh.empty()) throw Error("more than one MESH given ('" + arg + "')");
      args.mesh = arg;
      continue;
    }
    const auto sw = std::find_if(extra.switches.begin(), extra.switches.end(),
                                 [&](const auto& s) { return s.first == arg; });
    if (sw != extra.switches.end()) {
      *sw->second = true;
      continue;
    }
    if (i + 1 >= argc) throw Error(arg + ": missing value");
    const char* value = argv[++i];
    const auto in =
        std::find_if(ints.begin(), ints.end(), [&](const auto& f) { return f.name == arg; });
    if (in != ints.end()) {
      *in->value = parse_int(arg, value, in->min);
    } else if (arg == "--json") {
      args.json = value;
    } else if (arg == "--png") {
      args.png = value;
    } else {
      throw Error("unknown flag " + arg);
    }
  }
  if (args.mesh.empty() && !args.mesh_optional) throw Error("no MESH given");
  if (args.threads == 0)
    args.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// The small-triangle fill test: n triangles of about `area` pixels each (equilateral, turned at
// random) at random places and depths in a width x height orthographic view, listed front to back
// (nearest first: most fragments fail the depth test) or back to front (every fragment passes).
// World units are pixels: x right, y up, the eye at z = 10 looking down -z.
inline Scene random_triangles(int n, double area, int width, int height, bool front_to_back,
                              View& view, uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double radius = std::sqrt(4.0 * area / (3.0 * std::sqrt(3.0)));
  struct Tri {
    glm::dvec2 c;
    double turn, z;
  };
  std::vector<Tri> tris(static_cast<size_t>(n));
  for (Tri& t : tris)
    t = {{u(rng) * width, -u(rng) * height}, u(rng) * 6.283185307, -5 - 90 * u(rng)};
  std::sort(tris.begin(), tris.end(),
            [&](const Tri& a, const Tri& b) { return front_to_back ? a.z > b.z : a.z < b.z; });
  Mesh m;
  for (const Tri& t : tris) {
    const uint32_t first = uint32_t(m.positions.size());
    for (int k = 0; k < 3; ++k) {
      const double a = t.turn + k * 2.0943951024;  // counter-clockwise seen from the eye
      m.positions.emplace_back(float(t.c.x + radius * std::cos(a)),
                               float(t.c.y + radius * std::sin(a)), float(t.z));
    }
    m.add_face({first, first + 1, first + 2});
  }
  Scene s;
  s.meshes.push_back(std::move(m));
  Object o;
  o.mesh = 0;
  s.objects.push_back(o);
  view.width = width, view.height = height;
  view.camera = Camera{};
  view.camera.projection = Projection::kOrthographic;
  view.camera.eye = {width * 0.5, -height * 0.5, 10.0};
  view.camera.target = {width * 0.5, -height * 0.5, 0.0};
  view.camera.up = {0, 1, 0};
  view.camera.ortho = height * 0.5;
  view.camera.near = 1.0;
  view.camera.far = 200.0;
  return s;
}

// The close view of the benches: `bounds` seen from 0.55 of frame_bounds' distance, so that
// their bounding sphere's height about fills the picture. Near and far are fitted again from the
// new eye: frame_bounds' own hug the bounds from its farther eye, and kept they cut the front of
// the mesh away (the close views measured a mesh cut open until they were fitted).
inline View close_view(const Bounds& bounds, int width, int height) {
  View view;
  view.width = width, view.height = height;
  Camera& c = view.camera;
  c = frame_bounds(bounds, static_cast<double>(width) / height);
  c.eye = c.target + (c.eye - c.target) * 0.55;
  const double dist = glm::length(c.eye - c.target), radius = bounds.radius() * 1.1;
  c.near = std::max(dist - radius, dist * 1e-3);
  c.far = dist + radius;
  return view;
}

// One side's entry in a benchmark's JSON "results" array.
inline nlohmann::ordered_json result_json(const Args& args, const char* algo, size_t faces,
                                          const Timing& t, double build_ms) {
  nlohmann::ordered_json r;
  r["algo"] = algo;
  r["frame_ms_median"] = t.median;
  r["frame_ms_min"] = t.min;
  r["frames"] = args.frames;
  r["faces"] = faces;
  r["width"] = args.width;
  r["height"] = args.height;
  r["build_ms"] = build_ms;
  return r;
}

// Writes the benchmark's JSON to `path`, or throws a one-line error naming it.
inline void write_json(const std::string& path, const nlohmann::ordered_json& j) {
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  out.close();
  if (!out) throw vsd::Error(path + ": cannot write: " + std::strerror(errno));
}

// A benchmark's main: parse(args) reads the flags (a bad one prints the usage, exit 2), then
// run(args) returns the exit status (an exception prints one line, exit 1).
template <class A, class Parse, class Run>
int bench_main(const char* program, const char* usage, Parse parse, Run run) {
  A args;
  try {
    parse(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\nusage: %s %s\n", program, e.what(), program, usage);
    return 2;
  }
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace vsd::bench
