// The ray caster: watertightness at shared edges and vertices, analytic spheres, culling,
// orthographic views, thread independence and bad geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "algorithms/raycast/intersect.hpp"
#include "algorithms/raycast/ray_scene.hpp"
#include "core/ray_generator.hpp"
#include "core/triangle_scene.hpp"
#include "simd_targets.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

using raycast::Cull;
using raycast::Hit;
using raycast::make_ray;
using raycast::Prim;

Frame render(const Scene& s, const View& v, const RenderOptions& o = {}) {
  return test::render_with("raycast", s, v, o);
}

// An icosahedron subdivided `levels` times, projected onto the unit sphere, outward-facing.
Mesh icosphere(int levels) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<glm::vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                              {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                              {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (glm::vec3& v : p) v = glm::normalize(v);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto middle = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, fresh] = mid.try_emplace(key, uint32_t(p.size()));
      if (fresh) p.push_back(glm::normalize(p[a] + p[b]));
      return it->second;
    };
    std::vector<glm::uvec3> next;
    for (const glm::uvec3& tri : f) {
      const uint32_t ab = middle(tri.x, tri.y), bc = middle(tri.y, tri.z),
                     ca = middle(tri.z, tri.x);
      next.insert(next.end(), {{tri.x, ab, ca}, {tri.y, bc, ab}, {tri.z, ca, bc}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  Mesh m;
  m.positions = p;
  for (const glm::uvec3& tri : f) m.add_face({tri.x, tri.y, tri.z});
  return m;
}

Scene one_mesh(Mesh m, const glm::mat4& transform = glm::mat4(1.0f)) {
  Scene s;
  test::add_mesh_object(s, std::move(m), transform);
  return s;
}

// Every triangle of the scene, tested one by one (no BVH): the number of hits along the ray.
int count_hits(const TriangleScene& ts, const raycast::Ray& ray) {
  int n = 0;
  for (const glm::uvec3& tri : ts.triangles) {
    const Prim p{ts.flat.positions[tri.x], 0, ts.flat.positions[tri.y], raycast::kTriangle,
                 ts.flat.positions[tri.z], 0};
    Hit h;
    n += raycast::intersect_triangle(ray, p, 0, h);
  }
  return n;
}

// Rays from far outside through every vertex and edge midpoint of a closed mesh (and through
// every triangle's centroid, for control), along -(the mean normal there) so they enter the mesh
// at that point: the BVH never lets one miss, and counted along the whole line every ray crosses
// the closed surface an even number of times — a ray through an edge or a vertex counts once, not
// twice or never.
void expect_watertight(const Scene& s, size_t stride) {
  const TriangleScene ts = triangulate(s);
  raycast::RayScene rs;
  rs.build(s);
  const Bounds b = s.bounds();
  const float far = float(4 * b.radius());
  std::map<std::pair<uint32_t, uint32_t>, glm::vec3> edge_normal;
  std::vector<glm::vec3> vertex_normal(ts.flat.positions.size(), glm::vec3(0.0f));
  for (const glm::uvec3& tri : ts.triangles) {
    const glm::vec3 n =
        glm::normalize(glm::cross(ts.flat.positions[tri.y] - ts.flat.positions[tri.x],
                                  ts.flat.positions[tri.z] - ts.flat.positions[tri.x]));
    for (int k = 0; k < 3; ++k) {
      edge_normal[std::minmax(tri[k], tri[(k + 1) % 3])] += n;
      vertex_normal[tri[k]] += n;
    }
  }
  std::vector<std::pair<glm::vec3, glm::vec3>> targets;  // point, normal
  for (size_t v = 0; v < ts.flat.positions.size(); v += stride) {
    targets.emplace_back(ts.flat.positions[v], vertex_normal[v]);
  }
  size_t e = 0;
  for (const auto& [edge, n] : edge_normal) {
    if (e++ % stride == 0) {
      targets.emplace_back((ts.flat.positions[edge.first] + ts.flat.positions[edge.second]) * 0.5f,
                           n);
    }
  }
  for (size_t t = 0; t < ts.triangles.size(); t += stride * 4) {
    const glm::uvec3& tri = ts.triangles[t];
    const glm::vec3 a = ts.flat.positions[tri.x], bb = ts.flat.positions[tri.y],
                    c = ts.flat.positions[tri.z];
    targets.emplace_back((a + bb + c) / 3.0f, glm::cross(bb - a, c - a));
  }
  size_t missed = 0, odd = 0;
  std::vector<raycast::Ray> rays;
  for (const auto& [p, n] : targets) {
    if (glm::length(n) == 0) continue;
    const glm::vec3 d = -glm::normalize(n);
    const glm::vec3 o = p - d * far;
    const raycast::Ray ray = make_ray(o, d, 0.0f, Cull::kNone);
    Hit hit;
    raycast::RayCounts counts;
    if (!rs.intersect<false>(ray, hit, counts) || hit.t > far * (1 + 1e-5f)) ++missed;
    odd += count_hits(ts, ray) % 2;
    rays.push_back(ray);
  }
  EXPECT_EQ(missed, 0u) << "of " << targets.size() << " rays";
  EXPECT_EQ(odd, 0u) << "of " << targets.size() << " rays";
  // The same rays in packets (grouped by direction permutation, so they go down together): no
  // packet lane misses either.
  std::stable_sort(rays.begin(), rays.end(), [](const raycast::Ray& p, const raycast::Ray& q) {
    return std::pair(p.kx, p.ky) < std::pair(q.kx, q.ky);
  });
  size_t packet_missed = 0;
  for (size_t i = 0; i < rays.size(); i += raycast::kPacket) {
    raycast::Packet packet;
    for (size_t k = i; k < std::min(rays.size(), i + raycast::kPacket); ++k) {
      packet.ray[packet.size++] = rays[k];
    }
    rs.intersect(packet, bvh::Entry{});
    for (int l = 0; l < packet.size; ++l) {
      packet_missed +=
          packet.hit[l].prim == raycast::kTriangle || packet.hit[l].t > far * (1 + 1e-5f);
    }
  }
  EXPECT_EQ(packet_missed, 0u) << "of " << rays.size() << " rays in packets";
}

TEST(RayCast, WatertightOnACubeAtEdgesAndVertices) {
  expect_watertight(one_mesh(test::box_mesh()), 1);
  // Rays exactly along the axes through a grid that includes the quads' diagonals and edges: in
  // the cube, two hits (enter and leave), never one or three.
  const Scene s = one_mesh(test::box_mesh());
  const TriangleScene ts = triangulate(s);
  for (float x = -0.875f; x < 1.0f; x += 0.125f) {
    for (float y = -0.875f; y < 1.0f; y += 0.125f) {
      for (int axis = 0; axis < 3; ++axis) {
        glm::vec3 o, d(0.0f);
        o[axis] = -5;
        o[(axis + 1) % 3] = x;
        o[(axis + 2) % 3] = y;
        d[axis] = 1;
        EXPECT_EQ(count_hits(ts, make_ray(o, d, 0.0f, Cull::kNone)), 2) << x << "," << y;
      }
    }
  }
}

TEST(RayCast, WatertightOnAnIcosphere) {
  Scene s = one_mesh(icosphere(3),
                     glm::rotate(glm::mat4(1.0f), 0.3f, glm::normalize(glm::vec3(1, 2, 3))));
  expect_watertight(s, 1);
}

TEST(RayCast, WatertightOnCgalElephant) {
  const std::string path = std::string(VSD_MESH_DIR) + "/elephant.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing: run `make deps`";
  expect_watertight(load_scene(path), 3);
}

// Packets give every ray exactly the hit it finds alone (prim, t, barycentrics bit for bit):
// coherent pixel-block packets that go down the tree together, partial packets, culled packets,
// and packets of mixed direction permutations that fall back to single rays; spheres included.
void expect_packets_match_single_rays();

using test::simd_targets;

TEST(RayCast, PacketsFindWhatSingleRaysFind) {
  for (const auto& [name, target] : simd_targets()) {
    SCOPED_TRACE(name);
    hwy::SetSupportedTargetsForTest(target);
    expect_packets_match_single_rays();
  }
  hwy::SetSupportedTargetsForTest(0);  // back to what the CPU has
}

// Rays cast together by intersect_many find exactly what each finds alone, and so do the
// interleaved walks of traverse_many (with the same counts), on every SIMD target: random rays in
// every direction (so every axis permutation, mixed within each group), from inside and outside a
// real mesh with spheres, a polygon, a CSG solid and an infinite plane beside it; culled ones, ones
// starting past tnear 0, short ones, and invalid ones (zero and NaN directions). Any-hit rays agree
// on whether they hit.
void expect_many_match_single_rays() {
  const std::string path = std::string(VSD_MESH_DIR) + "/bunny00.off";
  ASSERT_TRUE(std::filesystem::exists(path)) << "run `make deps` to fetch CGAL's meshes";
  for (const std::string& file :
       {std::string(VSD_SOURCE_DIR) + "/scenes/csg.json",
        std::string(VSD_SOURCE_DIR) + "/scenes/plane_and_spheres.json", path}) {
    SCOPED_TRACE(file);
    const Scene s = load_scene(file);
    raycast::RayScene rs;
    rs.build(s);
    const Bounds b = s.bounds();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<raycast::Ray> rays;
    for (int i = 0; i < 5000; ++i) {
      const glm::dvec3 o = b.center() + b.radius() * glm::dvec3(u(rng), u(rng), u(rng));
      glm::vec3 d(u(rng), u(rng), u(rng));
      if (i % 97 == 0) d = glm::vec3(0.0f);
      if (i % 89 == 0) d.y = std::numeric_limits<float>::quiet_NaN();
      const Cull cull = i % 3 == 0 ? Cull::kBack : i % 3 == 1 ? Cull::kNone : Cull::kFront;
      const float tnear = i % 5 == 0 ? float(0.3 * b.radius()) : 0.0f;
      rays.push_back(make_ray(glm::vec3(rs.space().to_ray(o)), d, tnear, cull));
    }
    for (const bool any : {false, true}) {
      std::vector<raycast::Ray> many_rays = rays;
      // Every fourth ray short: it ends inside the scene.
      const auto tmax = [&](size_t i) {
        return i % 4 == 0 ? float(0.5 * b.radius() * rs.space().scale)
                          : std::numeric_limits<float>::infinity();
      };
      std::vector<Hit> one(rays.size()), many(rays.size());
      for (size_t i = 0; i < rays.size(); ++i) one[i].t = many[i].t = tmax(i);
      rs.intersect_many(many_rays, many, any);
      size_t differ = 0, hits = 0;
      for (size_t i = 0; i < rays.size(); ++i) {
        raycast::RayCounts counts;
        const bool found = any ? rs.intersect<true>(rays[i], one[i], counts)
                               : rs.intersect<false>(rays[i], one[i], counts);
        const bool many_found = many[i].prim != raycast::kTriangle;
        hits += found;
        differ +=
            found != many_found ||
            (!any && (one[i].prim != many[i].prim || one[i].t != many[i].t ||
                      one[i].u != many[i].u || one[i].v != many[i].v || one[i].sub != many[i].sub));
      }
      EXPECT_EQ(differ, 0u) << (any ? "any hit" : "nearest");
      EXPECT_GT(hits, rays.size() / 25);
      // The interleaved walks themselves (intersect_many takes them on scenes bigger than
      // these), against traverse(): the same hits and the same counts.
      std::vector<Hit> alone(rays.size()), together(rays.size());
      std::vector<raycast::RayCounts> alone_counts(rays.size()), together_counts(rays.size());
      for (size_t i = 0; i < rays.size(); ++i) {
        alone[i].t = together[i].t = tmax(i);
        if (rays[i].valid) raycast::traverse(rs.tree(), rays[i], alone[i], alone_counts[i], 0, any);
      }
      raycast::traverse_many(rs.tree(), rays, together, together_counts, any);
      size_t walks_differ = 0;
      for (size_t i = 0; i < rays.size(); ++i) {
        walks_differ += alone[i].prim != together[i].prim || alone[i].t != together[i].t ||
                        alone[i].u != together[i].u || alone[i].sub != together[i].sub ||
                        alone_counts[i].nodes != together_counts[i].nodes ||
                        alone_counts[i].tests != together_counts[i].tests;
      }
      EXPECT_EQ(walks_differ, 0u) << (any ? "any hit" : "nearest");
    }
  }
}

TEST(RayCast, ManyRaysTogetherFindWhatEachFindsAlone) {
  for (const auto& [name, target] : simd_targets()) {
    SCOPED_TRACE(name);
    hwy::SetSupportedTargetsForTest(target);
    expect_many_match_single_rays();
  }
  hwy::SetSupportedTargetsForTest(0);
}

// The option packets=off casts every primary ray alone: the same frame, bit for bit.
TEST(RayCast, PacketsOffGiveTheSameFrame) {
  const std::string path = std::string(VSD_MESH_DIR) + "/armadillo.off";
  ASSERT_TRUE(std::filesystem::exists(path)) << "run `make deps` to fetch CGAL's meshes";
  for (const Scene& s : {default_scene(), load_scene(path)}) {
    const View v = test::framed(s, 320, 240);
    auto rc = make_algorithm("raycast");
    rc->build(s);
    RenderOptions o;
    const Frame packets = rc->render(v, o);
    o.params["packets"] = "off";
    const Frame single = rc->render(v, o);
    EXPECT_EQ(packets.face, single.face);
    EXPECT_EQ(0, std::memcmp(packets.depth.data(), single.depth.data(),
                             packets.depth.size() * sizeof(float)));
  }
}

// Where a tile's packets start (tile_entry: the wide tree walked with the tile's corner rays as one
// frustum) holds everything its rays can hit: every pixel of the frame, packets on and off, is
// what its ray finds from the root alone. Four views: framed; from inside the mesh at a wide angle
// (tiles straddle axes); close up along an axis (rays with zero components); orthographic.
TEST(RayCast, TilesStartWhereNothingTheirRaysHitIsLost) {
  const std::string path = std::string(VSD_MESH_DIR) + "/bunny00.off";
  ASSERT_TRUE(std::filesystem::exists(path)) << "run `make deps` to fetch CGAL's meshes";
  const Scene s = load_scene(path);
  raycast::RayScene rs;
  rs.build(s);
  const View framed = test::framed(s, 173, 131);
  std::vector<View> views = {framed};
  View inside = framed;
  inside.camera.eye = s.bounds().center();
  inside.camera.target = inside.camera.eye + glm::dvec3(1, 0.3, 0.2);
  inside.camera.near = 1e-4;
  inside.camera.fovy = 150;
  views.push_back(inside);
  View axis = framed;
  axis.camera.eye = s.bounds().center() + glm::dvec3(0, 0, s.bounds().radius() * 0.6);
  axis.camera.target = s.bounds().center();
  views.push_back(axis);
  View ortho = axis;
  ortho.camera.projection = Projection::kOrthographic;
  ortho.camera.ortho = s.bounds().radius() * 0.3;
  views.push_back(ortho);
  for (const View& v : views) {
    for (const char* packets : {"on", "off"}) {
      SCOPED_TRACE(packets);
      auto rc = make_algorithm("raycast");
      rc->build(s);
      RenderOptions o;
      o.params["packets"] = packets;
      const Frame f = rc->render(v, o);
      const raycast::PixelRays rays(v, rs.space());
      const auto tnear = float(v.camera.near * rs.space().scale);
      const float tmax = std::nextafter(float(v.camera.far * rs.space().scale),
                                        std::numeric_limits<float>::infinity());
      size_t wrong = 0;
      for (int y = 0; y < v.height; ++y) {
        for (int x = 0; x < v.width; ++x) {
          Hit hit;
          hit.t = tmax;
          raycast::RayCounts counts;
          rs.intersect<false>(rays.ray(x, y, tnear, Cull::kNone), hit, counts, 0);
          const int32_t face = hit.prim == raycast::kTriangle ? -1 : rs.face_of(hit);
          wrong += f.face[f.pixel(x, y)] != face;
        }
      }
      EXPECT_EQ(wrong, 0u) << "of " << v.width * v.height << " pixels";
    }
  }
}

// A packet lane whose ray does not enter a leaf's box takes no hit in that leaf, since its ray
// alone would not reach it. The leaf's box here is deliberately smaller than its triangle (no build
// makes such a tree, but box and triangle tests round independently, so a lane can miss a box by a
// rounding and still hit what is inside it): the lanes aimed inside the box hit, those aimed
// beside it on the triangle miss, in packets as alone.
TEST(RayCast, PacketLanesOutsideALeafsBoxTakeNoHit) {
  bvh::Bvh tree;
  tree.nodes.resize(1);
  tree.nodes[0] = bvh::Node{{0, 0, -1, 1, 1, 1}, 0, 1, 0};  // a leaf holding primitive 0
  tree.order.assign(1, 0u);
  const bvh::WideBvh wide = bvh::collapse(tree);
  const Prim tri{{0, 0, 0}, 0, {4, 0, 0}, raycast::kTriangle, {0, 4, 0}, 0};
  const raycast::PrimTree t{tree.nodes.data(), wide.nodes.data(), &tri, nullptr};
  for (const auto& [name, target] : simd_targets()) {
    SCOPED_TRACE(name);
    hwy::SetSupportedTargetsForTest(target);
    raycast::Packet packet;
    for (int l = 0; l < raycast::kPacket; ++l) {
      const float x = l % 2 == 0 ? 0.05f + 0.06f * float(l) : 1.5f + 0.1f * float(l);
      packet.ray[l] = make_ray({x, 0.5f, 5}, {0, 0, -1}, 0.0f, Cull::kNone);
      packet.size = l + 1;
    }
    raycast::traverse_packet(t, packet, bvh::Entry{});
    int hits = 0;
    for (int l = 0; l < packet.size; ++l) {
      Hit alone;
      raycast::RayCounts counts;
      raycast::traverse(t, packet.ray[l], alone, counts, 0, false);
      EXPECT_EQ(packet.hit[l].prim, alone.prim) << "lane " << l;
      EXPECT_EQ(packet.hit[l].t, alone.t) << "lane " << l;
      hits += alone.prim != raycast::kTriangle;
    }
    EXPECT_EQ(hits, raycast::kPacket / 2);
  }
  hwy::SetSupportedTargetsForTest(0);
}

// A packet of pixel rays made in SIMD holds, lane by lane, exactly the rays PixelRays::ray makes
// one at a time (origin, direction, shear, inverse, permutation), on every SIMD target; a block
// whose rays do not share a permutation is refused. The views include one looking along a
// diagonal (|x| = |y| for some rays: the permutation's tie) and axis-aligned directions.
// Pixel packets cast together by traverse_packets (their frustum walks interleaved) get exactly
// what each gets alone from traverse_packet, hits bit for bit and node and test counts, on every
// SIMD target: rows of up to eight blocks over a real mesh, from
// framed and close views, perspective and orthographic, culled and not, from the root and from
// a tile's entry.
TEST(RayCast, PacketsTogetherFindWhatEachFindsAlone) {
  const std::string mesh = std::string(VSD_MESH_DIR) + "/bunny00.off";
  ASSERT_TRUE(std::filesystem::exists(mesh)) << "run `make deps` to fetch CGAL's meshes";
  const Scene s = load_scene(mesh);
  raycast::RayScene rs;
  rs.build(s);
  std::vector<View> views = {test::framed(s, 61, 45)};
  View close = views[0];
  close.camera.eye = close.camera.target + (close.camera.eye - close.camera.target) * 0.4;
  views.push_back(close);
  View ortho = views[0];
  ortho.camera.projection = Projection::kOrthographic;
  ortho.camera.ortho = s.bounds().radius() * 0.6;
  views.push_back(ortho);
  for (const auto& [name, target] : simd_targets()) {
    SCOPED_TRACE(name);
    hwy::SetSupportedTargetsForTest(target);
    size_t differ = 0, lanes = 0, hits = 0;
    for (const View& v : views) {
      const raycast::PixelRays rays(v, rs.space());
      const auto tnear = float(v.camera.near * rs.space().scale);
      const float tmax = float(v.camera.far * rs.space().scale);
      for (const Cull cull : {Cull::kNone, Cull::kBack}) {
        for (int y = 0; y < v.height; y += 4) {
          const int h = std::min(4, v.height - y);
          const bvh::Entry entry{
              raycast::tile_entry(rs.tree(), rays, 0, y, v.width, y + h, tnear, tmax, cull), 0};
          for (const bvh::Entry& start : {bvh::Entry{}, entry}) {
            if (start.wide == bvh::kNoNode) continue;
            for (int x0 = 0; x0 < v.width; x0 += 32) {
              std::vector<raycast::PacketRays> alone, together;
              for (int x = x0; x < std::min(v.width, x0 + 32); x += 4) {
                raycast::PacketRays p;
                if (!raycast::pixel_packet(rays, x, y, std::min(4, v.width - x), h, tnear, tmax,
                                           cull, p)) {
                  continue;
                }
                if (!alone.empty() && (p.kx != alone[0].kx || p.ky != alone[0].ky)) continue;
                alone.push_back(p);
                together.push_back(p);
              }
              std::vector<raycast::PacketRays*> group;
              for (raycast::PacketRays& p : together) group.push_back(&p);
              raycast::traverse_packets(rs.tree(), group, start);
              for (size_t k = 0; k < alone.size(); ++k) {
                raycast::traverse_packet(rs.tree(), alone[k], start);
                for (int l = 0; l < alone[k].size; ++l) {
                  const raycast::PacketRays &a = alone[k], &b = together[k];
                  ++lanes;
                  hits += a.prim[l] != raycast::kTriangle;
                  differ += a.prim[l] != b.prim[l] || a.t[l] != b.t[l] || a.u[l] != b.u[l] ||
                            a.v[l] != b.v[l] || a.nodes[l] != b.nodes[l] ||
                            a.tests[l] != b.tests[l];
                }
              }
            }
          }
        }
      }
    }
    EXPECT_EQ(differ, 0u) << "of " << lanes << " lanes";
    EXPECT_GT(hits, lanes / 10);
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(RayCast, PixelPacketsEqualPixelRays) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<View> views;
  for (int i = 0; i < 20; ++i) {
    View v;
    v.width = 37, v.height = 23;
    v.camera.eye = {u(rng) * 5, u(rng) * 5, u(rng) * 5};
    v.camera.target = v.camera.eye + glm::dvec3(u(rng), u(rng), u(rng));
    v.camera.projection = i % 3 == 0 ? Projection::kOrthographic : Projection::kPerspective;
    v.camera.fovy = 10 + 150 * (u(rng) + 1) / 2;
    views.push_back(v);
  }
  View diagonal = views[1];
  diagonal.camera.target = diagonal.camera.eye + glm::dvec3(1, 1, 0);
  views.push_back(diagonal);
  View axis = views[2];
  axis.camera.target = axis.camera.eye + glm::dvec3(0, 0, -1);
  axis.camera.projection = Projection::kOrthographic;  // every ray (0, 0, -1): zeros replaced
  views.push_back(axis);
  raycast::RaySpace space;
  for (const auto& [name, target] : simd_targets()) {
    SCOPED_TRACE(name);
    hwy::SetSupportedTargetsForTest(target);
    size_t refused = 0, packets = 0;
    for (const View& v : views) {
      const raycast::PixelRays rays(v, space);
      for (int y = 0; y < v.height; y += 4) {
        for (int x = 0; x < v.width; x += 4) {
          const int w = std::min(4, v.width - x), h = std::min(4, v.height - y);
          raycast::PacketRays p;
          if (!raycast::pixel_packet(rays, x, y, w, h, 0.5f, 9.0f, Cull::kBack, p)) {
            ++refused;
            continue;
          }
          ++packets;
          for (int l = 0; l < raycast::kPacket; ++l) {
            const raycast::Ray r = rays.ray(x + l % 4, y + l / 4, 0.5f, Cull::kBack);
            for (int k = 0; k < 3; ++k) {
              EXPECT_EQ(r.org[k], p.org[k][l]);
              EXPECT_EQ(r.dir[k], p.dir[k][l]);
              EXPECT_EQ(r.inv[k], p.inv[k][l]);
            }
            EXPECT_EQ(r.sx, p.s[0][l]);
            EXPECT_EQ(r.sy, p.s[1][l]);
            EXPECT_EQ(r.sz, p.s[2][l]);
            EXPECT_EQ(r.kx, p.kx);
            EXPECT_EQ(r.ky, p.ky);
            EXPECT_EQ(r.kz, p.kz);
            EXPECT_EQ(r.keep_sign, p.keep_sign);
            const bool in = l % 4 < w && l / 4 < h;
            EXPECT_EQ(p.t[l], in ? 9.0f : -std::numeric_limits<float>::infinity());
          }
        }
      }
    }
    EXPECT_GT(packets, 0u);
    EXPECT_GT(refused, 0u);  // the diagonal view's blocks straddle the tie
  }
  hwy::SetSupportedTargetsForTest(0);
}

// The frame is the same bit for bit whichever instruction set the traversal runs on.
TEST(RayCast, FrameIsIdenticalOnEverySimdTarget) {
  Scene s = one_mesh(icosphere(4));
  test::add_mesh_object(s, test::box_mesh(),
                        glm::translate(glm::mat4(1.0f), glm::vec3(-1, 0.5f, -1)));
  View v;
  v.width = 160, v.height = 120;
  v.camera.eye = {2.5, 1.5, 3.0};
  v.camera.target = {0, 0, 0};
  const Frame reference = render(s, v);
  const auto targets = simd_targets();
  EXPECT_GE(targets.size(), 2u);  // x86-64 always has at least SSE2-class and one wider target
  for (const auto& [name, target] : targets) {
    SCOPED_TRACE(name);
    hwy::SetSupportedTargetsForTest(target);
    const Frame f = render(s, v);
    EXPECT_EQ(f.face, reference.face);
    EXPECT_EQ(std::memcmp(f.depth.data(), reference.depth.data(), f.depth.size() * sizeof(float)),
              0);
  }
  hwy::SetSupportedTargetsForTest(0);
}

// The 8-wide tree holds every primitive in exactly one leaf, and each child's box contains the
// primitives below it.
TEST(RayCast, WideTreeHoldsEveryPrimitiveOnceInsideItsBoxes) {
  raycast::RayScene rs;
  rs.build(one_mesh(icosphere(4)));
  const bvh::WideBvh& w = rs.wide_bvh();
  std::vector<int> seen(rs.bvh().order.size(), 0);
  size_t bad_boxes = 0;
  std::vector<std::pair<uint32_t, bvh::Box>> todo = {{0, w.root_box}};
  while (!todo.empty()) {
    const auto [ref, box] = todo.back();
    todo.pop_back();
    if (bvh::is_leaf(ref)) {
      for (uint32_t i = bvh::leaf_first(ref); i < bvh::leaf_first(ref) + bvh::leaf_count(ref);
           ++i) {
        ++seen[i];
        const Prim& p = rs.prims()[i];
        for (const glm::vec3& c : {p.a, p.b, p.c}) {
          bad_boxes += glm::any(glm::lessThan(c, box.lo)) || glm::any(glm::greaterThan(c, box.hi));
        }
      }
      continue;
    }
    const bvh::WideNode& n = w.nodes[ref];
    for (int i = 0; i < bvh::kWidth; ++i) {
      if (n.child[i] == bvh::kEmptyRef) continue;
      todo.push_back({n.child[i], bvh::Box{{n.box[0][i], n.box[1][i], n.box[2][i]},
                                           {n.box[3][i], n.box[4][i], n.box[5][i]}}});
    }
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), ptrdiff_t(seen.size()));
  EXPECT_EQ(bad_boxes, 0u);
}

void expect_packets_match_single_rays() {
  Scene s = one_mesh(icosphere(4), glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 0, 0)));
  test::add_mesh_object(s, test::box_mesh(),
                        glm::translate(glm::mat4(1.0f), glm::vec3(-1, 0.5f, -1)));
  Object ball;
  ball.kind = Object::Kind::kSphere;
  ball.sphere = {{1.2f, -0.4f, 0.5f}, 0.6f};
  s.objects.push_back(ball);
  raycast::RayScene rs;
  rs.build(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  size_t together = 0, lanes = 0, hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Cull cull = trial % 3 == 0 ? Cull::kBack : (trial % 3 == 1 ? Cull::kFront : Cull::kNone);
    const bool coherent = trial % 4 != 0;
    raycast::Packet packet;
    packet.size = 1 + trial % raycast::kPacket;
    const glm::vec3 eye(4 * u(rng), 4 * u(rng), 4 + u(rng));
    const glm::vec3 aim(u(rng), u(rng), u(rng));
    for (int l = 0; l < packet.size; ++l) {
      const glm::vec3 jitter =
          coherent ? glm::vec3(l % 4, l / 4, 0) * 0.01f : glm::vec3(u(rng), u(rng), u(rng)) * 4.0f;
      packet.ray[l] = make_ray(eye, aim + jitter - eye, 0.5f, cull);
      packet.hit[l].t = 20.0f;
    }
    const raycast::Packet alone = packet;
    rs.intersect(packet, bvh::Entry{});
    bool same_permutation = true;
    for (int l = 0; l < packet.size; ++l) {
      same_permutation = same_permutation && packet.ray[l].kx == packet.ray[0].kx &&
                         packet.ray[l].ky == packet.ray[0].ky;
      Hit h = alone.hit[l];
      raycast::RayCounts c;
      rs.intersect<false>(alone.ray[l], h, c);
      const Hit& p = packet.hit[l];
      ASSERT_EQ(p.prim, h.prim) << "trial " << trial << " lane " << l;
      ASSERT_EQ(std::memcmp(&p.t, &h.t, sizeof(float)), 0) << p.t << " vs " << h.t;
      ASSERT_EQ(p.u, h.u);
      ASSERT_EQ(p.v, h.v);
      hits += h.prim != raycast::kTriangle;
    }
    together += same_permutation;
    lanes += size_t(packet.size);
  }
  EXPECT_GT(together, 1500u);  // the packet path itself was exercised
  EXPECT_GT(hits, lanes / 4);
  EXPECT_LT(hits, lanes);
}

// Rays leaving a surface from offset_origin() never meet the same primitive again, to either side
// and at any angle (grazing too), wherever the surface is: bunny00 at the origin, at x = 1000 and
// scaled by 1e-4, as a CSG leaf at x = 1000, a big triangle with a corner at the origin, and far
// from the origin a sphere, a box of quads (polygons) and a tilted infinite plane.
TEST(RayCast, RaysLeavingASurfaceDoNotHitItAgain) {
  const std::string path = std::string(VSD_MESH_DIR) + "/bunny00.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing: run `make deps`";
  std::vector<Scene> scenes;
  const glm::mat4 at_1000 = glm::translate(glm::mat4(1.0f), {1000, 0, 0});
  for (const glm::mat4& m :
       {glm::mat4(1.0f), at_1000, glm::scale(glm::mat4(1.0f), glm::vec3(1e-4f))}) {
    scenes.push_back(load_scene(path));
    scenes.back().objects[0].transform = m;
  }
  scenes.push_back(load_scene(path));
  Object leaf;
  leaf.kind = Object::Kind::kCsg;
  CsgNode diff, mesh, ball;
  diff.op = CsgNode::Op::kDifference;
  diff.left = 1, diff.right = 2;
  mesh.op = CsgNode::Op::kMesh;
  ball.op = CsgNode::Op::kSphere;
  ball.sphere = {{0.3f, 0.2f, 0.2f}, 0.25f};
  leaf.csg.nodes = {diff, mesh, ball};
  leaf.transform = at_1000;
  scenes.back().objects[0] = leaf;
  // The same at the origin, where the bound of a mesh leaf's point cannot hide in |p|.
  scenes.push_back(scenes.back());
  scenes.back().objects[0].transform = glm::mat4(1.0f);
  // The bunny at x = 1000 with a speck at the origin: the ray space cannot move to the bunny (see
  // RayScene::shift), so its coordinates stay large there.
  const size_t speck_scene = scenes.size();
  scenes.push_back(scenes[1]);
  test::MeshBuilder speck;
  speck.face({speck.vertex(0, 0), speck.vertex(0, 1e-3), speck.vertex(1e-3, 0)});
  test::add_mesh_object(scenes.back(), speck.mesh);
  Scene big;
  test::MeshBuilder b;
  b.face({b.vertex(0, 0), b.vertex(0, 100), b.vertex(100, 0)});
  test::add_mesh_object(big, b.mesh, glm::rotate(glm::mat4(1.0f), 0.3f, {1, 2, 3}));
  scenes.push_back(big);
  for (int k = 0; k < 3; ++k) {
    Scene far;
    if (k == 0) {
      Object sphere;
      sphere.kind = Object::Kind::kSphere;
      sphere.sphere = {{3e4f, -2e4f, 1e4f}, 3};
      far.objects.push_back(sphere);
    } else if (k == 1) {
      test::add_mesh_object(far, test::box_mesh(),
                            glm::translate(glm::mat4(1.0f), {-2e5f, 1e5f, 7}));
    } else {
      Object plane;
      plane.kind = Object::Kind::kPlane;
      plane.plane = {{-2e5f, 1e5f, 7}, glm::normalize(glm::vec3(1, 2, 3))};
      far.objects.push_back(plane);
      test::add_mesh_object(far, test::box_mesh(),
                            glm::translate(glm::mat4(1.0f), {-2e5f, 1e5f, 7}));
    }
    scenes.push_back(far);
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (size_t k = 0; k < scenes.size(); ++k) {
    SCOPED_TRACE(k);
    raycast::RayScene rs;
    rs.build(scenes[k]);
    // Planes are not in the bounds (hence the box beside the plane); the speck is, but the rays
    // aim at the bunny.
    const Bounds bounds = (k == speck_scene ? scenes[1] : scenes[k]).bounds();
    size_t hits = 0, again = 0;
    for (int i = 0; i < 10000; ++i) {
      // A ray from outside towards a random point of the bounds, then rays off its hit point.
      const glm::dvec3 aim =
          bounds.center() + 0.3 * bounds.radius() * glm::dvec3(g(rng), g(rng), g(rng));
      const glm::dvec3 from =
          aim + 3 * bounds.radius() * glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      const raycast::Ray ray =
          make_ray(glm::vec3(rs.space().to_ray(from)), glm::vec3(aim - from), 0.0f, Cull::kNone);
      Hit hit;
      raycast::RayCounts counts;
      if (!rs.intersect<false>(ray, hit, counts)) continue;
      ++hits;
      const raycast::SurfacePoint sp = rs.surface_point(ray, hit);
      for (int j = 0; j < 4; ++j) {
        glm::dvec3 w = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
        if (j == 0) w = glm::normalize(w - sp.normal * glm::dot(w, sp.normal) * 0.999);  // grazing
        const raycast::Ray leave = make_ray(raycast::offset_origin(sp, w), glm::vec3(w),
                                            std::numeric_limits<float>::denorm_min(), Cull::kNone);
        // A sphere left inwards, and a CSG solid's curved surfaces, are met again on their far
        // side: count planar surfaces, and spheres left outwards.
        const Prim& prim = rs.prim(hit.prim);
        const bool csg = prim.shape != raycast::kTriangle &&
                         raycast::shape_kind(prim.shape) == raycast::Shape::kCsg;
        const bool sphere = prim.shape != raycast::kTriangle &&
                            raycast::shape_kind(prim.shape) == raycast::Shape::kSphere;
        if (csg && rs.csg().triangle(raycast::shape_index(prim.shape), hit.sub) == nullptr)
          continue;
        if (sphere && glm::dot(w, sp.normal) < 0) continue;
        Hit next;
        if (rs.intersect<false>(leave, next, counts) && next.prim == hit.prim &&
            next.sub == hit.sub) {
          ++again;
        }
      }
    }
    EXPECT_GT(hits, 1000u);
    EXPECT_EQ(again, 0u) << "of " << 4 * hits << " rays";
  }
}

// Through a shared vertex exactly (the fan of the cube's corner seen along the diagonal): one
// triangle takes it.
TEST(RayCast, RayThroughAVertexHitsOneTriangle) {
  const TriangleScene ts = triangulate(one_mesh(test::box_mesh()));
  const raycast::Ray ray = make_ray({-3, -3, -3}, {1, 1, 1}, 0.0f, Cull::kNone);
  EXPECT_EQ(count_hits(ts, ray), 2);  // in at (-1, -1, -1), out at (1, 1, 1)
}

// Rays along an axis exactly through shared edges and vertices of a flat grid of triangles, split
// by the BVH into boxes whose sides are those edges: every pixel centre on the grid, on an edge
// too, is covered (by the face the tie rule picks), none is lost between two boxes.
TEST(RayCast, AxisAlignedRaysOnBoxSidesAreNotLost) {
  test::MeshBuilder b;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double x = 0.5 + 2 * i, y = 0.5 + 2 * j;
      const uint32_t p = b.vertex(x, y), q = b.vertex(x, y + 2), r = b.vertex(x + 2, y + 2),
                     s = b.vertex(x + 2, y);
      b.face({p, q, r});
      b.face({p, r, s});
    }
  }
  const Scene s = one_mesh(b.mesh);
  const Frame f = render(s, test::pixel_view(18, 18));
  for (int y = 1; y <= 16; ++y) {
    for (int x = 1; x <= 16; ++x) {
      EXPECT_GE(f.face[f.pixel(x, y)], 0) << x << "," << y;
    }
  }
}

TEST(RayCast, SphereSilhouetteDepthAndFaceId) {
  Scene s;
  test::MeshBuilder b;  // a small square far behind, so the sphere's id is not 0
  b.face({b.vertex(0, 0, -50), b.vertex(0, 1, -50), b.vertex(1, 1, -50), b.vertex(1, 0, -50)});
  test::add_mesh_object(s, b.mesh);
  Object sphere;
  sphere.kind = Object::Kind::kSphere;
  sphere.sphere = {{0.1f, -0.2f, 0.0f}, 0.5f};
  // World centre (0.2, -0.4, 0) + (1, 2, -3); world radius 1.
  sphere.transform = glm::scale(glm::translate(glm::mat4(1.0f), {1, 2, -3}), glm::vec3(2.0f));
  s.objects.push_back(sphere);
  ASSERT_EQ(s.first_face_ids()[1], 1);
  View v;
  v.width = 160;
  v.height = 120;
  v.camera.eye = {1.5, 2.5, 4};
  v.camera.target = {1.2, 1.6, -3};
  v.camera.fovy = 30;
  v.camera.near = 0.5;
  v.camera.far = 40;
  const Frame f = render(s, v);
  const glm::dvec3 c(1.2, 1.6, -3);
  const RayGenerator rays(v);
  size_t hits = 0, checked = 0;
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const PixelRay r = rays.at(x + 0.5, y + 0.5);
      const glm::dvec3 d = glm::normalize(r.direction);
      const double along = glm::dot(c - r.origin, d);
      const double dist = glm::length(c - r.origin - along * d);
      const int32_t id = f.face[f.pixel(x, y)];
      if (dist < 1 - 1e-4) {
        ++hits;
        ASSERT_EQ(id, 1) << x << "," << y;
        const double t = (along - std::sqrt(1 - dist * dist)) / glm::length(r.direction);
        EXPECT_NEAR(f.depth[f.pixel(x, y)], t, 1e-5 * t);
      } else if (dist > 1 + 1e-4) {
        ++checked;
        EXPECT_NE(id, 1) << x << "," << y;
      }
    }
  }
  EXPECT_GT(hits, 1000u);
  EXPECT_GT(checked, 1000u);
  EXPECT_EQ(f.stats.get("spheres"), 1.0);
}

TEST(RayCast, NonUniformlyScaledSphereIsAnEllipsoid) {
  Scene s;
  Object e;
  e.kind = Object::Kind::kSphere;
  e.transform = glm::scale(glm::translate(glm::mat4(1.0f), {20, -10, 0}), glm::vec3(8, 4, 4));
  s.objects.push_back(e);
  const Frame f = render(s, test::pixel_view(40, 20));
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 40; ++x) {
      const double u = (x + 0.5 - 20) / 8, w = (y + 0.5 - 10) / 4, r2 = u * u + w * w;
      if (std::fabs(r2 - 1) < 1e-3) continue;
      EXPECT_EQ(f.face[f.pixel(x, y)], r2 < 1 ? 0 : -1) << x << "," << y;
      if (r2 < 1) {
        EXPECT_NEAR(f.depth[f.pixel(x, y)], 10 - 4 * std::sqrt(1 - r2), 1e-4);
      }
    }
  }
}

TEST(RayCast, OrthographicNearerFaceWinsWithExactDepth) {
  test::MeshBuilder b;
  b.face({b.vertex(2, 2, -5), b.vertex(2, 12, -5), b.vertex(12, 12, -5), b.vertex(12, 2, -5)});
  b.face({b.vertex(6, 6, -4), b.vertex(6, 16, -4), b.vertex(16, 16, -4), b.vertex(16, 6, -4)});
  const Frame f = render(one_mesh(b.mesh), test::pixel_view(20, 20));
  EXPECT_EQ(f.face[f.pixel(3, 3)], 0);
  EXPECT_EQ(f.face[f.pixel(8, 8)], 1);
  EXPECT_EQ(f.face[f.pixel(14, 14)], 1);
  EXPECT_EQ(f.face[f.pixel(0, 0)], -1);
  EXPECT_TRUE(std::isinf(f.depth[f.pixel(0, 0)]));
  EXPECT_NEAR(f.depth[f.pixel(8, 8)], 14.0, 1e-5);
  EXPECT_NEAR(f.depth[f.pixel(3, 3)], 15.0, 1e-5);
  EXPECT_EQ(f.stats.get("rays"), 400.0);
  EXPECT_EQ(f.stats.get("hits"), 164.0);
}

TEST(RayCast, LargePolygonsBecomeTrianglesWithTheSamePicture) {
  // A planar comb: kMaxPolygonPrimCorners corners stay one primitive, one more becomes triangles
  // (a ray meeting a polygon's box steps through every corner: 10^5 corners took minutes).
  auto comb = [](size_t corners) {
    test::MeshBuilder b;
    std::vector<uint32_t> c;
    const size_t teeth = (corners - 2) / 2;
    for (size_t t = 0; t < teeth; ++t) {
      const double x = 1 + 18.0 * double(t) / double(teeth);
      c.push_back(b.vertex(x, 2, -5));
      c.push_back(b.vertex(x + 9.0 / double(teeth), 18, -5));
    }
    c.push_back(b.vertex(19, 19, -5));
    c.push_back(b.vertex(1, 19, -5));
    std::reverse(c.begin(), c.end());
    b.mesh.face_offsets.clear();
    b.mesh.face_offsets.push_back(0);
    b.mesh.indices = c;
    b.mesh.face_offsets.push_back(uint32_t(c.size()));
    b.mesh.face_material.push_back(0);
    return b.mesh;
  };
  const View view = test::pixel_view(20, 20);
  const Frame whole = render(one_mesh(comb(raycast::kMaxPolygonPrimCorners)), view);
  EXPECT_EQ(whole.stats.get("polygons"), 1.0);
  EXPECT_EQ(whole.stats.get("triangles"), 0.0);
  const size_t n = raycast::kMaxPolygonPrimCorners + 2;
  const Frame split = render(one_mesh(comb(n)), view);
  EXPECT_EQ(split.stats.get("polygons"), 0.0);
  EXPECT_EQ(split.stats.get("triangles"), double(n - 2));
  // The same face covers what it covered as one primitive (the teeth moved a little: compare
  // each with the z-buffer).
  for (const Frame* f : {&whole, &split}) {
    const Frame z = test::render_with(
        "zbuffer", one_mesh(comb(f == &whole ? raycast::kMaxPolygonPrimCorners : n)), view, {});
    EXPECT_EQ(f->face, z.face);
  }
}

TEST(RayCast, CullingAClosedMeshUnderPerspective) {
  const Scene s = one_mesh(icosphere(2));
  View v;
  v.width = 64;
  v.height = 48;
  v.camera.eye = {0.5, 0.8, 3};
  v.camera.fovy = 60;
  RenderOptions o;
  const Frame none = render(s, v, o);
  o.cull = CullMode::kBack;
  const Frame back = render(s, v, o);
  o.cull = CullMode::kFront;
  const Frame front = render(s, v, o);
  size_t covered = 0;
  for (size_t i = 0; i < none.face.size(); ++i) {
    EXPECT_EQ(none.face[i], back.face[i]);  // from outside, the nearest face is a front face
    EXPECT_EQ(none.face[i] >= 0, front.face[i] >= 0);
    if (none.face[i] >= 0) {
      ++covered;
      EXPECT_NE(none.face[i], front.face[i]);  // the inside of the far side instead
      EXPECT_GT(front.depth[i], none.depth[i]);
    }
  }
  EXPECT_GT(covered, 500u);
  // Spheres: back-culling keeps the entering hit, front-culling the leaving one.
  Scene sp;
  Object ball;
  ball.kind = Object::Kind::kSphere;
  sp.objects.push_back(ball);
  o.cull = CullMode::kBack;
  const Frame sb = render(sp, v, o);
  o.cull = CullMode::kFront;
  const Frame sf = render(sp, v, o);
  const size_t centre = sb.pixel(32, 24);
  ASSERT_EQ(sb.face[centre], 0);
  ASSERT_EQ(sf.face[centre], 0);
  EXPECT_GT(sf.depth[centre], sb.depth[centre] + 1.5f);
}

TEST(RayCast, FrameIsIdenticalForEveryThreadCount) {
  const std::string path = std::string(VSD_MESH_DIR) + "/elephant.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing: run `make deps`";
  const Scene s = load_scene(path);
  View v = test::framed(s, 301, 199);
  auto rc = make_algorithm("raycast");
  rc->build(s);
  RenderOptions o;
  o.threads = 1;
  o.pixel_counts = true;
  const Frame one = rc->render(v, o);
  for (int t : {2, 3, 7}) {
    o.threads = t;
    Frame many;
    rc->render(v, o, many);
    ASSERT_EQ(one.face.size(), many.face.size());
    EXPECT_EQ(std::memcmp(one.face.data(), many.face.data(), one.face.size() * sizeof(int32_t)), 0);
    EXPECT_EQ(std::memcmp(one.depth.data(), many.depth.data(), one.depth.size() * sizeof(float)),
              0);
    EXPECT_EQ(one.stats.get("nodes_visited"), many.stats.get("nodes_visited"));
  }
}

TEST(RayCast, DegenerateAndNonFiniteGeometryIsADocumentedMiss) {
  test::MeshBuilder b;
  b.face({b.vertex(1, 1), b.vertex(5, 5), b.vertex(9, 9)});     // collinear
  b.face({b.vertex(1, 8), b.vertex(1, 8), b.vertex(6, 3)});     // repeated corner
  b.face({b.vertex(2, 2), b.vertex(2, 2), b.vertex(2, 2)});     // a point
  b.face({b.vertex(12, 1), b.vertex(12, 9), b.vertex(19, 5)});  // a real one
  const uint32_t nan = b.vertex(14, 5);
  b.mesh.positions[nan].x = std::nanf("");
  b.face({nan, b.vertex(10, 9), b.vertex(18, 9)});
  const Scene s = one_mesh(b.mesh);
  const Frame f = render(s, test::pixel_view(20, 10));
  EXPECT_EQ(f.stats.get("primitives_skipped"), 1.0);
  size_t covered = 0;
  for (size_t i = 0; i < f.face.size(); ++i) {
    EXPECT_FALSE(std::isnan(f.depth[i]));
    if (f.face[i] >= 0) {
      EXPECT_EQ(f.face[i], 3);
      ++covered;
    }
  }
  EXPECT_GT(covered, 20u);
  // A zero or non-finite direction hits nothing.
  raycast::RayScene rs;
  rs.build(s);
  Hit h;
  raycast::RayCounts counts;
  EXPECT_FALSE(rs.intersect<false>(make_ray({15, -5, 10}, {0, 0, 0}, 0, Cull::kNone), h, counts));
  EXPECT_FALSE(rs.intersect<false>(make_ray({15, -5, 10}, {0, std::nanf(""), -1}, 0, Cull::kNone),
                                   h, counts));
  // An empty scene renders background.
  const Frame empty = render(Scene{}, test::pixel_view(8, 8));
  for (int32_t id : empty.face) EXPECT_EQ(id, -1);
}

TEST(RayCast, StatisticsAndExplainPictures) {
  const Scene s = one_mesh(icosphere(3));
  View v;
  v.width = 64;
  v.height = 64;
  v.camera.eye = {0, 0, 3};
  RenderOptions o;
  o.explain_dir = (std::filesystem::temp_directory_path() / "vsd_raycast_explain").string();
  std::filesystem::remove_all(o.explain_dir);
  const Frame f = render(s, v, o);
  EXPECT_EQ(f.stats.get("triangles"), 1280.0);
  EXPECT_GT(f.stats.get("bvh_nodes"), 1280.0 / bvh::kMaxLeafSize);
  EXPECT_EQ(f.stats.get("bvh_nodes"), 2 * f.stats.get("bvh_leaves") - 1);
  EXPECT_LE(f.stats.get("bvh_max_leaf"), double(bvh::kMaxLeafSize));
  // A wide node stands for one to seven binary inner nodes.
  const double inner = f.stats.get("bvh_nodes") - f.stats.get("bvh_leaves");
  EXPECT_GE(f.stats.get("bvh_wide_nodes"), inner / 7);
  EXPECT_LE(f.stats.get("bvh_wide_nodes"), inner);
  EXPECT_GT(f.stats.get("bvh_sah_cost"), 1.0);
  EXPECT_GT(f.stats.get("nodes_visited_per_ray"), 1.0);
  EXPECT_GT(f.stats.get("hits"), 0.0);
  EXPECT_TRUE(std::filesystem::exists(o.explain_dir + "/bvh.png"));
  EXPECT_TRUE(std::filesystem::exists(o.explain_dir + "/nodes_visited.png"));
}

}  // namespace
}  // namespace vsd
