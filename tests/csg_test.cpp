// CSG objects: validation and scene JSON errors, and the z-buffer's refusal.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

using Op = CsgNode::Op;

CsgNode sphere_leaf(glm::vec3 c, float r, const glm::mat4& t = glm::mat4(1.0f)) {
  CsgNode n;
  n.op = Op::kSphere;
  n.sphere = {c, r};
  n.transform = t;
  return n;
}

CsgNode box_leaf(glm::vec3 lo, glm::vec3 hi, const glm::mat4& t = glm::mat4(1.0f)) {
  CsgNode n;
  n.op = Op::kBox;
  n.min = lo;
  n.max = hi;
  n.transform = t;
  return n;
}

CsgNode mesh_leaf(uint32_t mesh) {
  CsgNode n;
  n.op = Op::kMesh;
  n.mesh = mesh;
  return n;
}

CsgNode op(Op o, uint32_t left, uint32_t right, const glm::mat4& t = glm::mat4(1.0f)) {
  CsgNode n;
  n.op = o;
  n.left = left;
  n.right = right;
  n.transform = t;
  return n;
}

Object csg(std::vector<CsgNode> nodes, const glm::mat4& t = glm::mat4(1.0f)) {
  Object o;
  o.kind = Object::Kind::kCsg;
  o.csg.nodes = std::move(nodes);
  o.transform = t;
  return o;
}

// Two leaves combined: nodes {op, left, right}.
Object csg2(Op o, CsgNode left, CsgNode right, const glm::mat4& t = glm::mat4(1.0f)) {
  return csg({op(o, 1, 2), std::move(left), std::move(right)}, t);
}

// The cube [lo, hi] as a closed mesh of outward quads, in a box leaf's face order: -x, +x, -y,
// +y, -z, +z.
Mesh cube_mesh(glm::vec3 lo = glm::vec3(-1), glm::vec3 hi = glm::vec3(1)) {
  Mesh m;
  m.name = "cube";
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  }
  m.add_face({0, 4, 6, 2});
  m.add_face({1, 3, 7, 5});
  m.add_face({0, 1, 5, 4});
  m.add_face({2, 6, 7, 3});
  m.add_face({0, 2, 3, 1});
  m.add_face({4, 5, 7, 6});
  return m;
}

// A rectangle facing +z at depth z, in image coordinates (pixel_view), as one mesh object.
void add_rect(Scene& s, double x0, double y0, double x1, double y1, double z) {
  test::MeshBuilder b;
  b.face({b.vertex(x0, y0, z), b.vertex(x0, y1, z), b.vertex(x1, y1, z), b.vertex(x1, y0, z)});
  test::add_mesh_object(s, b.mesh);
}

TEST(Csg, ZBufferRefusesCsgClearly) {
  Scene s;
  s.objects.push_back(csg({sphere_leaf({0, 0, 0}, 1)}));
  auto zb = make_algorithm("zbuffer");
  try {
    zb->build(s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "zbuffer: the scene has a CSG object, which the z-buffer cannot scan-convert (render "
              "it with --algo raycast)");
  }
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Csg, ValidationNamesTheObjectNodeAndReason) {
  auto open_mesh = [] {
    Mesh m = cube_mesh();
    m.name = "open";
    m.indices.resize(m.face_offsets[5]);
    m.face_offsets.pop_back();
    m.face_material.pop_back();
    return m;
  };
  struct Case {
    std::function<void(Scene&)> edit;
    std::string expected;
  };
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Case> cases = {
      {[](Scene& s) { s.objects[1].csg.nodes.clear(); }, "object 1: csg tree has no nodes"},
      {[](Scene& s) { s.objects[1].csg.nodes[0].op = Op(9); },
       "object 1: csg node 0: unknown operation 9"},
      {[](Scene& s) { s.objects[1].csg.nodes[0].left = 0; },
       "object 1: csg node 0 (difference): child 0 must be a later node (parents come first; "
       "nodes (0..2))"},
      {[](Scene& s) { s.objects[1].csg.nodes[0].right = 1; },
       "object 1: csg node 0 (difference): node 1 is already the child of node 0 (a tree shares "
       "no nodes)"},
      {[](Scene& s) {
         s.objects[1].csg.nodes.push_back(sphere_leaf({0, 0, 0}, 1));
       },
       "object 1: csg node 3 is not reachable from the root"},
      {[](Scene& s) { s.objects[1].csg.nodes[0].material = 0; },
       "object 1: csg node 0 (difference): only leaves have a material"},
      {[](Scene& s) { s.objects[1].csg.nodes[2].material = 3; },
       "object 1: csg node 2 (sphere): material 3 out of range (0..0)"},
      {[](Scene& s) { s.objects[1].csg.nodes[2].sphere.radius = 0; },
       "object 1: csg node 2 (sphere): radius must be finite and > 0 (got 0.000000)"},
      {[=](Scene& s) { s.objects[1].csg.nodes[2].sphere.center.y = inf; },
       "object 1: csg node 2 (sphere): centre is not finite"},
      {[](Scene& s) { s.objects[1].csg.nodes[1].min.z = 2; },
       "object 1: csg node 1 (box): min (-1.000000, -1.000000, 2.000000) must be below max "
       "(1.000000, 1.000000, 1.000000) in every coordinate"},
      {[](Scene& s) { s.objects[1].csg.nodes[1].max.x = std::nanf(""); },
       "object 1: csg node 1 (box): a corner is not finite"},
      {[=](Scene& s) { s.objects[1].csg.nodes[1].transform[3][0] = inf; },
       "object 1: csg node 1 (box): transform is not finite"},
      {[](Scene& s) { s.objects[1].csg.nodes[1].transform[2][2] = 0; },
       "object 1: csg node 1 (box): transform is singular"},
      {[](Scene& s) { s.objects[1].csg.nodes[1] = mesh_leaf(7); },
       "object 1: csg node 1 (mesh): mesh 7 out of range (0..1)"},
      {[&](Scene& s) {
         s.meshes[1] = open_mesh();
         s.objects[1].csg.nodes[1] = mesh_leaf(1);
       },
       "object 1: csg node 1 (mesh 1 'open'): edge 4->6 of face 0 has no opposite 6->4 (the mesh "
       "is not closed)"},
      {[](Scene& s) {
         // Face 5 (+z) wound the wrong way round.
         std::reverse(s.meshes[1].indices.begin() + s.meshes[1].face_offsets[5],
                      s.meshes[1].indices.end());
         s.objects[1].csg.nodes[1] = mesh_leaf(1);
       },
       "object 1: csg node 1 (mesh 1 'cube'): edge 6->7 is in faces 3 and 5 the same way round "
       "(inconsistent orientation)"},
      {[](Scene& s) {
         s.meshes[1].indices[1] = s.meshes[1].indices[0];
         s.objects[1].csg.nodes[1] = mesh_leaf(1);
       },
       "object 1: csg node 1 (mesh 1 'cube'): face 0 repeats corner 0 (a zero-length edge)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.expected);
    Scene s;
    add_rect(s, 0, 0, 1, 1, 0);
    s.meshes.push_back(cube_mesh());
    s.objects.push_back(
        csg2(Op::kDifference, box_leaf(glm::vec3(-1), glm::vec3(1)), sphere_leaf({0, 0, 1}, 0.5f)));
    EXPECT_EQ(error_of([&] { validate(s); }), "(no error)");
    c.edit(s);
    EXPECT_EQ(error_of([&] { validate(s); }), c.expected);
  }
}

class CsgJsonTest : public test::ScratchDirTest {
 protected:
  // A scene with a cube mesh, a one-face mesh 'tri', a material and one object.
  std::string scene(const std::string& object) {
    return write("scene.json", R"({
      "meshes": {
        "cube": {"positions": [[-1, -1, -1], [1, -1, -1], [-1, 1, -1], [1, 1, -1],
                               [-1, -1, 1], [1, -1, 1], [-1, 1, 1], [1, 1, 1]],
                 "faces": [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3],
                           [0, 2, 3, 1], [4, 5, 7, 6]]},
        "flipped": {"positions": [[-1, -1, -1], [1, -1, -1], [-1, 1, -1], [1, 1, -1],
                                  [-1, -1, 1], [1, -1, 1], [-1, 1, 1], [1, 1, 1]],
                    "faces": [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3],
                              [0, 2, 3, 1], [6, 7, 5, 4]]},
        "tri": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 2]]}
      },
      "materials": {"red": {"base_color": [1, 0, 0]}},
      "objects": [)" + object + "]}");
  }
};

TEST_F(CsgJsonTest, TreesReadInTheOrderWritten) {
  const Scene s = load_scene(scene(R"({"csg": {"difference": [
      {"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}, "material": "red"},
      {"sphere": {"center": [0, 0, 1], "radius": 0.5}, "transform": {"translate": [0, 0, 1]}},
      {"union": [{"mesh": "cube"}, {"sphere": {"center": [0, 0, 0], "radius": 1}}],
       "transform": {"scale": 0.5}}]},
    "transform": {"translate": [3, 0, 0]}, "material": "red"})"));
  ASSERT_EQ(s.objects.size(), 1u);
  const Object& o = s.objects[0];
  EXPECT_EQ(o.kind, Object::Kind::kCsg);
  EXPECT_EQ(o.material, 1u);
  EXPECT_EQ(glm::vec3(o.transform[3]), glm::vec3(3, 0, 0));
  // (box - sphere) - union(cube, sphere): the leaves in the order written.
  const std::vector<CsgLeaf> leaves = o.csg.leaves(s.meshes);
  ASSERT_EQ(leaves.size(), 4u);
  const Op order[] = {Op::kBox, Op::kSphere, Op::kMesh, Op::kSphere};
  const size_t first[] = {0, 6, 7, 13};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(o.csg.nodes[leaves[k].node].op, order[k]) << k;
    EXPECT_EQ(leaves[k].first_face, first[k]) << k;
  }
  EXPECT_EQ(s.face_count(), 14u);
  EXPECT_EQ(o.csg.nodes[0].op, Op::kDifference);
  EXPECT_EQ(o.csg.nodes[o.csg.nodes[0].left].op, Op::kDifference);
  EXPECT_EQ(o.csg.nodes[leaves[0].node].material, 1u);
  EXPECT_EQ(leaves[1].to_object[3][2], 1.0);
  EXPECT_EQ(leaves[2].to_object[0][0], 0.5);
  EXPECT_EQ(o.csg.nodes[leaves[2].node].mesh, 0u);
}

TEST_F(CsgJsonTest, ErrorsNameTheElement) {
  const std::string box = R"({"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}})";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"csg": 3})", "objects[0].csg: expected an object, got number"},
      {R"({"csg": {}})",
       "objects[0].csg: missing required field: one of 'union', 'intersection', 'difference', "
       "'sphere', 'box', 'mesh'"},
      {R"({"csg": {"cylinder": {}}})",
       "objects[0].csg.cylinder: unknown field (expected one of: union, intersection, "
       "difference, sphere, box, mesh, transform, material)"},
      {R"({"csg": {"sphere": {"center": [0, 0, 0], "radius": 1}, )" + box.substr(1) + "}",
       "objects[0].csg: give only one of 'sphere', 'box'"},
      {R"({"csg": {"union": {}}})",
       "objects[0].csg.union: expected an array of operands, got object"},
      {R"({"csg": {"union": [)" + box + "]}}",
       "objects[0].csg.union: needs at least 2 operands (got 1)"},
      {R"({"csg": {"difference": [)" + box +
           R"(, {"sphere": {"center": [0, 0, 0], "radius": 0}}]}})",
       "objects[0].csg.difference[1].sphere.radius: must be > 0"},
      {R"({"csg": {"difference": [)" + box + R"(, {"sphere": {"radius": 1}}]}})",
       "objects[0].csg.difference[1].sphere: missing required field 'center'"},
      {R"({"csg": {"box": {"min": [0, 2, 0], "max": [1, 1, 1]}}})",
       "objects[0].csg.box.max[1]: must be greater than min[1] (2.000000)"},
      {R"({"csg": {"box": {"max": [1, 1, 1]}}})",
       "objects[0].csg.box: missing required field 'min'"},
      {R"({"csg": {"box": {"min": ["a", 0, 0], "max": [1, 1, 1]}}})",
       "objects[0].csg.box.min[0]: expected a number, got string"},
      {R"({"csg": {"box": {"min": [0, 0, 0], "max": [1, 1, 1], "size": 2}}})",
       "objects[0].csg.box.size: unknown field (expected one of: min, max)"},
      {R"({"csg": {"mesh": "teapot"}})",
       "objects[0].csg.mesh: unknown mesh 'teapot' (known: cube, flipped, tri)"},
      {R"({"csg": {"intersection": [)" + box + R"(, {"mesh": "tri"}]}})",
       "objects[0].csg.intersection[1].mesh: mesh 'tri' does not bound a solid: edge 0->1 of "
       "face 0 has no opposite 1->0 (the mesh is not closed)"},
      {R"({"csg": {"mesh": "flipped"}})",
       "objects[0].csg.mesh: mesh 'flipped' does not bound a solid: edge 6->7 is in faces 3 and 5 "
       "the same way round (inconsistent orientation)"},
      {R"({"csg": {"union": [)" + box + R"(, {"mesh": "cube", "material": "gold"}]}})",
       "objects[0].csg.union[1].material: unknown material 'gold' (known: default, red)"},
      {R"({"csg": {"union": [)" + box + ", " + box + R"(], "material": "red"}})",
       "objects[0].csg.material: unknown field (expected one of: union, transform)"},
      {R"({"csg": {"union": [)" + box + R"(, {"mesh": "cube", "transform": {"scale": 0}}]}})",
       "objects[0].csg.union[1].transform.scale: must not be zero"},
      {R"({"csg": )" + box + R"(, "mesh": "cube"})",
       "objects[0]: give only one of 'mesh', 'sphere', 'csg'"},
  };
  for (const auto& [object, expected] : cases) {
    SCOPED_TRACE(object);
    const std::string path = scene(object);
    EXPECT_EQ(error_of([&] { load_scene(path); }), path + ": " + expected);
  }
}
}  // namespace
}  // namespace vsd
