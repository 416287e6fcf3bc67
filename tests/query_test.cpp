// vsd::SceneQuery: first hit (face, object, t, point, normal, barycentrics) between tnear and tmax,
// occlusion, every hit along a ray, line of sight, visible faces, the batch versions into spans,
// their arenas, threads and errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <thread>

#include <tbb/task_arena.h>
#include <tbb/task_scheduler_observer.h>
#include <glm/gtc/matrix_transform.hpp>

#include "algorithms/raycast/query_rays.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/query.hpp"

namespace vsd {
namespace {

// The cube [-1, 1]^3, outward-facing quads; face 1 is +x, face 5 is +z.
Scene cube() {
  Scene s;
  test::add_mesh_object(s, test::box_mesh());
  return s;
}

TEST(RayCastQuery, FirstHitReportsFacePointNormalAndBarycentrics) {
  const Scene s = cube();
  const SceneQuery q(s);
  const RayHit h = q.first_hit({{0.25, -0.5, 5}, {0, 0, -2}});
  ASSERT_TRUE(h.hit());
  EXPECT_EQ(h.face, 5);
  EXPECT_NEAR(h.t, 2.0, 1e-6);  // in units of the direction's length
  EXPECT_NEAR(glm::length(h.point - glm::dvec3(0.25, -0.5, 1)), 0.0, 1e-6);
  EXPECT_NEAR(glm::length(h.normal - glm::dvec3(0, 0, 1)), 0.0, 1e-6);
  EXPECT_EQ(h.barycentric, glm::dvec2(0.0));  // a quad has none (triangles: the next test)
  EXPECT_EQ(h.object, 0);
  // From inside, the far wall; beyond tmax, nothing.
  const RayHit inside = q.first_hit({{0, 0, 0}, {1, 0, 0}});
  EXPECT_EQ(inside.face, 1);
  EXPECT_NEAR(inside.t, 1.0, 1e-6);
  EXPECT_FALSE(q.first_hit({{0.25, -0.5, 5}, {0, 0, -1}, 0, 3.9}).hit());
  EXPECT_TRUE(q.first_hit({{0.25, -0.5, 5}, {0, 0, -1}, 0, 4.0}).hit());  // tmax is inclusive
  // tnear is inclusive too, and skips what lies before it: from outside, the far side.
  EXPECT_EQ(q.first_hit({{0.25, -0.5, 5}, {0, 0, -1}, 4.0, 10}).face, 5);
  EXPECT_EQ(q.first_hit({{0.25, -0.5, 5}, {0, 0, -1}, 4.5, 10}).face, 4);
  // Behind the origin with a negative tnear: the whole line's first crossing.
  const RayHit behind = q.first_hit({{0, 0, 0}, {1, 0, 0}, -INFINITY, INFINITY});
  EXPECT_EQ(behind.face, 0);
  EXPECT_NEAR(behind.t, -1.0, 1e-6);
  EXPECT_FALSE(q.first_hit({{0, 0, 5}, {0, 0, 0}}).hit());  // zero direction
  // No hit, never an error: tnear > tmax, a NaN bound, a non-finite origin.
  EXPECT_FALSE(q.first_hit({{0, 0, 5}, {0, 0, -1}, 5, 3}).hit());
  EXPECT_FALSE(q.first_hit({{0, 0, 5}, {0, 0, -1}, NAN, 10}).hit());
  EXPECT_FALSE(q.first_hit({{0, 0, 5}, {0, 0, -1}, 0, NAN}).hit());
  EXPECT_FALSE(q.occluded({{0, 0, 5}, {0, 0, -1}, 5, 3}));
  EXPECT_FALSE(q.first_hit({{INFINITY, 0, 5}, {0, 0, -1}}).hit());
}

// The object beside the face: its index in Scene::objects, faces counted across objects.
TEST(RayCastQuery, HitsNameTheirObject) {
  Scene s;
  test::add_mesh_object(s, test::box_mesh());  // object 0, faces 0..5
  Object ball;
  ball.kind = Object::Kind::kSphere;
  ball.sphere = {{5, 0, 0}, 1};
  s.objects.push_back(ball);         // object 1, face 6
  test::add_mesh_object(s, Mesh{});  // object 2: no faces
  test::add_mesh_object(s, test::box_mesh(), glm::translate(glm::mat4(1.0f), {10, 0, 0}));
  const SceneQuery q(s);  // object 3, faces 7..12
  const RayHit a = q.first_hit({{0, 0, 5}, {0, 0, -1}});
  const RayHit b = q.first_hit({{5, 0, 5}, {0, 0, -1}});
  const RayHit c = q.first_hit({{10, 0, 5}, {0, 0, -1}});
  EXPECT_EQ(std::pair(a.face, a.object), std::pair(5, 0));
  EXPECT_EQ(std::pair(b.face, b.object), std::pair(6, 1));
  EXPECT_EQ(std::pair(c.face, c.object), std::pair(12, 3));
  EXPECT_EQ(q.first_hit({{20, 0, 5}, {0, 0, -1}}).object, -1);
}

// Every crossing, sorted by t: the cube in and out (once each, also through its edges and
// vertices), a sphere at both roots, an infinite plane, a CSG object at its result's boundaries
// only; tnear and tmax bound them inclusively.
TEST(RayCastQuery, AllHitsListEveryCrossingInOrder) {
  Scene s;
  test::add_mesh_object(s, test::box_mesh());  // faces 0..5
  Object ball;
  ball.kind = Object::Kind::kSphere;
  ball.sphere = {{0, 0, -5}, 1};
  s.objects.push_back(ball);  // face 6
  Object ground;
  ground.kind = Object::Kind::kPlane;
  ground.plane = {{0, 0, -10}, {0, 0, 1}};
  s.objects.push_back(ground);  // face 7
  // A box [-1, 1] x [-1, 1] x [-18, -14] minus a box through its middle z in [-17, -15]: faces
  // 8..13 and 14..19.
  Object cut;
  cut.kind = Object::Kind::kCsg;
  CsgNode diff, outer, inner;
  diff.op = CsgNode::Op::kDifference;
  diff.left = 1, diff.right = 2;
  outer.op = inner.op = CsgNode::Op::kBox;
  outer.min = {-1, -1, -18}, outer.max = {1, 1, -14};
  inner.min = {-2, -2, -17}, inner.max = {2, 2, -15};
  cut.csg.nodes = {diff, outer, inner};
  s.objects.push_back(cut);
  validate(s);
  const SceneQuery q(s);
  std::vector<RayHit> hits;
  q.all_hits({{0.25, 0.5, 5}, {0, 0, -1}}, hits);
  const std::vector<std::pair<int32_t, double>> want = {{5, 4},
                                                        {4, 6},
                                                        {6, 10 - std::sqrt(0.6875)},
                                                        {6, 10 + std::sqrt(0.6875)},
                                                        {7, 15},
                                                        {13, 19},
                                                        {12 + 6 + 1, 20},
                                                        {18, 22},
                                                        {12, 23}};
  ASSERT_EQ(hits.size(), want.size());
  for (size_t i = 0; i < hits.size(); ++i) {
    EXPECT_EQ(hits[i].face, want[i].first) << i;
    EXPECT_NEAR(hits[i].t, want[i].second, 1e-5) << i;
  }
  EXPECT_EQ(hits[7].object, 3);
  // A CSG boundary from the subtracted box faces the ray's side outside the result.
  EXPECT_NEAR(hits[6].normal.z, -1, 1e-9);
  // The first of them is first_hit; tnear and tmax cut the list, inclusively.
  EXPECT_EQ(q.first_hit({{0.25, 0.5, 5}, {0, 0, -1}}).face, hits[0].face);
  q.all_hits({{0.25, 0.5, 5}, {0, 0, -1}, 6, 15}, hits);
  ASSERT_EQ(hits.size(), 4u);
  EXPECT_EQ(hits.front().face, 4);
  EXPECT_EQ(hits.back().face, 7);
  // Through the cube's vertices (along its diagonal), its edges, its quads' diagonals: once in,
  // once out.
  struct Line {
    glm::dvec3 o, d;
    double tmax, enter, leave;
  };
  for (const Line& l :
       {Line{{-3, -3, -3}, {1, 1, 1}, 4, 2, 4}, Line{{3, 3, 0.3}, {-1, -1, 0}, 5, 2, 4},
        Line{{0, 0, 5}, {0, 0, -1}, 7, 4, 6}}) {
    q.all_hits({l.o, l.d, 0, l.tmax}, hits);
    ASSERT_EQ(hits.size(), 2u) << l.o.x;
    EXPECT_NEAR(hits[0].t, l.enter, 1e-6);
    EXPECT_NEAR(hits[1].t, l.leave, 1e-6);
  }
  // The whole line, behind the origin too (the plane is parallel to it: no hit at -inf).
  q.all_hits({{0, 0, 0}, {1, 0, 0}, -INFINITY, INFINITY}, hits);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(std::pair(hits[0].face, hits[0].t), std::pair(0, -1.0));
  EXPECT_EQ(std::pair(hits[1].face, hits[1].t), std::pair(1, 1.0));
  q.all_hits({{0, 0, 5}, {0, 0, 0}}, hits);
  EXPECT_TRUE(hits.empty());
}

TEST(RayCastQuery, BarycentricsReconstructThePoint) {
  test::MeshBuilder b;
  b.face({b.vertex(0, 0), b.vertex(0, 10), b.vertex(10, 0)});
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const SceneQuery q(s);
  const RayHit h = q.first_hit({{2, -3, 5}, {0, 0, -1}});
  ASSERT_TRUE(h.hit());
  const glm::dvec3 a(0, 0, 0), bb(0, -10, 0), c(10, 0, 0);
  const glm::dvec3 p =
      (1 - h.barycentric.x - h.barycentric.y) * a + h.barycentric.x * bb + h.barycentric.y * c;
  EXPECT_NEAR(glm::length(p - h.point), 0.0, 1e-5);
}

TEST(RayCastQuery, SphereNormalIsOutwardUnderAnyTransform) {
  Scene s;
  Object e;
  e.kind = Object::Kind::kSphere;
  e.transform = glm::scale(glm::translate(glm::mat4(1.0f), {0, 0, -5}), glm::vec3(1, 2, 1));
  s.objects.push_back(e);
  const SceneQuery q(s);
  const RayHit h = q.first_hit({{0, 0, 0}, {0, 0, -1}});
  ASSERT_EQ(h.face, 0);
  EXPECT_NEAR(h.t, 4.0, 1e-5);
  EXPECT_NEAR(glm::length(h.normal - glm::dvec3(0, 0, 1)), 0.0, 1e-6);
  // Off axis on the ellipsoid x^2 + (y/2)^2 + z^2 = 1 around (0, 0, -5): the normal is the
  // gradient (x, y/4, z), normalised.
  const RayHit g = q.first_hit({{-5, 1, -5}, {1, 0, 0}});
  ASSERT_TRUE(g.hit());
  const glm::dvec3 l = g.point - glm::dvec3(0, 0, -5);
  EXPECT_NEAR(glm::length(g.normal - glm::normalize(glm::dvec3(l.x, l.y / 4, l.z))), 0.0, 1e-5);
}

TEST(RayCastQuery, OcclusionAndLineOfSight) {
  const SceneQuery q(cube());
  EXPECT_TRUE(q.occluded({{0, 0, 5}, {0, 0, -1}}));
  EXPECT_FALSE(q.occluded({{0, 0, 5}, {0, 0, -1}, 0, 3.5}));
  EXPECT_FALSE(q.occluded({{3, 0, 5}, {0, 0, -1}}));
  EXPECT_FALSE(q.line_of_sight({0, 0, 5}, {0, 0, -5}));  // through the cube
  EXPECT_TRUE(q.line_of_sight({3, 0, 5}, {3, 0, -5}));   // beside it
  EXPECT_TRUE(q.line_of_sight({0, 0, 1}, {0, 0, 5}));    // from a point on its surface
  EXPECT_TRUE(q.line_of_sight({0, 0, 0}, {0, 0, 1}));    // from inside to that point
}

// Points on a mesh's surface see a point a short way out along their normal wherever the mesh is:
// line_of_sight ignores only what the float rounding of the segment's ends cannot tell apart from
// them, which grows with the coordinates. bunny00 at the origin and moved to x = 1000, the
// centroids of its triangles (on its surface, in double) and segments of 0.8% of its size along
// the triangles' normals; a small square across a segment's middle still blocks it.
TEST(RayCastQuery, SurfacePointsSeeAlongTheirNormalAtAnyPosition) {
  const std::string path = std::string(VSD_MESH_DIR) + "/bunny00.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing: run `make deps`";
  for (const float x : {0.0f, 1000.0f}) {
    Scene s = load_scene(path);
    Mesh& m = s.meshes[0];
    for (glm::vec3& p : m.positions) p.x += x;  // world positions, no transform
    const double len = 0.008 * 2 * s.bounds().radius();
    std::vector<std::pair<glm::dvec3, glm::dvec3>> segments;
    for (size_t f = 0; f < m.face_count(); ++f) {
      const uint32_t* v = m.indices.data() + m.face_offsets[f];
      const glm::dvec3 a(m.positions[v[0]]), b(m.positions[v[1]]), c(m.positions[v[2]]);
      const glm::dvec3 n = glm::cross(b - a, c - a);
      if (glm::length(n) == 0) continue;
      const glm::dvec3 p = (a + b + c) / 3.0;
      segments.emplace_back(p, p + len * glm::normalize(n));
    }
    const SceneQuery q(s);
    size_t blocked = 0;
    for (const auto& [p, e] : segments) blocked += !q.line_of_sight(p, e);
    EXPECT_EQ(blocked, 0u) << "at x = " << x << ", of " << segments.size() << " segments";

    // Squares of side len / 2 across the middles of every 500th segment.
    Mesh squares;
    std::vector<size_t> covered;
    for (size_t i = 0; i < segments.size(); i += 500) {
      const auto& [p, e] = segments[i];
      const glm::dvec3 n = glm::normalize(e - p), mid = (p + e) * 0.5;
      const glm::dvec3 t1 = glm::normalize(
          glm::cross(n, std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
      const glm::dvec3 t2 = glm::cross(n, t1);
      const auto first = uint32_t(squares.positions.size());
      for (const auto& [a, b] : {std::pair(-1.0, -1.0), {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
        squares.positions.emplace_back(mid + 0.25 * len * (a * t1 + b * t2));
      }
      squares.add_face({first, first + 1, first + 2, first + 3});
      covered.push_back(i);
    }
    test::add_mesh_object(s, squares);
    const SceneQuery with_squares(s);
    size_t clear = 0;
    for (size_t i : covered)
      clear += with_squares.line_of_sight(segments[i].first, segments[i].second);
    EXPECT_EQ(clear, 0u) << "at x = " << x << ", of " << covered.size() << " segments";
  }
}

TEST(RayCastQuery, VisibleFacesMatchTheRenderedFrame) {
  const std::string path = std::string(VSD_MESH_DIR) + "/elephant.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing: run `make deps`";
  const Scene s = load_scene(path);
  View v = test::framed(s, 200, 150);
  auto rc = make_algorithm("raycast");
  rc->build(s);
  const Frame f = rc->render(v, {});
  std::vector<uint64_t> count(s.face_count(), 0);
  for (int32_t id : f.face) {
    if (id >= 0) ++count[size_t(id)];
  }
  const SceneQuery q(s);
  const std::vector<FaceCount> seen = q.visible_faces(v, 1);
  size_t nonzero = 0;
  for (uint64_t c : count) nonzero += c > 0;
  ASSERT_EQ(seen.size(), nonzero);
  for (const FaceCount& fc : seen) EXPECT_EQ(fc.pixels, count[size_t(fc.face)]) << fc.face;
  const std::vector<FaceCount> again = q.visible_faces(v, 3);
  ASSERT_EQ(again.size(), seen.size());
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(again[i].pixels, seen[i].pixels);
}

TEST(RayCastQuery, BatchesEqualSingleQueriesForAnyThreadCount) {
  Scene s = cube();
  Object ball;
  ball.kind = Object::Kind::kSphere;
  ball.sphere = {{2, 0, 0}, 1};
  s.objects.push_back(ball);
  const SceneQuery q(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Ray> rays(1000);
  for (Ray& r : rays) r = {{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, 0, 2.0};
  const size_t n = rays.size();
  for (int threads : {0, 1, 2, 5}) {
    std::vector<int32_t> face(n), object(n);
    std::vector<double> t(n);
    std::vector<glm::dvec3> point(n), normal(n);
    std::vector<glm::dvec2> bary(n);
    std::vector<uint8_t> occ(n);
    q.first_hit(rays, {face, object, t, point, normal, bary}, threads);
    q.occluded(rays, occ, threads);
    size_t hits = 0;
    for (size_t i = 0; i < n; ++i) {
      const RayHit one = q.first_hit(rays[i]);
      EXPECT_EQ(face[i], one.face);
      EXPECT_EQ(object[i], one.object);
      EXPECT_EQ(t[i], one.t);
      EXPECT_EQ(point[i], one.point);
      EXPECT_EQ(normal[i], one.normal);
      EXPECT_EQ(bary[i], one.barycentric);
      EXPECT_EQ(occ[i] != 0, one.hit());
      hits += one.hit();
    }
    EXPECT_GT(hits, n / 10);
    EXPECT_LT(hits, n);
  }
  // Only the spans asked for are written.
  std::vector<double> t(n, -1);
  q.first_hit(rays, {.t = t});
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(t[i], q.first_hit(rays[i]).t);
}

// Coherent batches (whose runs of 16 go down the tree as packets) answer as single queries: rays
// from a camera through a fine grid, parallel rays on a fine grid, and shadow rays from the points
// the camera rays hit towards a light, each in image order, on a real mesh; the same rays
// shuffled; and runs broken part way (tnear < 0, a reversed direction). Most runs of the coherent
// batches do form packets (query_packet), and no shuffled one does. (Two faces exactly tied in t
// could resolve either way; bunny00 has none along these rays.) Shuffled batches go through
// stream_order (tested below); random rays one at a time.
TEST(RayCastQuery, CoherentBatchesEqualSingleQueries) {
  const std::string path = std::string(VSD_MESH_DIR) + "/bunny00.off";
  ASSERT_TRUE(std::filesystem::exists(path)) << "run `make deps` to fetch CGAL's meshes";
  const Scene s = load_scene(path);
  const SceneQuery q(s);
  raycast::RayScene rs;
  rs.build(s);
  const Bounds b = s.bounds();
  const glm::dvec3 c = b.center();
  const double r = b.radius();
  // 256 x 256 rays over the middle of the mesh: neighbours 1/512 of its radius apart.
  constexpr int kSide = 256;
  const auto at = [&](int x, int y, double z) {
    return c + glm::dvec3((x - kSide / 2) * r / 512, (kSide / 2 - y) * r / 512, z * r);
  };
  const glm::dvec3 eye = c + glm::dvec3(0.05, 0.1, 2.5) * r;
  std::vector<Ray> camera, grid, shadow;
  for (int y = 0; y < kSide; ++y) {
    for (int x = 0; x < kSide; ++x) {
      camera.push_back({eye, at(x, y, 0) - eye, 0, 10});
      grid.push_back({at(x, y, 3), {0, 0, -1}, 0, 10 * r});
    }
  }
  for (const Ray& ray : camera) {
    const RayHit h = q.first_hit(ray);
    if (h.hit()) shadow.push_back({h.point + h.normal * (1e-4 * r), {-0.3, 1, 0.2}, 0, 10 * r});
  }
  std::vector<Ray> shuffled = camera;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
  std::vector<Ray> shadow_shuffled = shadow;
  std::shuffle(shadow_shuffled.begin(), shadow_shuffled.end(), std::mt19937(4));
  std::vector<Ray> random(20000);
  {
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (Ray& ray : random) {
      ray.origin = c + r * glm::dvec3(u(rng), u(rng), u(rng));
      ray.direction = {u(rng), u(rng), u(rng)};
    }
  }
  std::vector<Ray> broken = grid;
  for (size_t i = 5; i < broken.size(); i += 37) broken[i].tnear = -1;
  for (size_t i = 9; i < broken.size(); i += 41) broken[i].direction = -broken[i].direction;
  struct Batch {
    const char* name;
    const std::vector<Ray>& rays;
    double packed_at_least, packed_at_most;  // shares of the runs that form packets
  };
  for (const Batch& batch : {Batch{"camera", camera, 0.9, 1.0}, Batch{"grid", grid, 0.9, 1.0},
                             Batch{"shadow", shadow, 0.5, 1.0}, Batch{"shuffled", shuffled, 0, 0},
                             Batch{"shadow shuffled", shadow_shuffled, 0, 0.01},
                             Batch{"random", random, 0, 0.01}, Batch{"broken", broken, 0.3, 0.9}}) {
    SCOPED_TRACE(batch.name);
    const std::vector<Ray>& rays = batch.rays;
    const size_t n = rays.size();
    size_t runs = 0, packed = 0;
    for (size_t first = 0; first < n; first += raycast::kPacket, ++runs) {
      raycast::Packet packet;
      packed += raycast::query_packet(rs, rays, first, std::min(n - first, size_t(16)), packet);
    }
    EXPECT_GE(double(packed), batch.packed_at_least * double(runs));
    EXPECT_LE(double(packed), batch.packed_at_most * double(runs));
    std::vector<int32_t> face(n);
    std::vector<double> t(n);
    std::vector<glm::dvec3> point(n);
    std::vector<uint8_t> occ(n);
    q.first_hit(rays, {.face = face, .t = t, .point = point}, 2);
    q.occluded(rays, occ, 2);
    size_t hits = 0, occluded = 0, wrong = 0;
    for (size_t i = 0; i < n; ++i) {
      const RayHit one = q.first_hit(rays[i]);
      const bool blocked = q.occluded(rays[i]);
      wrong +=
          face[i] != one.face || t[i] != one.t || point[i] != one.point || (occ[i] != 0) != blocked;
      hits += one.hit();
      occluded += blocked;
    }
    EXPECT_EQ(wrong, 0u) << "of " << n << " rays";
    EXPECT_GT(hits, 0u);
    EXPECT_GT(occluded, 0u);
  }
}

// A shuffled batch goes in packets again once stream_order has sorted it: camera rays through a
// fine grid, shuffled, come back in an order whose runs are nearly all coherent, as a permutation
// of the rays given. Rays in random directions from random points cannot be sorted into packets,
// and are not sorted at all (stream_order gives nothing).
TEST(RayCastQuery, StreamOrderSortsShuffledRaysIntoPackets) {
  const std::string path = std::string(VSD_MESH_DIR) + "/bunny00.off";
  ASSERT_TRUE(std::filesystem::exists(path)) << "run `make deps` to fetch CGAL's meshes";
  const Scene s = load_scene(path);
  raycast::RayScene rs;
  rs.build(s);
  const Bounds b = s.bounds();
  const glm::dvec3 c = b.center();
  const double r = b.radius();
  const glm::dvec3 eye = c + glm::dvec3(0.05, 0.1, 2.5) * r;
  std::vector<Ray> camera;
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x)
      camera.push_back({eye, c + glm::dvec3((x - 128) * r / 512, (128 - y) * r / 512, 0) - eye});
  }
  std::mt19937 rng(5);
  std::shuffle(camera.begin(), camera.end(), rng);
  std::vector<uint32_t> all(camera.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = uint32_t(i);
  // Every third ray, so that the order kept is `which`'s and not 0..n-1.
  std::vector<uint32_t> some;
  for (size_t i = 0; i < all.size(); i += 3) some.push_back(uint32_t(i));
  for (const std::vector<uint32_t>* which : {&all, &some}) {
    const std::vector<uint32_t> order = raycast::stream_order(rs, camera, *which);
    ASSERT_EQ(order.size(), which->size());
    std::vector<uint32_t> a = order, w = *which;
    std::sort(a.begin(), a.end());
    std::sort(w.begin(), w.end());
    EXPECT_EQ(a, w);
    std::vector<Ray> sorted;
    for (uint32_t i : order) sorted.push_back(camera[i]);
    size_t runs = 0, packed = 0;
    for (size_t first = 0; first < sorted.size(); first += raycast::kPacket, ++runs) {
      raycast::Packet packet;
      packed += raycast::query_packet(
          rs, sorted, first, std::min(sorted.size() - first, size_t(raycast::kPacket)), packet);
    }
    EXPECT_GE(double(packed), 0.9 * double(runs)) << which->size() << " rays";
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Ray> random(20000);
  for (Ray& ray : random) {
    ray.origin = c + r * glm::dvec3(u(rng), u(rng), u(rng));
    ray.direction = {u(rng), u(rng), u(rng)};
  }
  std::vector<uint32_t> indices(random.size());
  for (size_t i = 0; i < indices.size(); ++i) indices[i] = uint32_t(i);
  EXPECT_TRUE(raycast::stream_order(rs, random, indices).empty());
}

// Counts the worker threads that join an arena's work.
struct WorkerJoins : tbb::task_scheduler_observer {
  explicit WorkerJoins(tbb::task_arena& a) : tbb::task_scheduler_observer(a) { observe(true); }
  ~WorkerJoins() override { observe(false); }
  void on_scheduler_entry(bool worker) override { joins += worker; }
  std::atomic<int> joins{0};
};

// A batch with threads = 0 runs in the caller's arena: a worker joins that arena to help (with an
// arena of its own, workers would join that one); many threads may query one SceneQuery at once.
TEST(RayCastQuery, BatchesRunInTheCallersArenaAndConcurrently) {
  const SceneQuery q(cube());
  std::vector<Ray> rays(20000, Ray{{0, 0, 5}, {0, 0, -1}});
  std::vector<int32_t> face(rays.size());
  tbb::task_arena two(2);
  WorkerJoins joined(two);
  // A worker may linger in the arena it last worked in before it comes: allow it time.
  const auto start = std::chrono::steady_clock::now();
  two.execute([&] {
    while (joined.joins == 0 &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(30)) {
      q.first_hit(rays, {.face = face}, 0);
    }
  });
  EXPECT_GT(joined.joins, 0);
  EXPECT_EQ(std::count(face.begin(), face.end(), 5), ptrdiff_t(rays.size()));
  std::vector<std::thread> pool;
  std::vector<int> wrong(4, 0);
  for (int k = 0; k < 4; ++k) {
    pool.emplace_back([&, k] {
      std::vector<int32_t> f(rays.size());
      std::vector<RayHit> all;
      for (int rep = 0; rep < 20; ++rep) {
        q.first_hit(rays, {.face = f}, k % 2 == 0 ? 0 : 2);
        wrong[size_t(k)] += int(std::count(f.begin(), f.end(), 5) != ptrdiff_t(f.size()));
        q.all_hits(rays[0], all);
        wrong[size_t(k)] += int(all.size() != 2);
      }
    });
  }
  for (std::thread& t : pool) t.join();
  EXPECT_EQ(wrong, std::vector<int>(4, 0));
}

TEST(RayCastQuery, BadBatchesAndViewsAreErrors) {
  const SceneQuery q(cube());
  const std::vector<Ray> rays(10);
  std::vector<int32_t> face(9);
  std::vector<double> t(10);
  std::vector<uint8_t> occ(11);
  EXPECT_THROW(q.first_hit(rays, {.face = face, .t = t}), Error);
  EXPECT_THROW(q.occluded(rays, occ), Error);
  EXPECT_THROW(q.first_hit(rays, {.t = t}, -1), Error);
  q.first_hit({}, {});  // nothing to do
  View v = test::pixel_view(10, 10);
  v.width = 0;
  EXPECT_THROW(q.visible_faces(v), Error);
}

}  // namespace
}  // namespace vsd
