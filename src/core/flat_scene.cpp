#include "core/flat_scene.hpp"

#include <algorithm>
#include <vector>

#include <tbb/parallel_for.h>

namespace vsd {

namespace {

constexpr size_t kBlock = 16384;  // vertices or faces per task

// Where one mesh lands in the flat arrays.
struct Placement {
  const Mesh* mesh;
  glm::dmat4 to_world;
  int32_t first_face;
  size_t position, polygon, corner;  // first index of each
};

// Fills the slots `p` reserved: positions transformed in double, corners offset to the mesh's
// first position, face ids in order. Blocks of vertices and faces run in parallel.
void place(FlatScene& flat, const Placement& p) {
  const Mesh& m = *p.mesh;
  tbb::parallel_for(size_t{0}, m.positions.size(), kBlock, [&](size_t begin) {
    for (size_t i = begin, end = std::min(m.positions.size(), begin + kBlock); i < end; ++i) {
      flat.positions[p.position + i] =
          glm::vec3(p.to_world * glm::dvec4(glm::dvec3(m.positions[i]), 1.0));
    }
  });
  const auto base = static_cast<uint32_t>(p.position);
  const size_t faces = m.face_count();
  tbb::parallel_for(size_t{0}, faces, kBlock, [&](size_t begin) {
    for (size_t f = begin, end = std::min(faces, begin + kBlock); f < end; ++f) {
      flat.offsets[p.polygon + f + 1] = static_cast<uint32_t>(p.corner + m.face_offsets[f + 1]);
      flat.face[p.polygon + f] = p.first_face + static_cast<int32_t>(f);
      for (uint32_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) {
        flat.corners[p.corner + k] = base + m.indices[k];
      }
    }
  });
}

// Sizes the arrays for every placement (each gets its first indices), then fills them.
void place_all(FlatScene& flat, std::vector<Placement>& placements) {
  size_t positions = flat.positions.size(), polygons = flat.face.size();
  size_t corners = flat.corners.size();
  for (Placement& p : placements) {
    p.position = positions, p.polygon = polygons, p.corner = corners;
    positions += p.mesh->positions.size();
    polygons += p.mesh->face_count();
    corners += p.mesh->indices.size();
  }
  flat.positions.resize(positions);
  flat.face.resize(polygons);
  flat.offsets.resize(polygons + 1);
  flat.corners.resize(corners);
  tbb::parallel_for(size_t{0}, placements.size(), [&](size_t i) { place(flat, placements[i]); });
}

}  // namespace

FlatScene flatten(const Scene& scene, ObjectSet which) {
  FlatScene flat;
  std::vector<Placement> placements;
  const std::vector<int32_t> first = scene.first_face_ids();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    if (obj.kind != Object::Kind::kMesh) continue;
    if (which != ObjectSet::kAll && obj.dynamic != (which == ObjectSet::kDynamic)) continue;
    placements.push_back({&scene.meshes[obj.mesh], glm::dmat4(obj.transform), first[o], 0, 0, 0});
  }
  place_all(flat, placements);
  return flat;
}

void append_mesh(FlatScene& flat, const Mesh& mesh, const glm::dmat4& to_world,
                 int32_t first_face) {
  std::vector<Placement> one{{&mesh, to_world, first_face, 0, 0, 0}};
  place_all(flat, one);
}

}  // namespace vsd
