#include "algorithms/bsp/bsp_tree.hpp"

#include <chrono>
#include <cstdlib>
#include <utility>

#include "core/hash.hpp"

namespace vsd {

namespace {

// Naylor's weighing: a split costs more than an uneven division, since every split adds a
// fragment to draw at every view, while imbalance only deepens the traversal's stack. Candidates
// are scored on a sample of the node's polygons, so a node of n polygons costs O(n), not O(n k).
constexpr int kCandidates = 16;
constexpr size_t kSample = 256;
constexpr double kSplitWeight = 8.0;

// One pending node: the fragments (indices into the build's pool) it must partition.
struct Task {
  std::vector<uint32_t> items;
  int32_t parent;  // -1 for the root
  bool front;      // which child of the parent it is
  uint32_t depth;
};

}  // namespace

void BspTree::build(const Fragments& input, Splitter splitter) {
  const auto start = std::chrono::steady_clock::now();
  fragments_.clear();
  nodes_.clear();
  split_.clear();
  node_of_.clear();
  stats_ = {};
  stats_.fragments_in = input.size();
  // Built around the scene's own centre (tolerances scale with the coordinates' magnitude), then
  // moved back.
  centre_ = bounds_centre(input);
  Fragments pool = input;  // the input and every piece a split makes
  translate(pool, -centre_);
  const double magnitude = coordinate_magnitude(pool);
  std::vector<uint8_t> pool_split(pool.size(), 0);
  std::vector<Task> stack;
  if (pool.size() > 0) {
    Task root{{}, -1, false, 0};
    root.items.resize(pool.size());
    for (uint32_t i = 0; i < root.items.size(); ++i) root.items[i] = i;
    stack.push_back(std::move(root));
  }
  std::vector<glm::dvec3> front_part, back_part;
  std::vector<uint32_t> same, opposite;
  while (!stack.empty()) {
    Task task = std::move(stack.back());
    stack.pop_back();
    const auto node_index = static_cast<int32_t>(nodes_.size());
    if (task.parent >= 0) {
      (task.front ? nodes_[size_t(task.parent)].front : nodes_[size_t(task.parent)].back) =
          node_index;
    }
    const std::vector<uint32_t>& items = task.items;
    const size_t n = items.size();

    // The splitter.
    size_t chosen = 0;
    uint64_t rng = splitmix64(uint64_t(node_index) + 1);
    if (splitter == Splitter::kRandom) {
      chosen = size_t(rng % n);
    } else if (splitter == Splitter::kHeuristic && n > 1) {
      const size_t stride = n > kSample ? n / kSample : 1;
      double best = -1;
      for (int c = 0; c < kCandidates && c < int(n); ++c) {
        rng = splitmix64(rng);
        const size_t candidate = c == 0 ? 0 : size_t(rng % n);
        const Plane& plane = pool.plane[items[candidate]];
        const double tol = split_tolerance(plane, magnitude);
        int64_t front = 0, back = 0, splits = 0;
        for (size_t k = size_t(rng >> 40) % stride; k < n; k += stride) {
          switch (classify_polygon(pool.corners(items[k]), plane, tol)) {
            case PolygonSide::kFront:
              ++front;
              break;
            case PolygonSide::kBack:
              ++back;
              break;
            case PolygonSide::kSpanning:
              ++splits;
              break;
            default:
              break;
          }
        }
        const double score = kSplitWeight * double(splits) + double(std::llabs(front - back));
        if (best < 0 || score < best) best = score, chosen = candidate;
      }
    }

    // Partition by the splitter's plane. The splitter itself stays at the node whatever its
    // corners say: a polygon planar only up to rounding may straddle its own plane, and sending it
    // on would make it the next node's splitter, for ever.
    BspNode node;
    node.plane = pool.plane[items[chosen]];
    node.depth = task.depth;
    const double tol = split_tolerance(node.plane, magnitude);
    Task front_task{{}, node_index, true, task.depth + 1},
        back_task{{}, node_index, false, task.depth + 1};
    same.assign(1, items[chosen]);
    opposite.clear();
    for (size_t k = 0; k < n; ++k) {
      if (k == chosen) continue;
      const uint32_t f = items[k];
      switch (split_polygon(pool.corners(f), node.plane, tol, front_part, back_part)) {
        case PolygonSide::kFront:
          front_task.items.push_back(f);
          break;
        case PolygonSide::kBack:
          back_task.items.push_back(f);
          break;
        case PolygonSide::kCoplanarSame:
          same.push_back(f);
          break;
        case PolygonSide::kCoplanarOpposite:
          opposite.push_back(f);
          break;
        case PolygonSide::kSpanning: {
          ++stats_.splits;
          const int32_t face = pool.face[f];
          const Plane plane = pool.plane[f];
          front_task.items.push_back(uint32_t(pool.size()));
          pool.add(face, plane, front_part);
          back_task.items.push_back(uint32_t(pool.size()));
          pool.add(face, plane, back_part);
          pool_split.resize(pool.size(), 1);
          break;
        }
      }
    }
    node.first = uint32_t(fragments_.size());
    node.same = uint32_t(same.size());
    node.opposite = uint32_t(opposite.size());
    for (const std::vector<uint32_t>* list : {&same, &opposite}) {
      for (const uint32_t f : *list) {
        fragments_.add(pool.face[f], pool.plane[f], pool.corners(f));
        split_.push_back(pool_split[f]);
        node_of_.push_back(uint32_t(node_index));
      }
    }
    nodes_.push_back(node);
    stats_.max_depth = std::max<uint64_t>(stats_.max_depth, node.depth);
    // Depth first, front before back: the pending lists never hold more than the scene.
    if (!back_task.items.empty()) stack.push_back(std::move(back_task));
    if (!front_task.items.empty()) stack.push_back(std::move(front_task));
  }
  translate(fragments_, centre_);
  stats_.nodes = nodes_.size();
  stats_.fragments_out = fragments_.size();
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void BspTree::order(const Camera& camera, bool back_to_front, CullMode cull,
                    std::vector<uint32_t>& out, uint64_t& culled) const {
  culled = 0;
  if (nodes_.empty()) return;
  const bool perspective = camera.projection == Projection::kPerspective;
  const glm::dvec3 toward_eye = -camera_basis(camera).forward, eye = camera.eye - centre_;
  // (node, emit): emit == false expands the node, true draws its own fragments.
  std::vector<std::pair<int32_t, bool>> stack{{0, false}};
  while (!stack.empty()) {
    const auto [index, emit] = stack.back();
    stack.pop_back();
    const BspNode& node = nodes_[size_t(index)];
    const double side =
        perspective ? node.plane.distance(eye) : glm::dot(node.plane.normal, toward_eye);
    if (!emit) {
      // The eye's side is drawn last back to front, first front to back; on the plane, either.
      const int32_t near = side >= 0 ? node.front : node.back;
      const int32_t far = side >= 0 ? node.back : node.front;
      const int32_t first = back_to_front ? far : near, last = back_to_front ? near : far;
      if (last >= 0) stack.emplace_back(last, false);
      stack.emplace_back(index, true);
      if (first >= 0) stack.emplace_back(first, false);
      continue;
    }
    // Seen from the normal's side, the fragments facing the same way are front faces.
    const bool same_front = side > 0, edge_on = side == 0;
    const auto draw = [&](uint32_t begin, uint32_t count, bool front_facing) {
      const bool skip = !edge_on && ((cull == CullMode::kBack && !front_facing) ||
                                     (cull == CullMode::kFront && front_facing));
      if (skip) {
        culled += count;
        return;
      }
      for (uint32_t f = begin; f < begin + count; ++f) out.push_back(f);
    };
    draw(node.first, node.same, same_front);
    draw(node.first + node.same, node.opposite, !same_front);
  }
}

}  // namespace vsd
