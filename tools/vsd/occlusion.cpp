// `vsd occlusion`: which objects of a scene are hidden from a view (vsd::OcclusionCuller). Every
// mesh object's faces are drawn as occluders, then each object is tested: its bounding box (as an
// engine culls), and in the exact mode its faces too. An object's own surface never hides it: what
// it shows of itself is as near as what it drew, and a tie is visible.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "outputs.hpp"
#include "progress.hpp"
#include "view_flags.hpp"
#include "vsd/vsd.hpp"

namespace vsd::cli {

namespace {

struct OcclusionFlags {
  std::string scene, mode = "exact", json, depth_png;
  ViewFlags view;
};

void run_occlusion(const OcclusionFlags& f, Progress& progress) {
  check_outputs({{"--json", f.json, ".json", "JSON"}, {"--depth-png", f.depth_png, ".png", "PNG"}});
  if (f.mode != "exact" && f.mode != "fast") {
    throw Error("--mode: expected exact or fast, got '" + f.mode + "'");
  }
  const OcclusionMode mode = f.mode == "exact" ? OcclusionMode::kExact : OcclusionMode::kFast;
  const RenderOptions options = f.view.options();
  progress.update(f.scene.empty() ? "building the default scene" : "loading " + f.scene);
  const Scene scene = f.view.load_scene_or_default(f.scene);
  const View view = f.view.view(scene);
  OcclusionCuller culler(view, mode, options.threads);
  std::vector<std::vector<uint32_t>> triangles(scene.objects.size());
  progress.update("drawing the occluders");
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (o.kind != Object::Kind::kMesh) continue;
    triangles[i] = scene.meshes[o.mesh].triangle_indices();
    culler.render_occluders(scene.meshes[o.mesh].positions, triangles[i], options.cull,
                            glm::dmat4(o.transform));
  }
  progress.update("testing the objects");
  nlohmann::ordered_json objects = nlohmann::ordered_json::array();
  std::FILE* out = f.json == "-" ? stderr : stdout;
  std::fprintf(out, "%-7s %-24s %8s  %-12s %s\n", "object", "name", "faces", "box",
               mode == OcclusionMode::kExact ? "faces" : "");
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    nlohmann::ordered_json j;
    j["object"] = i;
    if (o.kind != Object::Kind::kMesh) {
      j["skipped"] = "not a polygon mesh";
      objects.push_back(j);
      continue;
    }
    const Mesh& m = scene.meshes[o.mesh];
    const glm::dmat4 to_world(o.transform);
    const Occlusion box = culler.test_box(scene.bounds(o));
    j["name"] = m.name;
    j["faces"] = m.face_count();
    j["box"] = to_string(box);
    std::string faces;
    if (mode == OcclusionMode::kExact) {
      faces = to_string(culler.test_triangles(m.positions, triangles[i], options.cull, to_world));
      j["faces_answer"] = faces;
    }
    const std::string shown = m.name.substr(m.name.find_last_of('/') + 1);  // a file's own name
    std::fprintf(out, "%-7zu %-24.24s %8zu  %-12s %s\n", i, shown.c_str(), m.face_count(),
                 to_string(box), faces.c_str());
    objects.push_back(j);
  }
  const OcclusionStats s = culler.stats();
  std::fprintf(out,
               "%llu occluder triangles, %llu rasterised; %llu visible, %llu occluded, "
               "%llu view-culled\n",
               (unsigned long long)s.occluder_triangles,
               (unsigned long long)s.occluder_triangles_rasterized, (unsigned long long)s.visible,
               (unsigned long long)s.occluded, (unsigned long long)s.view_culled);
  if (!f.depth_png.empty()) {
    progress.update("writing " + f.depth_png);
    culler.write_depth_png(f.depth_png);
  }
  if (!f.json.empty()) {
    progress.update("writing " + f.json);
    nlohmann::ordered_json stats;
    stats["occluder_triangles"] = s.occluder_triangles;
    stats["occluder_triangles_culled"] = s.occluder_triangles_culled;
    stats["occluder_triangles_rejected"] = s.occluder_triangles_rejected;
    stats["occluder_triangles_clipped"] = s.occluder_triangles_clipped;
    stats["occluder_triangles_rasterized"] = s.occluder_triangles_rasterized;
    stats["queries"] = s.queries;
    stats["visible"] = s.visible;
    stats["occluded"] = s.occluded;
    stats["view_culled"] = s.view_culled;
    stats["queries_rasterized"] = s.queries_rasterized;
    write_text_file(f.json, nlohmann::ordered_json{{"mode", f.mode},
                                                   {"width", view.width},
                                                   {"height", view.height},
                                                   {"objects", objects},
                                                   {"stats", stats}}
                                    .dump(2) +
                                "\n");
  }
}

}  // namespace

void add_occlusion(CLI::App& app) {
  auto flags = std::make_shared<OcclusionFlags>();
  auto* cmd = app.add_subcommand(
      "occlusion", "which objects are hidden from the view: occlusion queries against the scene");
  cmd->add_option("scene", flags->scene, "a mesh file or scene JSON (default: the built-in scene)");
  cmd->add_option("--mode", flags->mode,
                  "exact (a depth per pixel, exact answers) or fast (masked 8x4 cells, "
                  "conservative)")
      ->capture_default_str();
  cmd->add_option("--json", flags->json, "write the answers as JSON (- for standard output)");
  cmd->add_option("--depth-png", flags->depth_png, "write the occlusion buffer as a picture");
  flags->view.add_to(*cmd);
  cmd->callback([flags] {
    Progress progress;
    progress.run([&] { run_occlusion(*flags, progress); });
  });
}

}  // namespace vsd::cli
