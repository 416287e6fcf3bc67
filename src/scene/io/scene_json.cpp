// Scene JSON (docs/scene-format.md): meshes, materials, objects in face-id order, camera, light,
// point lights, background. Strict: unknown fields, wrong types and out-of-range values are errors
// that name the file and the element's path, e.g. "scene.json: objects[2].mesh: unknown mesh
// 'teapot'".
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_access.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/io/json.hpp"
#include "scene/io/loaders.hpp"
#include "scene/io/text.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd::io {

namespace {

using Json = nlohmann::ordered_json;

// A key or name from the file, short and printable for a message (io::quote without the quotes).
std::string unquoted(const std::string& s) {
  const std::string q = quote(s);
  return q.substr(1, q.size() - 2);
}

class SceneReader {
 public:
  SceneReader(const std::string& path, const FileAccess& files) : path_(path), files_(files) {
    material_index_[scene_.materials[0].name] = 0;
  }

  Scene read(const Json& root) {
    object(root, "",
           {"meshes", "materials", "objects", "camera", "light", "point_lights", "background"});
    if (root.contains("materials")) read_materials(root["materials"], "materials");
    if (root.contains("meshes")) read_meshes(root["meshes"], "meshes");
    read_objects(required(root, "", "objects"), "objects");
    if (root.contains("camera")) scene_.camera = read_camera(root["camera"], "camera");
    if (root.contains("light")) read_light(root["light"], "light");
    if (root.contains("point_lights")) read_point_lights(root["point_lights"], "point_lights");
    if (root.contains("background")) scene_.background = color(root["background"], "background");
    return std::move(scene_);
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& reason) const {
    throw Error(path_ + ": " + (where.empty() ? "" : where + ": ") + reason);
  }

  // Keys and names are the file's data: quoted short in messages (io::quote, without its quotes).
  static std::string child(const std::string& where, const std::string& key) {
    const std::string k = unquoted(key);
    return where.empty() ? k : where + "." + k;
  }

  static std::string item(const std::string& where, size_t i) {
    return where + "[" + std::to_string(i) + "]";
  }

  // Checks that `j` is an object whose keys are all in `allowed`.
  void object(const Json& j, const std::string& where, std::initializer_list<const char*> allowed) {
    if (!j.is_object()) fail(where, std::string("expected an object, got ") + j.type_name());
    for (const auto& [key, value] : j.items()) {
      bool known = false;
      std::string list;
      for (const char* a : allowed) {
        known = known || key == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!known) fail(child(where, key), "unknown field (expected one of: " + list + ")");
    }
  }

  // Checks that `j` is an object of named entries (any names).
  void named(const Json& j, const std::string& where) {
    if (!j.is_object()) {
      fail(where, std::string("expected an object of named entries, got ") + j.type_name());
    }
  }

  const Json& required(const Json& j, const std::string& where, const char* key) {
    if (!j.contains(key)) fail(where, std::string("missing required field '") + key + "'");
    return j[key];
  }

  double number(const Json& j, const std::string& where) {
    if (!j.is_number()) fail(where, std::string("expected a number, got ") + j.type_name());
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "must be finite");
    return v;
  }

  std::string string(const Json& j, const std::string& where) {
    if (!j.is_string()) fail(where, std::string("expected a string, got ") + j.type_name());
    return j.get<std::string>();
  }

  const Json& array(const Json& j, const std::string& where, const std::string& of) {
    if (!j.is_array()) fail(where, "expected an array of " + of + ", got " + j.type_name());
    return j;
  }

  glm::dvec3 vec3(const Json& j, const std::string& where) {
    if (!j.is_array() || j.size() != 3) {
      fail(where, std::string("expected an array of 3 numbers, got ") +
                      (j.is_array() ? std::to_string(j.size()) + " values" : j.type_name()));
    }
    return {number(j[0], item(where, 0)), number(j[1], item(where, 1)),
            number(j[2], item(where, 2))};
  }

  // A point or vector stored as float: each number must fit (a double such as 1e39 does not).
  glm::vec3 float3(const Json& j, const std::string& where) {
    const glm::dvec3 v = vec3(j, where);
    for (int k = 0; k < 3; ++k) fits_float(v[k], item(where, size_t(k)));
    return glm::vec3(v);
  }

  float fits_float(double v, const std::string& where) {
    constexpr double kMax = std::numeric_limits<float>::max();
    if (std::abs(v) > kMax) {
      char s[64];
      std::snprintf(s, sizeof s, "%g is beyond the float range (|x| <= %.7g)", v, kMax);
      fail(where, s);
    }
    return static_cast<float>(v);
  }

  glm::vec3 color(const Json& j, const std::string& where) {
    const glm::dvec3 c = vec3(j, where);
    for (int k = 0; k < 3; ++k) {
      if (c[k] < 0 || c[k] > 1) fail(item(where, k), "must be in [0, 1]");
    }
    return glm::vec3(c);
  }

  float unit(const Json& j, const std::string& where) {
    const double v = number(j, where);
    if (v < 0 || v > 1) fail(where, "must be in [0, 1]");
    return static_cast<float>(v);
  }

  double positive(const Json& j, const std::string& where) {
    const double v = number(j, where);
    if (v <= 0) fail(where, "must be > 0");
    return v;
  }

  uint32_t lookup(const std::map<std::string, uint32_t>& names, const Json& j,
                  const std::string& where, const char* what) {
    const std::string name = string(j, where);
    const auto it = names.find(name);
    if (it == names.end()) {
      std::string known;
      size_t listed = 0;
      for (const auto& [n, index] : names) {
        if (++listed > 10) {
          known += ", ...";
          break;
        }
        known += (known.empty() ? "" : ", ") + unquoted(n);
      }
      fail(where, std::string("unknown ") + what + " " + quote(name) +
                      (known.empty() ? "" : " (known: " + known + ")"));
    }
    return it->second;
  }

  void read_materials(const Json& j, const std::string& where) {
    named(j, where);
    for (const auto& [name, m] : j.items()) {
      const std::string w = child(where, name);
      Material material;
      material.name = name;
      object(m, w, {"base_color", "opacity", "reflectivity", "transmission", "ior"});
      if (m.contains("base_color")) material.base_color = color(m["base_color"], w + ".base_color");
      if (m.contains("opacity")) {
        const double o = number(m["opacity"], w + ".opacity");
        if (o < 0 || o > 1) fail(w + ".opacity", "must be in [0, 1]");
        material.opacity = static_cast<float>(o);
      }
      if (m.contains("reflectivity")) {
        material.reflectivity = unit(m["reflectivity"], w + ".reflectivity");
      }
      if (m.contains("transmission")) {
        material.transmission = unit(m["transmission"], w + ".transmission");
      }
      if (m.contains("ior")) {
        const double ior = number(m["ior"], w + ".ior");
        if (ior < 1) fail(w + ".ior", "must be >= 1");
        material.ior = static_cast<float>(ior);
      }
      if (material.reflectivity + material.transmission > 1) {
        fail(w, "reflectivity + transmission must be <= 1");
      }
      // "default" redefines the material of faces that name none.
      if (name == scene_.materials[0].name) {
        scene_.materials[0] = material;
        continue;
      }
      material_index_[name] = static_cast<uint32_t>(scene_.materials.size());
      scene_.materials.push_back(material);
    }
  }

  void read_meshes(const Json& j, const std::string& where) {
    named(j, where);
    for (const auto& [name, m] : j.items()) {
      const std::string w = child(where, name);
      Mesh mesh;
      if (m.is_string()) {
        const std::string file = files_.resolve(path_, m.get<std::string>(), path_ + ": " + w);
        try {
          mesh = load_mesh(file, scene_.materials, files_);
        } catch (const Error& e) {
          fail(w, e.what());
        }
      } else if (m.is_object()) {
        mesh = inline_mesh(m, w);
      } else {
        fail(w, std::string("expected a file name or an object with positions and faces, got ") +
                    m.type_name());
      }
      mesh.name = name;
      mesh_index_[name] = static_cast<uint32_t>(scene_.meshes.size());
      scene_.meshes.push_back(std::move(mesh));
    }
  }

  Mesh inline_mesh(const Json& m, const std::string& where) {
    object(m, where, {"positions", "faces"});
    Mesh mesh;
    const std::string wp = where + ".positions", wf = where + ".faces";
    const Json& positions = array(required(m, where, "positions"), wp, "[x, y, z] positions");
    for (size_t i = 0; i < positions.size(); ++i) {
      mesh.positions.push_back(float3(positions[i], item(wp, i)));
    }
    const Json& faces = array(required(m, where, "faces"), wf, "faces");
    if (faces.empty()) fail(wf, "must not be empty");
    const std::string range = "(0.." + std::to_string(positions.size() - 1) + ")";
    for (size_t f = 0; f < faces.size(); ++f) {
      const std::string w = item(wf, f);
      const Json& face = array(faces[f], w, "vertex indices");
      if (face.size() < 3) {
        fail(w, "a face needs at least 3 corners (got " + std::to_string(face.size()) + ")");
      }
      for (size_t k = 0; k < face.size(); ++k) {
        const Json& i = face[k];
        if (!i.is_number_integer()) {
          fail(item(w, k), "expected an integer vertex index, got " + i.dump());
        }
        // The parser keeps integers >= 0 unsigned (up to 2^64 - 1) and negative ones signed.
        if (!i.is_number_unsigned() || i.get<uint64_t>() >= positions.size()) {
          fail(item(w, k), "index " + i.dump() + " out of range " +
                               (positions.empty() ? "(there are no positions)" : range));
        }
        mesh.indices.push_back(i.get<uint32_t>());
      }
      mesh.face_offsets.push_back(static_cast<uint32_t>(mesh.indices.size()));
      mesh.face_material.push_back(0);
    }
    count_degenerate_faces(mesh);
    return mesh;
  }

  void read_objects(const Json& j, const std::string& where) {
    array(j, where, "objects");
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string w = item(where, i);
      const Json& o = j[i];
      object(o, w, {"mesh", "sphere", "plane", "csg", "transform", "material", "dynamic"});
      Object object;
      const int kinds = int(o.contains("mesh")) + int(o.contains("sphere")) +
                        int(o.contains("plane")) + int(o.contains("csg"));
      if (kinds != 1) {
        fail(w, kinds == 0 ? "missing required field 'mesh', 'sphere', 'plane' or 'csg'"
                           : "give exactly one of 'mesh', 'sphere', 'plane', 'csg'");
      }
      if (o.contains("mesh")) {
        object.mesh = lookup(mesh_index_, o["mesh"], w + ".mesh", "mesh");
      } else if (o.contains("plane")) {
        object.kind = Object::Kind::kPlane;
        object.plane = plane(o["plane"], w + ".plane");
      } else if (o.contains("sphere")) {
        object.kind = Object::Kind::kSphere;
        object.sphere = sphere(o["sphere"], w + ".sphere");
      } else {
        object.kind = Object::Kind::kCsg;
        read_csg(object.csg, o["csg"], w + ".csg");
      }
      if (o.contains("transform")) {
        object.transform = glm::mat4(transform(o["transform"], w + ".transform"));
      }
      if (o.contains("material")) {
        object.material = lookup(material_index_, o["material"], w + ".material", "material");
      }
      if (o.contains("dynamic")) {
        if (!o["dynamic"].is_boolean()) {
          fail(w + ".dynamic",
               std::string("expected true or false, got ") + o["dynamic"].type_name());
        }
        object.dynamic = o["dynamic"].get<bool>();
      }
      scene_.objects.push_back(object);
    }
  }

  // {"point": [x, y, z], "normal": [x, y, z]}, both optional (the origin, +y).
  InfinitePlane plane(const Json& j, const std::string& where) {
    object(j, where, {"point", "normal"});
    InfinitePlane p;
    if (j.contains("point")) p.point = float3(j["point"], where + ".point");
    if (j.contains("normal")) {
      // Checked as the float the scene keeps: 1e-50 is zero there, 1e50 infinite.
      p.normal = glm::vec3(vec3(j["normal"], where + ".normal"));
      if (p.normal == glm::vec3(0.0f) || !std::isfinite(p.normal.x) || !std::isfinite(p.normal.y) ||
          !std::isfinite(p.normal.z)) {
        fail(where + ".normal", "must be finite and not zero");
      }
    }
    return p;
  }

  Sphere sphere(const Json& j, const std::string& where) {
    object(j, where, {"center", "radius"});
    return {
        float3(required(j, where, "center"), where + ".center"),
        fits_float(positive(required(j, where, "radius"), where + ".radius"), where + ".radius")};
  }

  // A CSG node: exactly one of "union", "intersection", "difference" (an array of two or more
  // operands, combined left to right: a − b − c is (a − b) − c) or "sphere", "box", "mesh"; an
  // optional "transform"; on leaves an optional "material". Appends the node's subtree to `tree`
  // parents first, so the leaves' depth-first order is the order they are written in.
  void read_csg(CsgTree& tree, const Json& j, const std::string& where) {
    static constexpr std::pair<const char*, CsgNode::Op> kKinds[] = {
        {"union", CsgNode::Op::kUnion},
        {"intersection", CsgNode::Op::kIntersection},
        {"difference", CsgNode::Op::kDifference},
        {"sphere", CsgNode::Op::kSphere},
        {"box", CsgNode::Op::kBox},
        {"mesh", CsgNode::Op::kMesh}};
    if (!j.is_object()) fail(where, std::string("expected an object, got ") + j.type_name());
    const char* key = nullptr;
    CsgNode node;
    for (const auto& [k, op] : kKinds) {
      if (!j.contains(k)) continue;
      if (key != nullptr) fail(where, std::string("give only one of '") + key + "', '" + k + "'");
      key = k;
      node.op = op;
    }
    if (key == nullptr) {
      object(j, where,
             {"union", "intersection", "difference", "sphere", "box", "mesh", "transform",
              "material"});
      fail(where,
           "missing required field: one of 'union', 'intersection', 'difference', 'sphere', "
           "'box', 'mesh'");
    }
    if (node.leaf()) {
      object(j, where, {key, "transform", "material"});
    } else {
      object(j, where, {key, "transform"});
    }
    const std::string w = child(where, key);
    if (j.contains("transform")) {
      node.transform = glm::mat4(transform(j["transform"], where + ".transform"));
    }
    if (j.contains("material")) {
      node.material = lookup(material_index_, j["material"], where + ".material", "material");
    }
    const Json& v = j[key];
    switch (node.op) {
      case CsgNode::Op::kSphere:
        node.sphere = sphere(v, w);
        break;
      case CsgNode::Op::kBox: {
        object(v, w, {"min", "max"});
        node.min = float3(required(v, w, "min"), w + ".min");
        node.max = float3(required(v, w, "max"), w + ".max");
        for (int k = 0; k < 3; ++k) {
          if (!(node.max[k] > node.min[k])) {
            fail(item(w + ".max", size_t(k)), "must be greater than min[" + std::to_string(k) +
                                                  "] (" + std::to_string(node.min[k]) + ")");
          }
        }
        break;
      }
      case CsgNode::Op::kMesh: {
        node.mesh = lookup(mesh_index_, v, w, "mesh");
        const std::string problem = closed_mesh_problem(scene_.meshes[node.mesh]);
        if (!problem.empty()) {
          fail(w, "mesh " + quote(v.get<std::string>()) + " does not bound a solid: " + problem);
        }
        break;
      }
      default: {
        array(v, w, "operands");
        if (v.size() < 2) {
          fail(w, "needs at least 2 operands (got " + std::to_string(v.size()) + ")");
        }
        // n operands make n − 1 binary nodes, outermost first: node first + m has node
        // first + m + 1 on its left and operand n − 1 − m on its right; the innermost has
        // operands 0 and 1.
        const auto first = uint32_t(tree.nodes.size());
        const auto inner = uint32_t(v.size() - 1);
        for (uint32_t m = 0; m < inner; ++m) {
          CsgNode fold;
          fold.op = node.op;
          if (m == 0) fold.transform = node.transform;
          fold.left = first + m + 1;
          tree.nodes.push_back(fold);
        }
        for (uint32_t k = 0; k < v.size(); ++k) {
          const auto at = uint32_t(tree.nodes.size());
          read_csg(tree, v[k], item(w, k));
          if (k == 0) {
            tree.nodes[first + inner - 1].left = at;
          } else {
            tree.nodes[first + inner - k].right = at;
          }
        }
        return;
      }
    }
    tree.nodes.push_back(node);
  }

  // An object {translate, rotate, scale} applied as scale, then rotate, then translate; or
  // {matrix}; or an array of such one-key steps applied in the order listed.
  glm::dmat4 transform(const Json& j, const std::string& where) {
    if (j.is_array()) {
      glm::dmat4 m(1.0);
      for (size_t i = 0; i < j.size(); ++i) {
        const std::string w = item(where, i);
        object(j[i], w, {"translate", "rotate", "scale", "matrix"});
        if (j[i].size() != 1) {
          fail(w, "a transform step has exactly one of translate, rotate, scale, matrix");
        }
        m = transform_step(j[i], w) * m;
      }
      return m;
    }
    if (!j.is_object()) {
      fail(where, std::string("expected an object or an array of steps, got ") + j.type_name());
    }
    object(j, where, {"translate", "rotate", "scale", "matrix"});
    if (j.contains("matrix") && j.size() > 1) {
      fail(where, "'matrix' cannot be combined with translate, rotate or scale");
    }
    return transform_step(j, where);
  }

  glm::dmat4 transform_step(const Json& j, const std::string& where) {
    glm::dmat4 m(1.0);
    if (j.contains("matrix")) return matrix(j["matrix"], where + ".matrix");
    if (j.contains("translate")) m = glm::translate(m, vec3(j["translate"], where + ".translate"));
    if (j.contains("rotate")) m *= rotation(j["rotate"], where + ".rotate");
    if (j.contains("scale")) {
      const std::string w = where + ".scale";
      const Json& s = j["scale"];
      if (!s.is_number() && !s.is_array()) {
        fail(w, std::string("expected a number or an array of 3 numbers, got ") + s.type_name());
      }
      const glm::dvec3 f = s.is_number() ? glm::dvec3(number(s, w)) : vec3(s, w);
      if (f.x == 0 || f.y == 0 || f.z == 0) fail(w, "must not be zero");
      m = glm::scale(m, f);
    }
    return m;
  }

  glm::dmat4 rotation(const Json& j, const std::string& where) {
    glm::dvec3 axis;
    double degrees = 0;
    if (j.is_object()) {
      object(j, where, {"axis", "degrees"});
      axis = vec3(required(j, where, "axis"), where + ".axis");
      degrees = number(required(j, where, "degrees"), where + ".degrees");
    } else if (j.is_array() && j.size() == 4) {
      axis = {number(j[0], item(where, 0)), number(j[1], item(where, 1)),
              number(j[2], item(where, 2))};
      degrees = number(j[3], item(where, 3));
    } else {
      fail(where,
           std::string(
               "expected {\"axis\": [x, y, z], \"degrees\": d} or [x, y, z, degrees], got ") +
               (j.is_array() ? std::to_string(j.size()) + " values" : j.type_name()));
    }
    if (glm::length(axis) == 0) fail(where, "the rotation axis must not be zero");
    return glm::rotate(glm::dmat4(1.0), glm::radians(degrees), glm::normalize(axis));
  }

  // 16 numbers, row-major (as written on paper: the first four are the first row).
  glm::dmat4 matrix(const Json& j, const std::string& where) {
    if (!j.is_array() || j.size() != 16) {
      fail(where, std::string("expected an array of 16 numbers (row-major), got ") +
                      (j.is_array() ? std::to_string(j.size()) + " values" : j.type_name()));
    }
    glm::dmat4 m;
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col < 4; ++col) {
        const size_t i = static_cast<size_t>(row * 4 + col);
        m[col][row] = number(j[i], item(where, i));
      }
    }
    if (glm::row(m, 3) != glm::dvec4(0, 0, 0, 1)) {
      fail(where, "the last row must be 0, 0, 0, 1 (only affine transforms)");
    }
    if (glm::determinant(m) == 0) fail(where, "the matrix is singular");
    return m;
  }

  Camera read_camera(const Json& j, const std::string& where) {
    object(j, where, {"eye", "target", "up", "fovy", "ortho", "near", "far"});
    Camera c;
    c.eye = vec3(required(j, where, "eye"), where + ".eye");
    c.target = vec3(required(j, where, "target"), where + ".target");
    if (j.contains("up")) c.up = vec3(j["up"], where + ".up");
    if (j.contains("fovy") && j.contains("ortho")) {
      fail(where, "give either 'fovy' or 'ortho', not both");
    }
    if (j.contains("fovy")) {
      c.fovy = number(j["fovy"], where + ".fovy");
      if (!(c.fovy > 0 && c.fovy < 180)) fail(where + ".fovy", "must be in (0, 180)");
    }
    if (j.contains("ortho")) {
      c.projection = Projection::kOrthographic;
      c.ortho = positive(j["ortho"], where + ".ortho");
    }
    if (j.contains("near")) c.near = positive(j["near"], where + ".near");
    if (j.contains("far")) c.far = number(j["far"], where + ".far");
    if (c.far <= c.near) {
      fail(where + ".far", "must be greater than near (" + std::to_string(c.near) + ")");
    }
    const glm::dvec3 d = c.target - c.eye;
    if (glm::length(d) == 0) fail(where + ".target", "must differ from eye");
    if (glm::length(c.up) == 0 || glm::length(glm::cross(glm::normalize(d), c.up)) < 1e-9) {
      fail(where + ".up", "must not be zero or parallel to the view direction");
    }
    return c;
  }

  void read_light(const Json& j, const std::string& where) {
    object(j, where, {"direction", "color", "ambient"});
    DirectionalLight& l = scene_.light;
    if (j.contains("direction")) {
      const glm::dvec3 d = vec3(j["direction"], where + ".direction");
      if (glm::length(d) == 0) fail(where + ".direction", "must not be zero");
      l.direction = glm::vec3(d);
    }
    if (j.contains("color")) {
      const glm::dvec3 c = vec3(j["color"], where + ".color");
      if (c.x < 0 || c.y < 0 || c.z < 0) fail(where + ".color", "must not be negative");
      l.color = glm::vec3(c);
    }
    if (j.contains("ambient")) {
      const double a = number(j["ambient"], where + ".ambient");
      if (a < 0 || a > 1) fail(where + ".ambient", "must be in [0, 1]");
      l.ambient = static_cast<float>(a);
    }
  }

  void read_point_lights(const Json& j, const std::string& where) {
    array(j, where, "point lights");
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string w = item(where, i);
      object(j[i], w, {"position", "color", "intensity"});
      PointLight l;
      l.position = float3(required(j[i], w, "position"), w + ".position");
      if (j[i].contains("color")) {
        const glm::dvec3 c = vec3(j[i]["color"], w + ".color");
        if (c.x < 0 || c.y < 0 || c.z < 0) fail(w + ".color", "must not be negative");
        l.color = glm::vec3(c);
      }
      if (j[i].contains("intensity")) {
        const double v = number(j[i]["intensity"], w + ".intensity");
        if (v < 0) fail(w + ".intensity", "must be >= 0");
        l.intensity = static_cast<float>(v);
      }
      scene_.point_lights.push_back(l);
    }
  }

  std::string path_;
  const FileAccess& files_;
  Scene scene_;
  std::map<std::string, uint32_t> mesh_index_, material_index_;
};

}  // namespace

Scene read_scene_json(const std::string& path, std::string_view text, const FileAccess& files) {
  return SceneReader(path, files).read(parse_strict_json<Json>(path, text, /*comments=*/true));
}

}  // namespace vsd::io
