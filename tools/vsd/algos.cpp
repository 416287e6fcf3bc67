#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"

namespace vsd::cli {

namespace {

struct AlgosFlags {
  bool details = false;
  std::string json;
};

// What the algorithm draws and honours beyond polygon meshes and the common options.
std::string features(const Capabilities& c) {
  std::string s;
  const auto add = [&](bool has, const char* what) {
    if (has) s += (s.empty() ? "" : ", ") + std::string(what);
  };
  add(c.spheres, "spheres");
  add(c.planes, "infinite planes");
  add(c.csg, "CSG");
  add(c.supersampling, "--samples");
  add(c.ray_tracing, "--max-depth");
  add(c.vector_output, "--svg, --visible-polygons");
  add(c.transparency, "transparency");
  add(c.streaming_rows, "streams rows");
  return s.empty() ? "polygon meshes only" : "polygon meshes, " + s;
}

void print_details(const AlgorithmInfo& a) {
  const Capabilities& c = a.capabilities;
  std::printf("%s\n  %s\n  draws and takes: %s\n", a.name.c_str(), a.description.c_str(),
              features(c).c_str());
  std::string formats;
  for (DepthFormat f : c.depth_formats) {
    formats += (formats.empty() ? "" : ", ") + std::string(depth_format_name(f));
  }
  std::printf("  --depth-format: %s\n",
              formats.empty() ? "none (no depth buffer: depth is exact)" : formats.c_str());
  for (const AlgorithmOption& o : c.options) {
    std::string choices;
    for (const std::string& v : o.choices) choices += (choices.empty() ? "" : "|") + v;
    std::printf("  --option %s=%s (default %s): %s\n", o.name.c_str(), choices.c_str(),
                o.default_value.c_str(), o.description.c_str());
  }
}

nlohmann::ordered_json to_json(const AlgorithmInfo& a) {
  const Capabilities& c = a.capabilities;
  nlohmann::ordered_json j;
  j["name"] = a.name;
  j["description"] = a.description;
  nlohmann::ordered_json caps;
  caps["spheres"] = c.spheres;
  caps["planes"] = c.planes;
  caps["csg"] = c.csg;
  caps["depth_formats"] = nlohmann::ordered_json::array();
  for (DepthFormat f : c.depth_formats) caps["depth_formats"].push_back(depth_format_name(f));
  caps["supersampling"] = c.supersampling;
  caps["ray_tracing"] = c.ray_tracing;
  caps["vector_output"] = c.vector_output;
  caps["transparency"] = c.transparency;
  caps["streaming_rows"] = c.streaming_rows;
  caps["options"] = nlohmann::ordered_json::array();
  for (const AlgorithmOption& o : c.options) {
    caps["options"].push_back({{"name", o.name},
                               {"description", o.description},
                               {"choices", o.choices},
                               {"default", o.default_value}});
  }
  j["capabilities"] = caps;
  return j;
}

void run_algos(const AlgosFlags& f) {
  for (const AlgorithmInfo& a : algorithms()) {
    if (f.details) {
      print_details(a);
    } else {
      std::printf("%-10s %s\n", a.name.c_str(), a.description.c_str());
    }
  }
  if (f.json.empty()) return;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const AlgorithmInfo& a : algorithms()) list.push_back(to_json(a));
  std::ofstream out(f.json);
  out << nlohmann::ordered_json{{"algorithms", list}}.dump(2) << "\n";
  out.flush();
  if (!out) throw Error(f.json + ": cannot write");
}

}  // namespace

void add_algos(CLI::App& app) {
  auto flags = std::make_shared<AlgosFlags>();
  auto* cmd =
      app.add_subcommand("algos", "list the algorithms, one per line, with a short description");
  cmd->add_flag("--details", flags->details,
                "what each draws, its depth formats and its own options (--option NAME=VALUE)");
  cmd->add_option("--json", flags->json, "write every algorithm's capabilities as JSON");
  cmd->callback([flags] { run_algos(*flags); });
}

}  // namespace vsd::cli
