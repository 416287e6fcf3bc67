// What the side-by-side benchmarks share: timing, medians and their command line
// (MESH [--width W] [--height H] [--frames N] [--threads N] [--json OUT] plus a program's own
// flags).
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

#include <nlohmann/json.hpp>

#include "vsd/error.hpp"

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
  std::string mesh, json;
  int width = 1920, height = 1080, frames = 10, threads = 0;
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
    } else {
      throw Error("unknown flag " + arg);
    }
  }
  if (args.mesh.empty()) throw Error("no MESH given");
  if (args.threads == 0)
    args.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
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
