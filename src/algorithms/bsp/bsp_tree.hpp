// A binary space-partitioning tree of convex polygons (core/fragments), built once per scene and
// traversed for any eye to give the polygons in back-to-front (or front-to-back) order.
//
// This work is based on: H. Fuchs, Z. M. Kedem, B. F. Naylor, "On Visible Surface Generation by
// A Priori Tree Structures", SIGGRAPH 1980 (the tree, its construction by splitting, and the
// view-dependent traversal); splitter choice after B. F. Naylor, "Constructing Good Partitioning
// Trees", Graphics Interface 1993 (weigh the polygons a candidate splits against how evenly it
// divides the rest, over a few candidates, rather than search for an optimum).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/fragments.hpp"
#include "core/plane_split.hpp"
#include "vsd/camera.hpp"
#include "vsd/options.hpp"

namespace vsd {

enum class Splitter {
  kFirst,      // the first polygon of the node's list, as the notes' example
  kRandom,     // a polygon drawn at random (a fixed seed: the tree is the same every build)
  kHeuristic,  // the best of a few candidates by Naylor's weighing of splits against balance
};

struct BspNode {
  Plane plane;         // the splitting plane (its polygon's face plane), in coordinates
                       // relative to the centre of the scene's bounds
  int32_t front = -1;  // children, -1 for none
  int32_t back = -1;
  uint32_t first = 0;     // fragments [first, first + same + opposite) lie on the plane:
  uint32_t same = 0;      // the first `same` facing the way the plane's normal points,
  uint32_t opposite = 0;  // then those facing the other way
  uint32_t depth = 0;     // the root is at depth 0
};

struct BspStats {
  uint64_t nodes = 0, max_depth = 0, splits = 0, fragments_in = 0, fragments_out = 0;
  double build_ms = 0;
};

class BspTree {
 public:
  // Builds the tree over `input` (each fragment whole, or cut into pieces by the planes above
  // it). Planes classify with one scene-wide tolerance (split_tolerance over the input's
  // coordinate magnitude), so shared corners are classified alike everywhere.
  void build(const Fragments& input, Splitter splitter);

  // The fragments of the tree: pieces of the input, grouped by node.
  const Fragments& fragments() const { return fragments_; }
  const std::vector<BspNode>& nodes() const { return nodes_; }
  const BspStats& stats() const { return stats_; }
  // Per fragment: whether it is a piece of a split input fragment, and the node holding it.
  const std::vector<uint8_t>& split() const { return split_; }
  const std::vector<uint32_t>& node_of() const { return node_of_; }

  // Appends the fragments to `order` back to front for the camera's eye (far side, node, near
  // side at every node, as Fuchs, Kedem and Naylor traverse), or front to back. With culling, a
  // node's fragments that face away from the eye (kBack) or towards it (kFront) are left out
  // (an eye on the plane sees them edge-on: they are never culled), counted in `culled`.
  void order(const Camera& camera, bool back_to_front, CullMode cull, std::vector<uint32_t>& out,
             uint64_t& culled) const;

 private:
  Fragments fragments_;
  std::vector<BspNode> nodes_;  // planes relative to centre_
  glm::dvec3 centre_{0.0};
  std::vector<uint8_t> split_;
  std::vector<uint32_t> node_of_;
  BspStats stats_;
};

}  // namespace vsd
