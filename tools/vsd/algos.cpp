#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "outputs.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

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

void print_details(std::FILE* out, const AlgorithmInfo& a) {
  const Capabilities& c = a.capabilities;
  std::fprintf(out, "%s\n  %s\n  draws and takes: %s\n  memory: %llu bytes per pixel\n",
               a.name.c_str(), a.description.c_str(), features(c).c_str(),
               static_cast<unsigned long long>(c.bytes_per_pixel));
  std::string formats;
  for (DepthFormat f : c.depth_formats) {
    formats += (formats.empty() ? "" : ", ") + std::string(depth_format_name(f));
  }
  std::fprintf(out, "  --depth-format: %s\n",
               formats.empty() ? "none (no depth buffer: depth is exact)" : formats.c_str());
  for (const AlgorithmOption& o : c.options) {
    std::string choices;
    for (const std::string& v : o.choices) choices += (choices.empty() ? "" : "|") + v;
    std::fprintf(out, "  --option %s=%s (default %s): %s\n", o.name.c_str(), choices.c_str(),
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
  caps["bytes_per_pixel"] = c.bytes_per_pixel;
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
  check_outputs({{"--json", f.json, ".json", "JSON"}});
  // With the JSON on standard output, the list goes to stderr.
  std::FILE* list = f.json == "-" ? stderr : stdout;
  for (const AlgorithmInfo& a : algorithms()) {
    if (f.details) {
      print_details(list, a);
    } else {
      std::fprintf(list, "%-10s %s\n", a.name.c_str(), a.description.c_str());
    }
  }
  if (f.json.empty()) return;
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const AlgorithmInfo& a : algorithms()) all.push_back(to_json(a));
  write_text_file(f.json, nlohmann::ordered_json{{"algorithms", all}}.dump(2) + "\n");
}

}  // namespace

void add_algos(CLI::App& app) {
  auto flags = std::make_shared<AlgosFlags>();
  auto* cmd =
      app.add_subcommand("algos", "list the algorithms, one per line, with a short description");
  cmd->add_flag("--details", flags->details,
                "what each draws, its depth formats and its own options (--option NAME=VALUE)");
  cmd->add_option("--json", flags->json,
                  "write every algorithm's capabilities as JSON (- for standard output)");
  cmd->callback([flags] { run_algos(*flags); });
}

}  // namespace vsd::cli
