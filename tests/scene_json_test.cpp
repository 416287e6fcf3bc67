// Scene JSON (docs/scene-format.md): the example scenes load as documented, transforms compose as
// documented, and every bad scene ends in a vsd::Error naming the file and the JSON element.
#include <gtest/gtest.h>

#include <unistd.h>
#include "test_util.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace fs = std::filesystem;

namespace {

class SceneJsonTest : public vsd::test::ScratchDirTest {
 protected:
  // Loads `json` written as scene.json and returns the vsd::Error's message.
  std::string error_of(const std::string& json) {
    const std::string path = write("scene.json", json);
    try {
      vsd::load_scene(path);
    } catch (const vsd::Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "expected a vsd::Error for " << json;
    return "";
  }

  // The message must be "<path>: " + expected (or begin so, if `prefix_only`).
  void expect_error(const std::string& json, const std::string& expected, bool prefix_only = true) {
    SCOPED_TRACE(json);
    const std::string message = error_of(json);
    const std::string want = (dir_ / "scene.json").string() + ": " + expected;
    if (prefix_only) {
      EXPECT_EQ(message.substr(0, want.size()), want) << "message: " << message;
    } else {
      EXPECT_EQ(message, want);
    }
  }
};

constexpr const char* kTriangle =
    R"("tri": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 2]]})";

std::string scene_with_object(const std::string& object) {
  return std::string(R"({"meshes": {)") + kTriangle + R"(}, "objects": [)" + object + "]}";
}

void expect_mat_near(const glm::mat4& a, const glm::mat4& b) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-5) << "[" << c << "][" << r << "]";
  }
}

TEST_F(SceneJsonTest, LoadsTwoBoxesExample) {
  const vsd::Scene s = vsd::load_scene(std::string(VSD_SOURCE_DIR) + "/scenes/two_boxes.json");
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].name, "box");
  EXPECT_EQ(s.meshes[0].face_count(), 6u);
  EXPECT_EQ(s.meshes[0].face_size(0), 4u);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].kind, vsd::Object::Kind::kMesh);
  EXPECT_EQ(s.objects[1].mesh, 0u);
  EXPECT_EQ(s.face_count(), 12u);
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.materials[*s.objects[0].material].name, "red");
  EXPECT_EQ(s.materials[*s.objects[1].material].name, "blue");
  expect_mat_near(s.objects[0].transform, glm::translate(glm::mat4(1.0f), {-0.6f, 0, 0}));
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_DOUBLE_EQ(s.camera->fovy, 40.0);
  EXPECT_DOUBLE_EQ(s.camera->near, 0.5);
  EXPECT_EQ(s.camera->projection, vsd::Projection::kPerspective);
  EXPECT_FLOAT_EQ(s.light.ambient, 0.15f);
}

TEST_F(SceneJsonTest, LoadsVillageExampleWithObjAndMtl) {
  const vsd::Scene s = vsd::load_scene(std::string(VSD_SOURCE_DIR) + "/scenes/village.json");
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].name, "house");
  EXPECT_EQ(s.meshes[0].face_count(), 9u);
  EXPECT_EQ(s.meshes[0].face_size(0), 4u);  // walls are quads
  EXPECT_EQ(s.meshes[0].face_size(5), 3u);  // the roof is triangles
  // Materials: default, walls and roof from house.mtl (in the order the OBJ uses them), grass.
  const vsd::Mesh& house = s.meshes[0];
  EXPECT_EQ(s.materials[house.face_material[0]].name, "walls");
  EXPECT_EQ(s.materials[house.face_material[8]].name, "roof");
  EXPECT_EQ(s.materials[house.face_material[8]].base_color, glm::vec3(0.6f, 0.15f, 0.1f));
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.materials[*s.objects[0].material].name, "grass");
  EXPECT_EQ(s.face_count(), 1u + 9u + 9u);
}

TEST_F(SceneJsonTest, TransformForms) {
  const std::string path = write("scene.json", std::string(R"({"meshes": {)") + kTriangle + R"(},
    "objects": [
      {"mesh": "tri", "transform": {"scale": 2, "translate": [1, 2, 3],
                                    "rotate": {"axis": [0, 0, 2], "degrees": 90}}},
      {"mesh": "tri", "transform": [{"translate": [1, 2, 3]}, {"rotate": [0, 0, 1, 90]},
                                    {"scale": [2, 2, 2]}]},
      {"mesh": "tri", "transform": {"matrix": [1, 0, 0, 5,
                                               0, 1, 0, 6,
                                               0, 0, 1, 7,
                                               0, 0, 0, 1]}},
      {"mesh": "tri", "transform": {"scale": [1, -1, 1]}}
    ]})");
  const vsd::Scene s = vsd::load_scene(path);
  ASSERT_EQ(s.objects.size(), 4u);
  const glm::mat4 t = glm::translate(glm::mat4(1.0f), {1, 2, 3});
  const glm::mat4 r = glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), {0, 0, 1});
  const glm::mat4 k = glm::scale(glm::mat4(1.0f), {2, 2, 2});
  // Object form: scale, then rotate, then translate, whatever the key order.
  expect_mat_near(s.objects[0].transform, t * r * k);
  // Array form: in the order listed.
  expect_mat_near(s.objects[1].transform, k * r * t);
  // Row-major matrix: the translation is the last column.
  EXPECT_EQ(glm::vec3(s.objects[2].transform[3]), glm::vec3(5, 6, 7));
  EXPECT_EQ(s.objects[3].transform[1][1], -1.0f);
}

TEST_F(SceneJsonTest, CameraLightBackgroundAndDefaultMaterial) {
  const std::string path = write("scene.json", std::string(R"({
    // comments are allowed
    "meshes": {)") + kTriangle + R"(},
    "materials": {"default": {"base_color": [1, 0, 0]}, "glass": {"opacity": 0.25}},
    "objects": [{"mesh": "tri"}, {"sphere": {"center": [0, 0, -3], "radius": 1}, "material": "glass"}],
    "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "ortho": 2.5, "near": 1, "far": 9},
    "light": {"direction": [0, -1, 0], "color": [2, 2, 2], "ambient": 0.3},
    "background": [0.5, 0.25, 0]
  })");
  const vsd::Scene s = vsd::load_scene(path);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].base_color, glm::vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(s.materials[1].opacity, 0.25f);
  EXPECT_EQ(s.materials[1].base_color, vsd::Material{}.base_color);
  EXPECT_EQ(s.objects[1].material, 1u);
  EXPECT_FALSE(s.objects[0].material.has_value());
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->projection, vsd::Projection::kOrthographic);
  EXPECT_DOUBLE_EQ(s.camera->ortho, 2.5);
  EXPECT_DOUBLE_EQ(s.camera->far, 9.0);
  EXPECT_EQ(s.camera->up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.light.direction, glm::vec3(0, -1, 0));
  EXPECT_EQ(s.light.color, glm::vec3(2, 2, 2));
  EXPECT_EQ(s.background, glm::vec3(0.5f, 0.25f, 0));
  EXPECT_EQ(s.face_count(), 2u);
}

TEST_F(SceneJsonTest, MeshFilesAreRelativeToTheJsonFolder) {
  fs::create_directories(dir_ / "meshes");
  write("meshes/quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const std::string path = write(
      "scene.json", R"({"meshes": {"quad": "meshes/quad.off"}, "objects": [{"mesh": "quad"}]})");
  const vsd::Scene s = vsd::load_scene(path);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].face_size(0), 4u);
}

TEST_F(SceneJsonTest, KeysGivenTwiceAreErrors) {
  // nlohmann::json would keep the last one silently.
  expect_error(R"({"objects": [], "objects": []})", "the top level: duplicate key 'objects'",
               false);
  expect_error(scene_with_object(R"({"mesh": "tri", "material": "a", "material": "b"})"),
               "objects[0]: duplicate key 'material'", false);
  expect_error(std::string(R"({"meshes": {)") + kTriangle + ", " + kTriangle +
                   R"(}, "objects": [{"mesh": "tri"}]})",
               "meshes: duplicate key 'tri'", false);
  // The same key in two objects is fine.
  const std::string path =
      write("ok.json", scene_with_object(R"({"mesh": "tri"}, {"mesh": "tri"})"));
  EXPECT_EQ(vsd::load_scene(path).objects.size(), 2u);
}

TEST_F(SceneJsonTest, DeepNestingIsRefusedQuickly) {
  // CSG nested thousands of levels deep: every level's element path is a string of the path so
  // far, so reading it took time and memory quadratic in the depth (8000 levels: 13 s, 800 MB).
  auto nested = [](int levels) {
    std::string open, close;
    for (int i = 0; i < levels; ++i) {
      open += R"({"union": [)";
      close += R"(, {"sphere": {"center": [1, 0, 0], "radius": 1}}]})";
    }
    return R"({"objects": [{"csg": )" + open + R"({"sphere": {"center": [0, 0, 0], "radius": 1}})" +
           close + "}]}";
  };
  const std::string message = error_of(nested(20000));
  vsd::test::expect_contains(message, "nested deeper than 256 levels");
  EXPECT_LT(message.size(), 300u) << message;
  // Plain arrays too.
  const std::string arrays =
      error_of(R"({"objects": )" + std::string(300, '[') + std::string(300, ']') + "}");
  vsd::test::expect_contains(arrays, ": objects[0][0][0]");
  vsd::test::expect_contains(arrays, "[0][0]: nested deeper than 256 levels");
  EXPECT_LT(arrays.size(), 300u) << arrays;
  // 100 levels of CSG are fine.
  const std::string path = write("deep.json", nested(100));
  EXPECT_EQ(vsd::load_scene(path).objects.size(), 1u);
}

TEST_F(SceneJsonTest, NumbersBeyondTheirTypeSayWhat) {
  // 2^64 - 1 was reported as "index -1"; 1e39 as "inf" and without the file's name.
  expect_error(std::string(R"({"meshes": {"t": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],)") +
                   R"( "faces": [[0, 1, 18446744073709551615]]}}, "objects": [{"mesh": "t"}]})",
               "meshes.t.faces[0][2]: index 18446744073709551615 out of range (0..2)", false);
  expect_error(std::string(R"({"meshes": {"t": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],)") +
                   R"( "faces": [[0, 1, -3]]}}, "objects": [{"mesh": "t"}]})",
               "meshes.t.faces[0][2]: index -3 out of range (0..2)", false);
  expect_error(
      std::string(R"({"meshes": {"t": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 1e39]],)") +
          R"( "faces": [[0, 1, 2]]}}, "objects": [{"mesh": "t"}]})",
      "meshes.t.positions[2][2]: 1e+39 is beyond the float range", true);
  expect_error(R"({"objects": [{"sphere": {"center": [0, 0, 0], "radius": 1e300}}]})",
               "objects[0].sphere.radius: 1e+300 is beyond the float range", true);
}

TEST_F(SceneJsonTest, MessagesQuoteTheFileShort) {
  // A 300 KB key or name was quoted whole: one error line of 300 KB.
  const std::string name(300000, 'k');
  for (const std::string& json : {R"({")" + name + R"(": 1, "objects": []})",
                                  std::string(R"({"objects": [{"mesh": ")") + name + R"("}]})",
                                  R"({"meshes": {")" + name + R"(": 3}, "objects": []})"}) {
    const std::string message = error_of(json);
    EXPECT_LT(message.size(), 300u) << message.substr(0, 300);
    vsd::test::expect_contains(message, "kkkkkkkk...");
  }
}

TEST_F(SceneJsonTest, MalformedJson) {
  expect_error("{\"objects\": [\n  {\"mesh\": }\n]}", "malformed JSON at line 2, column ");
  expect_error("", "malformed JSON at line 1, column ");
  expect_error("[1, 2]", "expected an object, got array", false);
}

TEST_F(SceneJsonTest, UnknownNames) {
  expect_error(scene_with_object(R"({"mesh": "teapot"})"),
               "objects[0].mesh: unknown mesh 'teapot' (known: tri)", false);
  expect_error(scene_with_object(R"({"mesh": "tri"}, {"mesh": "tri", "material": "gold"})"),
               "objects[1].material: unknown material 'gold' (known: default)", false);
  expect_error(scene_with_object(R"({"mesh": "tri", "transfrom": {}})"),
               "objects[0].transfrom: unknown field (expected one of: mesh, sphere, plane, csg, "
               "transform, material, dynamic)",
               false);
  expect_error(R"({"objects": [], "lights": {}})", "lights: unknown field");
}

TEST_F(SceneJsonTest, BadTransforms) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"scale": 0})", "objects[0].transform.scale: must not be zero"},
      {R"({"scale": [1, 0, 1]})", "objects[0].transform.scale: must not be zero"},
      {R"({"scale": "big"})",
       "objects[0].transform.scale: expected a number or an array of 3 numbers, got string"},
      {R"({"translate": [1, 2]})",
       "objects[0].transform.translate: expected an array of 3 numbers, got 2 values"},
      {R"({"translate": [1, "x", 2]})",
       "objects[0].transform.translate[1]: expected a number, got string"},
      {R"({"rotate": {"axis": [0, 0, 0], "degrees": 10}})",
       "objects[0].transform.rotate: the rotation axis must not be zero"},
      {R"({"rotate": [0, 1, 0]})", "objects[0].transform.rotate: expected {\"axis\""},
      {R"({"rotate": {"axis": [0, 1, 0]}})",
       "objects[0].transform.rotate: missing required field 'degrees'"},
      {R"({"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0]})",
       "objects[0].transform.matrix: expected an array of 16 numbers (row-major), got 15 values"},
      {R"({"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1]})",
       "objects[0].transform.matrix: the last row must be 0, 0, 0, 1"},
      {R"({"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]})",
       "objects[0].transform.matrix: the matrix is singular"},
      {R"({"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "scale": 2})",
       "objects[0].transform: 'matrix' cannot be combined with translate, rotate or scale"},
      {R"([{"scale": 2, "translate": [1, 1, 1]}])",
       "objects[0].transform[0]: a transform step has exactly one of"},
      {R"({"shear": 1})", "objects[0].transform.shear: unknown field"},
      {R"("identity")",
       "objects[0].transform: expected an object or an array of steps, got string"},
  };
  for (const auto& [transform, expected] : cases) {
    expect_error(scene_with_object(R"({"mesh": "tri", "transform": )" + transform + "}"), expected);
  }
}

TEST_F(SceneJsonTest, MissingRequiredFields) {
  expect_error(R"({"meshes": {}})", "missing required field 'objects'", false);
  expect_error(scene_with_object(R"({"transform": {"scale": 2}})"),
               "objects[0]: missing required field 'mesh', 'sphere', 'plane' or 'csg'", false);
  expect_error(
      scene_with_object(R"({"mesh": "tri", "sphere": {"center": [0, 0, 0], "radius": 1}})"),
      "objects[0]: give exactly one of 'mesh', 'sphere', 'plane', 'csg'", false);
  expect_error(scene_with_object(R"({"sphere": {"center": [0, 0, 0]}})"),
               "objects[0].sphere: missing required field 'radius'", false);
  expect_error(R"({"objects": [], "camera": {"target": [0, 0, 0]}})",
               "camera: missing required field 'eye'", false);
  expect_error(R"({"meshes": {"q": {"faces": [[0, 1, 2]]}}, "objects": []})",
               "meshes.q: missing required field 'positions'", false);
}

TEST_F(SceneJsonTest, DynamicObjects) {
  const vsd::Scene s = vsd::load_scene(
      write("scene.json", std::string(R"({"meshes": {)") + kTriangle + R"(}, "objects": [
        {"mesh": "tri"}, {"mesh": "tri", "dynamic": true}, {"mesh": "tri", "dynamic": false}]})"));
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_FALSE(s.objects[0].dynamic);
  EXPECT_TRUE(s.objects[1].dynamic);
  EXPECT_FALSE(s.objects[2].dynamic);
}

TEST_F(SceneJsonTest, WrongTypesAndValues) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"objects": {}})", "objects: expected an array of objects, got object"},
      {R"({"objects": [3]})", "objects[0]: expected an object, got number"},
      {scene_with_object(R"({"mesh": 3})"), "objects[0].mesh: expected a string, got number"},
      {scene_with_object(R"({"mesh": "tri", "dynamic": 1})"),
       "objects[0].dynamic: expected true or false, got number"},
      {scene_with_object(R"({"mesh": "tri", "dynamic": "yes"})"),
       "objects[0].dynamic: expected true or false, got string"},
      {scene_with_object(R"({"sphere": {"center": [0, 0, 0], "radius": "1"}})"),
       "objects[0].sphere.radius: expected a number, got string"},
      {scene_with_object(R"({"sphere": {"center": [0, 0, 0], "radius": -1}})"),
       "objects[0].sphere.radius: must be > 0"},
      {R"({"meshes": {"q": 7}, "objects": []})",
       "meshes.q: expected a file name or an object with positions and faces, got number"},
      {R"({"meshes": [], "objects": []})",
       "meshes: expected an object of named entries, got array"},
      {R"({"meshes": {"q": {"positions": [[0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 2]]}},
           "objects": []})",
       "meshes.q.positions[0]: expected an array of 3 numbers, got 2 values"},
      {R"({"meshes": {"q": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 9]]}},
           "objects": []})",
       "meshes.q.faces[0][2]: index 9 out of range (0..2)"},
      {R"({"meshes": {"q": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1]]}},
           "objects": []})",
       "meshes.q.faces[0]: a face needs at least 3 corners (got 2)"},
      {R"({"meshes": {"q": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1.5, 2]]}},
           "objects": []})",
       "meshes.q.faces[0][1]: expected an integer vertex index, got 1.5"},
      {R"({"meshes": {"q": {"positions": [[0, 0, 0]], "faces": []}}, "objects": []})",
       "meshes.q.faces: must not be empty"},
      {R"({"materials": {"m": {"base_color": [1, 2, 0]}}, "objects": []})",
       "materials.m.base_color[1]: must be in [0, 1]"},
      {R"({"materials": {"m": {"opacity": 1.5}}, "objects": []})",
       "materials.m.opacity: must be in [0, 1]"},
      {R"({"objects": [], "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fovy": 200}})",
       "camera.fovy: must be in (0, 180)"},
      {R"({"objects": [], "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fovy": 40, "ortho": 2}})",
       "camera: give either 'fovy' or 'ortho', not both"},
      {R"({"objects": [], "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "near": 5, "far": 2}})",
       "camera.far: must be greater than near"},
      {R"({"objects": [], "camera": {"eye": [0, 0, 5], "target": [0, 0, 5]}})",
       "camera.target: must differ from eye"},
      {R"({"objects": [], "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 0, 1]}})",
       "camera.up: must not be zero or parallel to the view direction"},
      {R"({"objects": [], "light": {"direction": [0, 0, 0]}})",
       "light.direction: must not be zero"},
      {R"({"objects": [], "light": {"ambient": 2}})", "light.ambient: must be in [0, 1]"},
      {R"({"objects": [], "background": "black"})",
       "background: expected an array of 3 numbers, got string"},
      {R"({"objects": [], "background": [0, 0, 1e999]})", "malformed JSON"},
  };
  for (const auto& [json, expected] : cases) expect_error(json, expected);
}

TEST_F(SceneJsonTest, MeshFileErrorsNameBothFiles) {
  const std::string bad = write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  expect_error(R"({"meshes": {"b": "bad.off"}, "objects": [{"mesh": "b"}]})",
               "meshes.b: " + bad + ":6: face 0 index 3 out of range (0..2)", false);
  const std::string missing = (dir_ / "missing.obj").string();
  expect_error(R"({"meshes": {"m": "missing.obj"}, "objects": []})",
               "meshes.m: " + missing + ": cannot open: No such file or directory", false);
  expect_error(R"({"meshes": {"s": "other.json"}, "objects": []})", "meshes.s: ");
}

TEST_F(SceneJsonTest, RayTracingMaterialsAndPointLights) {
  const vsd::Scene s = vsd::load_scene(write("scene.json", std::string(R"({
    "meshes": {)") + kTriangle + R"(},
    "materials": {"glass": {"transmission": 0.9, "ior": 1.33}, "mirror": {"reflectivity": 0.7}},
    "objects": [{"mesh": "tri", "material": "glass"}],
    "point_lights": [{"position": [1, 2, 3], "color": [1, 0.5, 0], "intensity": 8},
                     {"position": [0, 5, 0]}]})"));
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_FLOAT_EQ(s.materials[1].transmission, 0.9f);
  EXPECT_FLOAT_EQ(s.materials[1].ior, 1.33f);
  EXPECT_FLOAT_EQ(s.materials[1].reflectivity, 0.0f);
  EXPECT_FLOAT_EQ(s.materials[2].reflectivity, 0.7f);
  EXPECT_FLOAT_EQ(s.materials[2].ior, 1.5f);
  ASSERT_EQ(s.point_lights.size(), 2u);
  EXPECT_EQ(s.point_lights[0].position, glm::vec3(1, 2, 3));
  EXPECT_EQ(s.point_lights[0].color, glm::vec3(1, 0.5f, 0));
  EXPECT_FLOAT_EQ(s.point_lights[0].intensity, 8.0f);
  EXPECT_EQ(s.point_lights[1].color, glm::vec3(1));
  EXPECT_FLOAT_EQ(s.point_lights[1].intensity, 1.0f);
}

TEST_F(SceneJsonTest, BadRayTracingFields) {
  auto with = [](const std::string& extra) {
    return std::string(R"({"meshes": {)") + kTriangle + R"(}, "objects": [{"mesh": "tri"}], )" +
           extra + "}";
  };
  expect_error(with(R"("materials": {"glass": {"ior": 0.9}})"), "materials.glass.ior: must be >= 1",
               false);
  expect_error(with(R"("materials": {"m": {"reflectivity": 1.5}})"),
               "materials.m.reflectivity: must be in [0, 1]", false);
  expect_error(with(R"("materials": {"m": {"transmission": -0.1}})"),
               "materials.m.transmission: must be in [0, 1]", false);
  expect_error(with(R"("materials": {"m": {"reflectivity": 0.6, "transmission": 0.6}})"),
               "materials.m: reflectivity + transmission must be <= 1", false);
  expect_error(with(R"("point_lights": [{"color": [1, 1, 1]}])"),
               "point_lights[0]: missing required field 'position'", false);
  expect_error(with(R"("point_lights": [{"position": [0, 1, 0], "intensity": -2}])"),
               "point_lights[0].intensity: must be >= 0", false);
  expect_error(with(R"("point_lights": [{"position": [0, 1, 0], "colour": [1, 1, 1]}])"),
               "point_lights[0].colour: unknown field", true);
  expect_error(with(R"("point_lights": {})"),
               "point_lights: expected an array of point lights, got object", false);
}

}  // namespace

TEST_F(SceneJsonTest, Planes) {
  const std::string path = write("scene.json", R"({
    "materials": {"red": {"base_color": [1, 0, 0]}},
    "objects": [{"plane": {}},
                {"plane": {"point": [1, 2, 3], "normal": [0, 0, -2]}, "material": "red",
                 "transform": {"translate": [0, 1, 0]}},
                {"sphere": {"center": [0, 0, 0], "radius": 1}}]
  })");
  const vsd::Scene s = vsd::load_scene(path);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].kind, vsd::Object::Kind::kPlane);
  EXPECT_EQ(s.objects[0].plane.point, glm::vec3(0));
  EXPECT_EQ(s.objects[0].plane.normal, glm::vec3(0, 1, 0));
  EXPECT_EQ(s.objects[1].plane.point, glm::vec3(1, 2, 3));
  EXPECT_EQ(s.objects[1].plane.normal, glm::vec3(0, 0, -2));
  EXPECT_EQ(s.objects[1].material, 1u);
  EXPECT_EQ(glm::vec3(s.objects[1].transform[3]), glm::vec3(0, 1, 0));
  EXPECT_EQ(s.face_count(), 3u);
  EXPECT_EQ(s.bounds().max, glm::dvec3(1));  // the sphere's alone
}

TEST_F(SceneJsonTest, BadPlanes) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"plane": {"normal": [0, 0, 0]}})",
       "objects[0].plane.normal: must be finite and not zero"},
      {R"({"plane": {"normal": [0, 1e-50, 0]}})",
       "objects[0].plane.normal: must be finite and not zero"},
      {R"({"plane": {"normal": [0, 1e50, 0]}})",
       "objects[0].plane.normal: must be finite and not zero"},
      {R"({"plane": {"normal": [0, 1]}})",
       "objects[0].plane.normal: expected an array of 3 numbers, got 2 values"},
      {R"({"plane": {"point": [0, "up", 0]}})",
       "objects[0].plane.point[1]: expected a number, got string"},
      {R"({"plane": {"nromal": [0, 1, 0]}})",
       "objects[0].plane.nromal: unknown field (expected one of: point, normal)"},
      {R"({"plane": 1})", "objects[0].plane: expected an object, got number"},
      {R"({"plane": {}, "mesh": "tri"})",
       "objects[0]: give exactly one of 'mesh', 'sphere', 'plane', 'csg'"},
  };
  for (const auto& [object, expected] : cases) {
    expect_error(scene_with_object(object), expected, false);
  }
}
