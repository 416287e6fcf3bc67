// load_scene / load_mesh: pick the reader by file extension, read through the load's FileAccess,
// then count degenerate faces.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/polygon.hpp"
#include "scene/io/loaders.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace io {

void count_degenerate_faces(Mesh& mesh) {
  std::vector<glm::dvec3> corners;
  std::vector<uint32_t> sorted;
  mesh.degenerate_faces = 0;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const auto first = mesh.indices.begin() + mesh.face_offsets[f];
    const auto last = mesh.indices.begin() + mesh.face_offsets[f + 1];
    sorted.assign(first, last);
    std::sort(sorted.begin(), sorted.end());
    bool degenerate = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
    if (!degenerate) {
      corners.clear();
      double extent = 0;
      for (auto i = first; i != last; ++i) {
        corners.emplace_back(mesh.positions[*i]);
        extent = std::max(extent, glm::length(corners.back() - corners.front()));
      }
      // Relative to the face's size: rounding leaves a collinear face a normal of about 1e-16.
      degenerate = glm::length(newell_normal(corners)) <= 1e-12 * extent * extent;
    }
    mesh.degenerate_faces += degenerate;
  }
}

}  // namespace io

namespace {

enum class Format { kOff, kObj, kPly, kAssimp, kJson };

Format format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".off") return Format::kOff;
  if (ext == ".obj") return Format::kObj;
  if (ext == ".ply") return Format::kPly;
  if (ext == ".stl" || ext == ".gltf" || ext == ".glb") return Format::kAssimp;
  if (ext == ".json") return Format::kJson;
  throw Error(path + ": unknown format " + (ext.empty() ? "(no extension)" : "'" + ext + "'") +
              " (known: .obj .off .ply .stl .gltf .glb .json)");
}

}  // namespace

namespace io {

Mesh load_mesh(const std::string& path, std::vector<Material>& materials, const FileAccess& files) {
  Mesh mesh;
  switch (format_of(path)) {
    case Format::kOff:
      mesh = read_off(path, files.read(path));
      break;
    case Format::kObj:
      mesh = read_obj(path, files.read(path), materials, files);
      break;
    case Format::kPly:
      mesh = read_ply(path, files.read(path));
      break;
    case Format::kAssimp:
      mesh = read_with_assimp(path, materials, files);
      break;
    case Format::kJson:
      throw Error(path + ": is a scene JSON, not a mesh file");
  }
  if (mesh.face_count() == 0) throw Error(path + ": has no faces");
  count_degenerate_faces(mesh);
  return mesh;
}

}  // namespace io

Mesh load_mesh(const std::string& path, std::vector<Material>& materials,
               const LoadOptions& options) {
  return io::load_mesh(path, materials, io::FileAccess(path, options));
}

Scene load_scene(const std::string& path, const LoadOptions& options) {
  const io::FileAccess files(path, options);
  Scene scene;
  if (format_of(path) == Format::kJson) {
    scene = io::read_scene_json(path, files.read(path), files);
  } else {
    scene.meshes.push_back(io::load_mesh(path, scene.materials, files));
    scene.objects.emplace_back();
  }
  if (scene.face_count() > options.max_faces) {
    throw Error(path + ": the scene has " + std::to_string(scene.face_count()) +
                " faces (every object's, shared meshes counted per object), over the limit of " +
                std::to_string(options.max_faces) + " (LoadOptions::max_faces)");
  }
  try {
    validate(scene);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return scene;
}

}  // namespace vsd
