// The scene flattened once for every algorithm: each mesh object's polygons in world space, in
// face-id order, kept as polygons (BSP, depth sort, Warnock, the scan-line and the ray caster want
// polygons; rasterisers triangulate them, core/triangle_scene). Object transforms are applied in
// double and rounded to float once, here, so every algorithm sees bit-identical corners — which is
// what lets a rasteriser and the watertight ray caster agree on shared edges.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "core/huge_pages.hpp"
#include "vsd/scene.hpp"

namespace vsd {

struct FlatScene {
  HugeVector<glm::vec3> positions;  // world space, shared by the polygons of one mesh object
  // Polygon p has the corners corners[offsets[p] .. offsets[p + 1]) (indices into positions), in
  // the mesh's own order, and the face id face[p]. Ids increase with p but skip the faces of
  // objects that are not meshes (spheres, planes, CSG solids).
  HugeVector<uint32_t> corners;
  HugeVector<uint32_t> offsets{0};
  HugeVector<int32_t> face;

  size_t polygons() const { return face.size(); }
  std::span<const uint32_t> polygon(size_t p) const {
    return {corners.data() + offsets[p], corners.data() + offsets[p + 1]};
  }
};

// Which mesh objects flatten() takes: all, or only the static or the dynamic ones (Object::dynamic;
// the face ids stay the whole scene's).
enum class ObjectSet { kAll, kStatic, kDynamic };

// Every mesh object of the scene (other objects have no polygons), in parallel; the result does
// not depend on the number of threads.
FlatScene flatten(const Scene& scene, ObjectSet which = ObjectSet::kAll);

// Appends one mesh placed by `to_world` whose first face has the id `first_face` (a CSG mesh
// leaf's, for instance).
void append_mesh(FlatScene& flat, const Mesh& mesh, const glm::dmat4& to_world, int32_t first_face);

}  // namespace vsd
