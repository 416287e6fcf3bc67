// A fingerprint of what a scene's static mesh objects put in the picture, for algorithms that
// prepare the static environment once (the BSP tree): Algorithm::update compares it to decide
// whether only the dynamic objects need redoing. Not a cryptographic hash — it tells an edited
// scene from the one built, not an adversary's collision.
#pragma once

#include <cstdint>

#include "vsd/scene.hpp"

namespace vsd {

// Covers every static mesh object (its mesh's positions and faces, its transform and its first
// face id, which shifts when an earlier object changes size); not the materials or lights (they
// change the shading, not the geometry) nor the dynamic objects.
uint64_t static_fingerprint(const Scene& scene);

}  // namespace vsd
