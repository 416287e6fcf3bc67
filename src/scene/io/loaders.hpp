// Internal to the scene loaders: one reader per format, and what they share.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "scene/io/files.hpp"
#include "vsd/scene.hpp"

namespace vsd::io {

// load_mesh, reading through `files` (a scene JSON's meshes are read under the scene's rules).
Mesh load_mesh(const std::string& path, std::vector<Material>& materials, const FileAccess& files);

// Strict readers of our own: assimp hid out-of-range indices, bad numbers and truncation in these
// formats (and hung on some broken PLY headers, crashed on deep glTF node graphs). Each takes the
// file's bytes, so a fuzz target is one call.
Mesh read_off(const std::string& path, std::string_view text);
// The OBJ's mtllib files are read through `files`.
Mesh read_obj(const std::string& path, std::string_view text, std::vector<Material>& materials,
              const FileAccess& files);
// An OBJ's material library `text` (read from `path`) into `out`, by material name: Kd r [g b] is
// the base colour; d [-halo] is the opacity, else 1 - Tr.
void read_mtl(const std::string& path, std::string_view text,
              std::unordered_map<std::string, Material>& out);
Mesh read_ply(const std::string& path, std::string_view text);
// Binary or ASCII STL, whichever the bytes are.
Mesh read_stl(const std::string& path, std::string_view bytes);
// glTF 2.0 JSON (.gltf) and its binary container (.glb): the default scene's meshes in node
// order, node transforms baked in; external buffers are read through `files`.
Mesh read_gltf(const std::string& path, std::string_view text, std::vector<Material>& materials,
               const FileAccess& files);
Mesh read_glb(const std::string& path, std::string_view bytes, std::vector<Material>& materials,
              const FileAccess& files);
// The scene's mesh files are read through `files`.
Scene read_scene_json(const std::string& path, std::string_view text, const FileAccess& files);

// Counts faces of (near) zero area or with a repeated corner into mesh.degenerate_faces.
void count_degenerate_faces(Mesh& mesh);

// Throws vsd::Error(prefix + reason) for the first structural problem in `mesh`: face offsets,
// faces with < 3 corners, indices out of range, non-finite positions, material indices >= count.
// Defined in src/scene/validate.cpp.
void validate_mesh(const Mesh& mesh, size_t material_count, const std::string& prefix);

// Why `mesh` does not bound a solid (a CSG leaf needs every edge used exactly twice, once in each
// direction): the first bad edge in face order, a zero-length edge, or no faces; "" when it does.
// Defined in src/scene/validate.cpp.
std::string closed_mesh_problem(const Mesh& mesh);

}  // namespace vsd::io
