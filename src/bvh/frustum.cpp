#include "bvh/frustum.hpp"

#include <limits>

namespace vsd::bvh {

Frustum make_frustum(const glm::dvec3 (&origin)[4], const glm::dvec3 (&direction)[4]) {
  Frustum f;
  glm::dvec3 centre(0.0);
  for (int k = 0; k < 4; ++k) centre += (origin[k] + direction[k]) * 0.25;
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) % 4;
    // Holds ray k and the point at t = 1 on ray j: for a common origin (perspective) that is the
    // plane of the two directions, for a common direction (orthographic) the plane of the two
    // parallel rays.
    glm::dvec3 n = glm::cross(direction[k], origin[j] + direction[j] - origin[k]);
    if (glm::dot(n, centre - origin[k]) < 0) n = -n;
    f.point[k] = origin[k];
    f.normal[k] = n;
  }
  return f;
}

bool outside(const Frustum& f, const glm::vec3& lo, const glm::vec3& hi) {
  for (int k = 0; k < 4; ++k) {
    const glm::dvec3& n = f.normal[k];
    // The corner farthest along the normal.
    const glm::dvec3 p(n.x > 0 ? hi.x : lo.x, n.y > 0 ? hi.y : lo.y, n.z > 0 ? hi.z : lo.z);
    const double slack = 4 * std::numeric_limits<float>::epsilon() * glm::length(n) *
                         (2 * glm::length(f.point[k]) + glm::length(p));
    if (glm::dot(n, p - f.point[k]) < -slack) return true;
  }
  return false;
}

Entry entry_node(const Bvh& binary, const WideBvh& wide, const Frustum& frustum) {
  const auto meets = [&](const float* lo, const float* hi) {
    return !outside(frustum, glm::vec3(lo[0], lo[1], lo[2]), glm::vec3(hi[0], hi[1], hi[2]));
  };
  if (wide.nodes.empty() || !meets(&wide.root_box.lo.x, &wide.root_box.hi.x)) {
    return {kNoNode, kNoNode};
  }
  Entry e;
  while (!is_leaf(e.wide)) {
    const WideNode& n = wide.nodes[e.wide];
    uint32_t only = kNoNode;
    int reached = 0;
    for (int i = 0; i < kWidth && n.child[i] != kEmptyRef; ++i) {
      const float lo[3] = {n.box[0][i], n.box[1][i], n.box[2][i]};
      const float hi[3] = {n.box[3][i], n.box[4][i], n.box[5][i]};
      if (meets(lo, hi)) only = n.child[i], ++reached;
    }
    if (reached == 0) return {kNoNode, kNoNode};
    if (reached > 1) break;
    e.wide = only;
  }
  const Node* nodes = binary.nodes.data();
  while (nodes[e.binary].count == 0) {
    const uint32_t left = e.binary + 1, right = nodes[e.binary].offset;
    const bool l = meets(nodes[left].box, nodes[left].box + 3);
    const bool r = meets(nodes[right].box, nodes[right].box + 3);
    if (l == r) break;  // both; or neither, and the bundle's own box tests find that out
    e.binary = l ? left : right;
  }
  return e;
}

}  // namespace vsd::bvh
