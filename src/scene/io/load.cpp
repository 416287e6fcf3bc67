// load_scene / load_mesh: pick the reader by file extension, then count degenerate faces.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/polygon.hpp"
#include "scene/io/loaders.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace io {

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

File open_for_reading(const std::string& path) {
  std::error_code ec;
  // fopen opens a directory without complaint; reading it fails later with a vaguer message.
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(path + ": cannot open: " + std::strerror(EISDIR));
  }
  File f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw Error(path + ": cannot open: " + std::strerror(errno));
  return f;
}

}  // namespace

void check_readable(const std::string& path) { open_for_reading(path); }

std::string read_file(const std::string& path) {
  const File f = open_for_reading(path);
  // One read into a buffer of the file's size, then on to the end in case the size was unknown
  // (a pipe) or the file grew.
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  std::string text(ec ? 0 : static_cast<size_t>(size), '\0');
  text.resize(std::fread(text.data(), 1, text.size(), f.get()));
  char chunk[1 << 16];
  size_t n = 0;
  while (!std::ferror(f.get()) && (n = std::fread(chunk, 1, sizeof chunk, f.get())) > 0) {
    text.append(chunk, n);
  }
  if (std::ferror(f.get())) throw Error(path + ": cannot read: " + std::strerror(errno));
  return text;
}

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

Mesh load_mesh(const std::string& path, std::vector<Material>& materials) {
  Mesh mesh;
  switch (format_of(path)) {
    case Format::kOff:
      mesh = io::read_off(path, io::read_file(path));
      break;
    case Format::kObj:
      mesh = io::read_obj(path, io::read_file(path), materials);
      break;
    case Format::kPly:
      mesh = io::read_ply(path, io::read_file(path));
      break;
    case Format::kAssimp:
      mesh = io::read_with_assimp(path, materials);
      break;
    case Format::kJson:
      throw Error(path + ": is a scene JSON, not a mesh file");
  }
  if (mesh.face_count() == 0) throw Error(path + ": has no faces");
  io::count_degenerate_faces(mesh);
  return mesh;
}

Scene load_scene(const std::string& path) {
  Scene scene;
  if (format_of(path) == Format::kJson) {
    scene = io::read_scene_json(path, io::read_file(path));
  } else {
    scene.meshes.push_back(load_mesh(path, scene.materials));
    scene.objects.emplace_back();
  }
  validate(scene);
  return scene;
}

}  // namespace vsd
