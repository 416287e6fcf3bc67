// The fuzz targets, one line each in kTargets. A target calls a reader the way the loaders do
// (reader, then validation) on the bytes as the file's whole text.
#include "targets.hpp"

#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "scene/io/loaders.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/occlusion.hpp"

namespace vsd::fuzz {

namespace {

// A path in an empty folder of our own, the only one its FileAccess allows, so that what a file
// references (an OBJ's mtllib, a scene JSON's mesh files) finds nothing or is refused: a target
// reads only its bytes. Made once per process.
std::string scratch_path(const char* name) {
  struct Folder {
    std::filesystem::path path;
    Folder() {
      std::string templ = (std::filesystem::temp_directory_path() / "vsd-fuzz-XXXXXX").string();
      if (!mkdtemp(templ.data())) throw std::runtime_error("fuzz: cannot make a scratch folder");
      path = templ;
    }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder;
  return (folder.path / name).string();
}

// What load_scene does with a mesh file after its reader: no faces is an error, degenerate faces
// are counted, the scene is validated.
Scene scene_of(Mesh mesh, const std::string& path, Scene scene = {}) {
  if (mesh.face_count() == 0) throw Error(path + ": has no faces");
  io::count_degenerate_faces(mesh);
  scene.meshes.push_back(std::move(mesh));
  scene.objects.emplace_back();
  validate(scene);
  return scene;
}

void off(std::string_view bytes) { scene_of(io::read_off("fuzz.off", bytes), "fuzz.off"); }

void obj(std::string_view bytes) {
  static const std::string path = scratch_path("fuzz.obj");
  Scene scene;
  Mesh mesh = io::read_obj(path, bytes, scene.materials, io::FileAccess(path, {}));
  scene_of(std::move(mesh), path, std::move(scene));
}

void mtl(std::string_view bytes) {
  std::unordered_map<std::string, Material> library;
  io::read_mtl("fuzz.mtl", bytes, library);
}

void ply(std::string_view bytes) { scene_of(io::read_ply("fuzz.ply", bytes), "fuzz.ply"); }
void stl(std::string_view bytes) { scene_of(io::read_stl("fuzz.stl", bytes), "fuzz.stl"); }
// glTF buffers other than data: URIs find nothing in the empty folder.
template <Mesh (*read)(const std::string&, std::string_view, std::vector<Material>&,
                       const io::FileAccess&)>
void gltf_container(std::string_view bytes, const char* name) {
  static const std::string path = scratch_path(name);
  Scene scene;
  Mesh mesh = read(path, bytes, scene.materials, io::FileAccess(path, {}));
  scene_of(std::move(mesh), path, std::move(scene));
}
void gltf(std::string_view bytes) { gltf_container<io::read_gltf>(bytes, "fuzz.gltf"); }
void glb(std::string_view bytes) { gltf_container<io::read_glb>(bytes, "fuzz.glb"); }

void scene_json(std::string_view bytes) {
  static const std::string path = scratch_path("fuzz.json");
  validate(io::read_scene_json(path, bytes, io::FileAccess(path, {})));
}

// Geometry that breaks an algorithm is as bad as a file that breaks a reader: the bytes as an OFF
// mesh of at most 64 faces (the algorithms' cost grows with the faces, and a fuzz run needs many
// inputs a second), framed by the default camera and drawn 16 x 16 by every registered algorithm,
// with and without back-face culling.
void render(std::string_view bytes) {
  Mesh mesh = io::read_off("fuzz.off", bytes);
  if (mesh.face_count() > 64) throw Error("fuzz.off: more than 64 faces");
  const Scene scene = scene_of(std::move(mesh), "fuzz.off");
  View view;
  view.width = view.height = 16;
  view.camera = frame_bounds(scene.bounds(), 1.0);
  validate(view);
  RenderOptions options;
  options.threads = 1;
  for (const AlgorithmInfo& info : algorithms()) {
    const auto algorithm = make_algorithm(info.name);
    algorithm->build(scene);
    for (CullMode cull : {CullMode::kNone, CullMode::kBack}) {
      options.cull = cull;
      algorithm->render(view, options);
    }
  }
  // The occlusion queries on the same triangles: drawn as occluders, then asked of themselves,
  // of their bounds and of a rectangle.
  const Mesh& m = scene.meshes[0];
  const std::vector<uint32_t> triangles = m.triangle_indices();
  for (const OcclusionMode mode : {OcclusionMode::kExact, OcclusionMode::kFast}) {
    OcclusionCuller culler(view, mode, 1);
    culler.render_occluders(m.positions, triangles, CullMode::kBack);
    culler.test_triangles(m.positions, triangles);
    culler.test_box(scene.bounds());
    culler.test_rect(-1, -1, 8, 8, view.camera.near * 2);
    culler.depth();
  }
}

constexpr Target kTargets[] = {
    {"off", off}, {"obj", obj},       {"mtl", mtl},
    {"ply", ply}, {"stl", stl},       {"gltf", gltf},
    {"glb", glb}, {"render", render}, {"scene_json", scene_json},
};

}  // namespace

std::span<const Target> targets() { return kTargets; }

const Target* find_target(std::string_view name) {
  const auto it = std::find_if(std::begin(kTargets), std::end(kTargets),
                               [&](const Target& t) { return t.name == name; });
  return it == std::end(kTargets) ? nullptr : it;
}

void run_one(const Target& target, std::string_view bytes) {
  try {
    target.run(bytes);
  } catch (const Error&) {
    // A clear refusal is the right answer to a bad input.
  }
}

}  // namespace vsd::fuzz
