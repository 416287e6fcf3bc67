// STL, glTF and GLB through assimp, imported with no post-processing at all: no
// triangulation, no vertex joining, no sorting by primitive type. The file's meshes are walked in
// scene-graph order (depth first, children in order, each node's meshes in order) and concatenated
// into one Mesh with every node's transform baked into the positions, so face ids follow the file.
// A node whose transform mirrors (negative determinant) has its polygons' corner order reversed,
// keeping front faces counter-clockwise. A mesh used by several nodes is copied once per node.
// Points and lines are rejected, not dropped; indices and coordinates are checked here because
// assimp passes out-of-range indices and NaN straight through.
#include <assimp/material.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <unordered_map>

#include "scene/io/loaders.hpp"
#include "vsd/error.hpp"

namespace vsd::io {

namespace {

glm::dmat4 to_glm(const aiMatrix4x4& m) {
  // assimp is row-major with column vectors; glm is indexed [column][row].
  glm::dmat4 r;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) r[col][row] = m[static_cast<unsigned>(row)][col];
  }
  return r;
}

float to_float(double v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  return v > kMax ? kInf : v < -kMax ? -kInf : static_cast<float>(v);
}

Material to_material(const aiMaterial& m, unsigned index) {
  Material out;
  aiString name;
  if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0) {
    out.name = name.C_Str();
  } else {
    out.name = "material " + std::to_string(index);
  }
  aiColor4D c;
  if (m.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS ||
      m.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
    out.base_color = glm::vec3(c.r, c.g, c.b);
  }
  float opacity = 1.0f;
  if (m.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS) out.opacity = opacity;
  return out;
}

// assimp's message as one line of reasonable length (some quote the rest of the file).
std::string one_line(std::string s) {
  constexpr size_t kMax = 200;
  if (s.size() > kMax) s = s.substr(0, kMax) + "...";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace

Mesh read_with_assimp(const std::string& path, std::vector<Material>& materials,
                      const FileAccess& files) {
  // assimp reports a missing file in its own words; keep the message every loader gives.
  files.read(path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene || !scene->mRootNode) throw Error(path + ": " + one_line(importer.GetErrorString()));

  // STL has no materials: assimp invents a white one, which stands for the scene's default.
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool has_materials = ext == ".gltf" || ext == ".glb";
  std::unordered_map<unsigned, uint32_t> material_of;  // assimp index -> index in `materials`

  Mesh mesh;
  mesh.name = path;
  auto fail = [&](const std::string& reason) { throw Error(path + ": " + reason); };

  struct Pending {
    const aiNode* node;
    glm::dmat4 parent;
  };
  std::vector<Pending> stack{{scene->mRootNode, glm::dmat4(1.0)}};
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    const glm::dmat4 transform = parent * to_glm(node->mTransformation);
    const bool identity = transform == glm::dmat4(1.0);
    const bool mirrored = glm::determinant(transform) < 0;
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const aiMesh& m = *scene->mMeshes[node->mMeshes[k]];
      const size_t base = mesh.positions.size();
      for (unsigned v = 0; v < m.mNumVertices; ++v) {
        const aiVector3D& p = m.mVertices[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          fail("vertex " + std::to_string(base + v) + " has a non-finite coordinate (" +
               std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")");
        }
        const glm::dvec3 q = identity ? glm::dvec3(p.x, p.y, p.z)
                                      : glm::dvec3(transform * glm::dvec4(p.x, p.y, p.z, 1.0));
        mesh.positions.emplace_back(to_float(q.x), to_float(q.y), to_float(q.z));
      }
      uint32_t material = 0;
      if (has_materials && m.mMaterialIndex < scene->mNumMaterials) {
        const auto [it, inserted] =
            material_of.try_emplace(m.mMaterialIndex, static_cast<uint32_t>(materials.size()));
        if (inserted) {
          materials.push_back(to_material(*scene->mMaterials[m.mMaterialIndex], m.mMaterialIndex));
        }
        material = it->second;
      }
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        if (face.mNumIndices < 3) {
          fail("face " + std::to_string(mesh.face_count()) + " has " +
               std::to_string(face.mNumIndices) +
               " corners (points and lines are not supported; a face needs at least 3)");
        }
        for (unsigned c = 0; c < face.mNumIndices; ++c) {
          // Mirrored: corner 0 stays first, the rest run backwards.
          const unsigned i = face.mIndices[mirrored && c > 0 ? face.mNumIndices - c : c];
          if (i >= m.mNumVertices) {
            fail("face " + std::to_string(mesh.face_count()) + " index " + std::to_string(i) +
                 " out of range " +
                 (m.mNumVertices == 0 ? std::string("(there are no vertices)")
                                      : "(0.." + std::to_string(m.mNumVertices - 1) + ")"));
          }
          mesh.indices.push_back(static_cast<uint32_t>(base + i));
        }
        mesh.face_offsets.push_back(static_cast<uint32_t>(mesh.indices.size()));
        mesh.face_material.push_back(material);
      }
    }
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      stack.push_back({node->mChildren[c], transform});
    }
  }
  return mesh;
}

}  // namespace vsd::io
