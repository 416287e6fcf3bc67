// The ray caster's planar polygons: the winding-number test against the triangle test, watertight
// closed meshes of quads (and quads mixed with triangles) at every vertex and edge, non-convex
// polygons against the point-in-polygon truth, culling, the planarity rule, and agreement with the
// z-buffer and with the triangulated polygons on real meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "algorithms/raycast/intersect.hpp"
#include "algorithms/raycast/ray_scene.hpp"
#include "core/polygon.hpp"
#include "core/ray_generator.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"
#include "vsd/query.hpp"

namespace vsd {
namespace {

using raycast::Cull;
using raycast::Hit;
using raycast::make_ray;
using raycast::PolygonPrim;
using raycast::Prim;

Frame render(const Scene& s, const View& v, const RenderOptions& o = {}) {
  return test::render_with("raycast", s, v, o);
}

Scene one_mesh(Mesh m, const glm::mat4& transform = glm::mat4(1.0f)) {
  Scene s;
  test::add_mesh_object(s, std::move(m), transform);
  return s;
}

// The surface of the cube [-1, 1]^3 as n x n quads per side, corners shared, counter-clockwise
// seen from outside; with `sphere`, every vertex pushed out onto the unit sphere (the quads are
// then mostly not planar).
Mesh cube_grid(int n, bool sphere) {
  Mesh m;
  std::map<std::array<int, 3>, uint32_t> index;
  auto vertex = [&](std::array<int, 3> l) {
    auto [it, fresh] = index.try_emplace(l, uint32_t(m.positions.size()));
    if (fresh) {
      glm::dvec3 p(l[0], l[1], l[2]);
      p = p * (2.0 / n) - 1.0;
      m.positions.emplace_back(sphere ? glm::normalize(p) : p);
    }
    return it->second;
  };
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int side : {0, n}) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          uint32_t q[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> l;
            l[a] = side, l[b] = i + di[k], l[c] = j + dj[k];
            q[k] = vertex(l);
          }
          // e_b x e_c = e_a: counter-clockwise seen from +a.
          if (side == n) {
            m.add_face({q[0], q[1], q[2], q[3]});
          } else {
            m.add_face({q[0], q[3], q[2], q[1]});
          }
        }
      }
    }
  }
  return m;
}

// A torus of nu x nv quads (planar: each is an isosceles trapezoid), outward-facing.
Mesh torus(int nu, int nv, double big, double small) {
  Mesh m;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      m.positions.emplace_back((big + small * std::cos(v)) * std::cos(u),
                               (big + small * std::cos(v)) * std::sin(u), small * std::sin(v));
    }
  }
  auto at = [&](int i, int j) { return uint32_t((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j)
      m.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
  }
  return m;
}

// A latitude-longitude sphere: quads, and triangle fans at the poles, outward-facing.
Mesh uv_sphere(int longitudes, int latitudes) {
  Mesh m;
  m.positions.emplace_back(0, 0, -1);  // south pole
  for (int j = 1; j < latitudes; ++j) {
    const double phi = M_PI * j / latitudes - M_PI / 2;
    for (int i = 0; i < longitudes; ++i) {
      const double theta = 2 * M_PI * i / longitudes;
      m.positions.emplace_back(std::cos(phi) * std::cos(theta), std::cos(phi) * std::sin(theta),
                               std::sin(phi));
    }
  }
  m.positions.emplace_back(0, 0, 1);
  const auto north = uint32_t(m.positions.size() - 1);
  auto at = [&](int i, int j) { return uint32_t(1 + (j - 1) * longitudes + i % longitudes); };
  for (int i = 0; i < longitudes; ++i) {
    m.add_face({0, at(i + 1, 1), at(i, 1)});
    for (int j = 1; j + 1 < latitudes; ++j) {
      m.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
    m.add_face({at(i, latitudes - 1), at(i + 1, latitudes - 1), north});
  }
  return m;
}

// A mesh object's faces as RayScene takes them (a triangle, a polygon that polygon_plane accepts,
// else the triangles of triangulate_polygon), in world space, tested one by one without a BVH.
struct Faces {
  std::vector<glm::vec3> world, corners;
  std::vector<std::pair<PolygonPrim, int32_t>> polygons;
  std::vector<Prim> triangles;

  explicit Faces(const Scene& s) {
    const Mesh& mesh = s.meshes[s.objects[0].mesh];
    const glm::dmat4 m(s.objects[0].transform);
    for (const glm::vec3& p : mesh.positions) {
      world.push_back(glm::vec3(m * glm::dvec4(glm::dvec3(p), 1.0)));
    }
    for (size_t f = 0; f < mesh.face_count(); ++f) {
      std::vector<glm::vec3> c;
      for (uint32_t k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k) {
        c.push_back(world[mesh.indices[k]]);
      }
      const auto face = int32_t(f);
      if (c.size() > 3) {
        if (auto plane = raycast::polygon_plane(c)) {
          plane->first = uint32_t(corners.size());
          plane->count = uint32_t(c.size());
          corners.insert(corners.end(), c.begin(), c.end());
          polygons.emplace_back(*plane, face);
          continue;
        }
      }
      const std::vector<glm::dvec3> exact(c.begin(), c.end());
      std::vector<glm::uvec3> local;
      triangulate_polygon(exact, local);
      for (const glm::uvec3& t : local) triangles.push_back(Prim{c[t.x], face, c[t.y], 0, c[t.z], 0});
    }
  }

  // Every hit along the ray: (t, face).
  std::vector<std::pair<float, int32_t>> hits(const raycast::Ray& ray) const {
    std::vector<std::pair<float, int32_t>> out;
    for (const Prim& p : triangles) {
      Hit h;
      if (raycast::intersect_triangle(ray, p, 0, h)) out.emplace_back(h.t, p.face);
    }
    for (const auto& [poly, face] : polygons) {
      Hit h;
      if (raycast::intersect_polygon(ray, poly, corners.data(), 0, h)) out.emplace_back(h.t, face);
    }
    return out;
  }
};

// Rays from far outside through every vertex, every edge midpoint and every planar face's
// centroid of a closed mesh, along minus the mean normal of the faces there, so they enter the mesh
// at that point: exactly one face takes the entry point (never none, never two), the whole line
// crosses the surface an even number of times, and the BVH finds the entry too.
void expect_watertight(const Scene& s) {
  const Faces faces(s);
  raycast::RayScene rs;
  rs.build(s);
  const Mesh& mesh = s.meshes[0];
  const Bounds b = s.bounds();
  const auto far = float(4 * b.radius());
  std::vector<glm::dvec3> vertex_normal(mesh.positions.size(), glm::dvec3(0.0));
  std::map<std::pair<uint32_t, uint32_t>, glm::dvec3> edge_normal;
  std::vector<std::pair<glm::vec3, glm::dvec3>> targets;  // point, normal
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    std::vector<glm::dvec3> c;
    glm::dvec3 centroid(0.0);
    for (uint32_t k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k) {
      c.emplace_back(faces.world[mesh.indices[k]]);
      centroid += c.back() / double(mesh.face_size(f));
    }
    const glm::dvec3 n = glm::normalize(newell_normal(c));
    // (The centroid of a polygon that is not planar is not on its triangles.)
    const std::vector<glm::vec3> corners(c.begin(), c.end());
    if (c.size() == 3 || raycast::polygon_plane(corners)) {
      targets.emplace_back(glm::vec3(centroid), n);
    }
    for (uint32_t k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k) {
      const uint32_t next = k + 1 == mesh.face_offsets[f + 1] ? mesh.face_offsets[f] : k + 1;
      vertex_normal[mesh.indices[k]] += n;
      edge_normal[std::minmax(mesh.indices[k], mesh.indices[next])] += n;
    }
  }
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    targets.emplace_back(faces.world[v], vertex_normal[v]);
  }
  for (const auto& [e, n] : edge_normal) {
    targets.emplace_back((faces.world[e.first] + faces.world[e.second]) * 0.5f, n);
  }
  size_t missed = 0, not_one = 0, odd = 0;
  for (const auto& [p, n] : targets) {
    const glm::vec3 d = -glm::vec3(glm::normalize(n));
    const raycast::Ray ray = make_ray(p - d * far, d, 0.0f, Cull::kNone);
    Hit hit;
    raycast::RayCounts counts;
    if (!rs.intersect<false>(ray, hit, counts) || hit.t > far * (1 + 1e-5f)) ++missed;
    const auto all = faces.hits(ray);
    const auto at_target = std::count_if(all.begin(), all.end(), [&](const auto& h) {
      return std::fabs(h.first - far) <= 1e-4f * far;
    });
    not_one += at_target != 1;
    odd += all.size() % 2;
  }
  EXPECT_EQ(missed, 0u) << "of " << targets.size() << " rays";
  EXPECT_EQ(not_one, 0u) << "of " << targets.size() << " rays";
  EXPECT_EQ(odd, 0u) << "of " << targets.size() << " rays";
}

const glm::mat4 kTilt = glm::rotate(glm::mat4(1.0f), 0.3f, glm::normalize(glm::vec3(1, 2, 3)));

TEST(Polygon, MatchesTheTriangleTestOnTriangles) {
  // Triangles on an integer grid and rays along the axes and diagonals through grid points, so
  // edge functions come out exactly 0 (the tie rule) as well as any sign; plus random rays.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(-3, 3);
  std::uniform_real_distribution<float> real(-3, 3);
  size_t hits = 0, tested = 0;
  for (int n = 0; n < 2000; ++n) {
    Prim p{{coord(rng), coord(rng), coord(rng)},
           0,
           {coord(rng), coord(rng), coord(rng)},
           0,
           {coord(rng), coord(rng), coord(rng)},
           0};
    const glm::dvec3 normal = glm::cross(glm::dvec3(p.b - p.a), glm::dvec3(p.c - p.a));
    if (glm::length(normal) == 0) continue;  // both tests miss it; the polygon has no plane
    const std::vector<glm::vec3> corners = {p.a, p.b, p.c};
    const PolygonPrim poly{0, 3, glm::normalize(normal), glm::dvec3(p.a)};
    for (int r = 0; r < 40; ++r) {
      glm::vec3 o, d;
      if (r < 30) {
        o = glm::vec3(coord(rng), coord(rng), coord(rng));
        d = glm::vec3(coord(rng), coord(rng), coord(rng));
      } else {
        o = glm::vec3(real(rng), real(rng), real(rng));
        d = glm::vec3(real(rng), real(rng), real(rng));
      }
      // Nearly in the triangle's plane, Woop's t is rounding noise that may or may not land in
      // range; the inside test is all that is compared here.
      if (std::fabs(glm::dot(poly.normal, glm::normalize(glm::dvec3(d)))) < 0.05) continue;
      o -= d * 10.0f;
      for (Cull cull : {Cull::kNone, Cull::kBack, Cull::kFront}) {
        const raycast::Ray ray = make_ray(o, d, 0.0f, cull);
        if (!ray.valid) continue;
        Hit ht, hp;
        const bool t = raycast::intersect_triangle(ray, p, 0, ht);
        const bool q = raycast::intersect_polygon(ray, poly, corners.data(), 0, hp);
        ASSERT_EQ(t, q) << "triangle " << n << " ray " << r;
        ++tested;
        if (t) {
          ++hits;
          EXPECT_NEAR(ht.t, hp.t, 1e-4 * std::max(1.0f, ht.t));
        }
      }
    }
  }
  EXPECT_GT(hits, tested / 20);
}

// An edge whose float edge function rounds to 0 though the ray passes beside it: from p to q below,
// (1 + 2^-23)(1 - 2^-24) rounds to 1, so the float value is 0 while the exact one is
// -2^-24 + 2^-47 < 0 — the edge passes just right of the ray, which is inside the triangle and the
// quad to its left. The exact sign says so; the tie rule alone (for a 0 that is not really 0)
// would say the opposite and miss both.
TEST(Polygon, AnEdgeFunctionRoundedToZeroTakesItsExactSign) {
  const float z = 5;
  const glm::vec3 p(-1, -1 + 0x1p-24f, z), q(1 + 0x1p-23f, 1, z), r(-3, 1, z), s(-3, p.y, z);
  const raycast::Ray ray = make_ray({0, 0, 0}, {0, 0, 1}, 0.0f, Cull::kNone);
  ASSERT_EQ(q.x * p.y - q.y * p.x, 0.0f);  // in the sheared plane of this ray, (x, y) as is
  Hit h;
  EXPECT_TRUE(raycast::intersect_triangle(ray, Prim{p, 0, q, 0, r, 0}, 0, h));
  const std::vector<glm::vec3> quad = {p, q, r, s};
  const auto plane = raycast::polygon_plane(quad);
  ASSERT_TRUE(plane);
  PolygonPrim poly = *plane;
  poly.count = 4;
  h = Hit{};
  EXPECT_TRUE(raycast::intersect_polygon(ray, poly, quad.data(), 0, h));
  EXPECT_FLOAT_EQ(h.t, z);
}

TEST(Polygon, WatertightCubesOfQuads) {
  for (int n : {1, 4}) {
    const Scene s = one_mesh(cube_grid(n, false), kTilt);
    SCOPED_TRACE(n);
    raycast::RayScene rs;
    rs.build(s);
    EXPECT_EQ(rs.polygons(), size_t(6 * n * n));
    EXPECT_EQ(rs.triangles(), 0u);
    expect_watertight(s);
  }
  // Rays exactly along the axes through a grid of points that includes every edge and vertex of
  // the 4 x 4 quads (edge functions exactly 0, decided by the tie rule): the cube is entered once
  // and left once, never zero or two times at a shared edge or vertex.
  const Faces faces(one_mesh(cube_grid(4, false)));
  for (float x = -0.875f; x < 1.0f; x += 0.125f) {
    for (float y = -0.875f; y < 1.0f; y += 0.125f) {
      for (int axis = 0; axis < 3; ++axis) {
        for (float dir : {1.0f, -1.0f}) {
          glm::vec3 o, d(0.0f);
          o[axis] = -5 * dir;
          o[(axis + 1) % 3] = x;
          o[(axis + 2) % 3] = y;
          d[axis] = dir;
          EXPECT_EQ(faces.hits(make_ray(o, d, 0.0f, Cull::kNone)).size(), 2u) << x << "," << y;
        }
      }
    }
  }
  // Along the main diagonal, through two corners where three quads meet.
  EXPECT_EQ(faces.hits(make_ray({-3, -3, -3}, {1, 1, 1}, 0.0f, Cull::kNone)).size(), 2u);
}

TEST(Polygon, WatertightTorusOfQuads) {
  const Scene s = one_mesh(torus(24, 12, 1.0, 0.4), kTilt);
  raycast::RayScene rs;
  rs.build(s);
  EXPECT_EQ(rs.polygons(), 24u * 12u);  // all planar within the rule
  expect_watertight(s);
}

TEST(Polygon, WatertightMixedMeshes) {
  // Quads with triangle fans at the poles.
  const Scene uv = one_mesh(uv_sphere(16, 10), kTilt);
  raycast::RayScene rs;
  rs.build(uv);
  EXPECT_EQ(rs.polygons(), 16u * 8u);
  EXPECT_EQ(rs.triangles(), 32u);
  expect_watertight(uv);
  // A cube grid pushed onto the sphere: most quads are not planar and are triangulated, the
  // symmetric ones stay polygons, side by side.
  const Scene qs = one_mesh(cube_grid(5, true), kTilt);
  rs.build(qs);
  EXPECT_GT(rs.polygons(), 0u);
  EXPECT_GT(rs.triangles(), 0u);
  expect_watertight(qs);
}

// Polygons given in pixel coordinates (x right, y down), as MeshBuilder takes them.
using Poly2 = std::vector<glm::dvec2>;

// The winding number of point p about polygon c (crossings of the half-line to +x).
int winding(const Poly2& c, const glm::dvec2& p) {
  int w = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const glm::dvec2 &a = c[i], &b = c[(i + 1) % c.size()];
    const double side = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
    if (a.y <= p.y && b.y > p.y && side > 0) ++w;
    if (a.y > p.y && b.y <= p.y && side < 0) --w;
  }
  return w;
}

double distance_to_edges(const Poly2& c, const glm::dvec2& p) {
  double d = INFINITY;
  for (size_t i = 0; i < c.size(); ++i) {
    const glm::dvec2 &a = c[i], &b = c[(i + 1) % c.size()];
    const double t = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
    d = std::min(d, glm::length(p - a - t * (b - a)));
  }
  return d;
}

TEST(Polygon, MixedFlatMeshCoversEveryPixelCentreOnce) {
  // A 12 x 12 pixel square tiled by cells of 2 x 2 pixels whose corners, edge midpoints and
  // centres are all pixel centres: quads, cells split into triangles, an L-shaped hexagon, a
  // U-shaped octagon (triangles in its notch) and a 2 x 2 block as an octagon with collinear
  // corners. Every pixel centre on the square, on an edge or a vertex too, is taken by exactly
  // one face: the one containing the point moved by the tie rule's perturbation, which in this
  // view (rays along -z) is (x - e^2, y - e) in pixel coordinates.
  auto corner = [](int i, int j) { return glm::dvec2(0.5 + 2 * i, 0.5 + 2 * j); };
  std::vector<Poly2> polys;
  auto add = [&](std::initializer_list<std::pair<int, int>> c) {
    Poly2 p;
    for (auto [i, j] : c) p.push_back(corner(i, j));
    polys.push_back(p);
  };
  std::vector<std::vector<int>> used(6, std::vector<int>(6, 0));
  auto use = [&](std::initializer_list<std::pair<int, int>> cells) {
    for (auto [i, j] : cells) used[size_t(i)][size_t(j)] = 1;
  };
  add({{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}});  // L (counter-clockwise on screen)
  use({{0, 0}, {1, 0}, {0, 1}});
  add({{3, 0}, {3, 2}, {4, 2}, {4, 1}, {5, 1}, {5, 2}, {6, 2}, {6, 0}});  // U, notch at (4, 1)
  use({{3, 0}, {4, 0}, {5, 0}, {3, 1}, {5, 1}});
  add({{4, 1}, {4, 2}, {5, 1}});
  add({{4, 2}, {5, 2}, {5, 1}});
  use({{4, 1}});
  add({{2, 2}, {2, 3}, {2, 4}, {3, 4}, {4, 4}, {4, 3}, {4, 2}, {3, 2}});  // collinear corners
  use({{2, 2}, {3, 2}, {2, 3}, {3, 3}});
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      if (used[size_t(i)][size_t(j)]) continue;
      if ((i + 2 * j) % 3 == 0) {  // two triangles, either diagonal
        if (i % 2 == 0) {
          add({{i, j}, {i, j + 1}, {i + 1, j + 1}});
          add({{i, j}, {i + 1, j + 1}, {i + 1, j}});
        } else {
          add({{i, j}, {i, j + 1}, {i + 1, j}});
          add({{i + 1, j}, {i, j + 1}, {i + 1, j + 1}});
        }
      } else {
        add({{i, j}, {i, j + 1}, {i + 1, j + 1}, {i + 1, j}});
      }
    }
  }
  test::MeshBuilder b;
  std::map<std::pair<double, double>, uint32_t> vertex;
  for (const Poly2& p : polys) {
    std::vector<uint32_t> idx;
    for (const glm::dvec2& c : p) {
      auto [it, fresh] = vertex.try_emplace({c.x, c.y}, 0);
      if (fresh) it->second = b.vertex(c.x, c.y);
      idx.push_back(it->second);
    }
    b.mesh.indices.insert(b.mesh.indices.end(), idx.begin(), idx.end());
    b.mesh.face_offsets.push_back(uint32_t(b.mesh.indices.size()));
    b.mesh.face_material.push_back(0);
  }
  const Scene s = one_mesh(b.mesh);
  const Faces faces(s);
  ASSERT_EQ(faces.polygons.size(), polys.size() - faces.triangles.size());
  EXPECT_GT(faces.polygons.size(), 15u);
  EXPECT_GT(faces.triangles.size(), 10u);
  const View v = test::pixel_view(14, 14);
  const Frame f = render(s, v);
  const raycast::PixelRays rays(v, raycast::RaySpace{});
  size_t inside = 0;
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const glm::dvec2 moved(x + 0.5 - 1e-6, y + 0.5 - 1e-3);
      int32_t truth = -1;
      for (size_t k = 0; k < polys.size(); ++k) {
        if (winding(polys[k], moved) != 0) truth = int32_t(k);
      }
      const auto hits = faces.hits(rays.ray(x, y, 0.0f, Cull::kNone));
      if (truth < 0) {
        EXPECT_TRUE(hits.empty()) << x << "," << y;
      } else {
        ++inside;
        ASSERT_EQ(hits.size(), 1u) << x << "," << y;
        EXPECT_EQ(hits[0].second, truth) << x << "," << y;
      }
      EXPECT_EQ(f.face[f.pixel(x, y)], truth) << x << "," << y;
    }
  }
  EXPECT_EQ(inside, 144u);
}

// Non-convex and self-intersecting polygons, tilted in front of a perspective camera: a pixel is
// the polygon's exactly where its ray meets the plane at a point of nonzero winding number (and,
// culled, only from the side kept), at the plane's depth.
TEST(Polygon, NonConvexPolygonsMatchThePointInPolygonTruth) {
  std::vector<std::pair<const char*, Poly2>> shapes;
  shapes.push_back({"L", {{-2, -2}, {2, -2}, {2, -0.5}, {-0.5, -0.5}, {-0.5, 2}, {-2, 2}}});
  Poly2 star, pentagram, comb;
  for (int k = 0; k < 10; ++k) {
    const double a = M_PI * k / 5, r = k % 2 ? 0.8 : 2.2;
    star.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  for (int k = 0; k < 5; ++k) {
    const double a = 4 * M_PI * k / 5 + 0.1;
    pentagram.emplace_back(2.2 * std::cos(a), 2.2 * std::sin(a));  // winding 2 in the middle
  }
  for (int k = 0; k < 4; ++k) {  // teeth pointing up
    comb.emplace_back(-2 + k, 2);
    comb.emplace_back(-1.6 + k, 2);
    comb.emplace_back(-1.6 + k, -1);
    comb.emplace_back(-1 + k, -1);
  }
  comb.emplace_back(2, 2);
  comb.emplace_back(2.4, 2);
  comb.emplace_back(2.4, -2);
  comb.emplace_back(-2, -2);
  shapes.push_back({"star", star});
  shapes.push_back({"pentagram", pentagram});
  shapes.push_back({"comb", comb});

  View v;
  v.width = 120;
  v.height = 100;
  v.camera.eye = {0.3, 0.2, 6};
  v.camera.target = {0, 0, 0};
  v.camera.fovy = 50;
  const RayGenerator gen(v);
  const glm::dvec3 origin(0.1, -0.2, 0.3);
  const glm::dmat3 rot(glm::rotate(glm::dmat4(1.0), 0.6, glm::normalize(glm::dvec3(1, -2, 0.5))));
  const glm::dvec3 U = rot[0], V = rot[1], N = glm::cross(U, V);
  for (const auto& [name, shape] : shapes) {
    for (bool reversed : {false, true}) {
      Poly2 p = shape;
      if (reversed) std::reverse(p.begin(), p.end());
      Mesh m;
      std::vector<uint32_t> idx;
      for (const glm::dvec2& c : p) {
        m.positions.emplace_back(origin + c.x * U + c.y * V);
        idx.push_back(uint32_t(idx.size()));
      }
      m.indices = idx;
      m.face_offsets.push_back(uint32_t(idx.size()));
      m.face_material.push_back(0);
      double area = 0;  // signed, counter-clockwise positive (in the (U, V) plane)
      for (size_t k = 0; k < p.size(); ++k) {
        area += p[k].x * p[(k + 1) % p.size()].y - p[k].y * p[(k + 1) % p.size()].x;
      }
      const Scene s = one_mesh(m);
      raycast::RayScene rs;
      rs.build(s);
      ASSERT_EQ(rs.polygons(), 1u) << name;
      for (CullMode cull : {CullMode::kNone, CullMode::kBack, CullMode::kFront}) {
        SCOPED_TRACE(std::string(name) + (reversed ? " reversed" : "") + " cull " +
                     std::to_string(int(cull)));
        RenderOptions o;
        o.cull = cull;
        const Frame f = render(s, v, o);
        size_t in = 0, out = 0, deep = 0;
        for (int y = 0; y < v.height; ++y) {
          for (int x = 0; x < v.width; ++x) {
            const PixelRay r = gen.at(x + 0.5, y + 0.5);
            const double dn = glm::dot(N, r.direction);
            const double t = glm::dot(N, origin - r.origin) / dn;
            const glm::dvec3 q = r.origin + t * r.direction - origin;
            const glm::dvec2 uv(glm::dot(q, U), glm::dot(q, V));
            if (distance_to_edges(p, uv) < 1e-3) continue;
            const int w = winding(p, uv);
            // Counter-clockwise as seen is the front.
            const bool front = (dn < 0) == (area > 0);
            const bool kept = cull == CullMode::kNone || (cull == CullMode::kBack) == front;
            const bool expected = w != 0 && kept;
            const int32_t id = f.face[f.pixel(x, y)];
            ASSERT_EQ(id, expected ? 0 : -1) << x << "," << y << " winding " << w;
            if (expected) {
              ++in;
              deep += std::abs(w) > 1;
              EXPECT_NEAR(f.depth[f.pixel(x, y)], t, 1e-5 * t);
            } else {
              ++out;
            }
          }
        }
        // The camera sees the side N points to (eye at +z, N about +z).
        ASSERT_GT(glm::dot(N, v.camera.eye - origin), 0.0);
        const bool visible = cull == CullMode::kNone || (cull == CullMode::kBack) == (area > 0);
        if (visible) {
          EXPECT_GT(in, 500u);
          EXPECT_GT(out, 500u);
          if (std::string(name) == "pentagram") {
            EXPECT_GT(deep, 50u);
          }
        } else {
          EXPECT_EQ(in, 0u);
        }
      }
    }
  }
}

TEST(Polygon, PlanarityRule) {
  // Four corners at (+-1, +-1) alternately delta above and below z = 0: the Newell plane is z = 0,
  // every corner delta from it, radius sqrt(2); the tolerance 1e-6 sqrt(2) + 2^-22 (largest
  // coordinate 1) is about 1.65e-6.
  auto twisted = [](float delta) {
    return std::vector<glm::vec3>{{-1, -1, delta}, {1, -1, -delta}, {1, 1, delta}, {-1, 1, -delta}};
  };
  const auto flat = raycast::polygon_plane(twisted(0));
  ASSERT_TRUE(flat);
  EXPECT_NEAR(glm::length(flat->normal - glm::dvec3(0, 0, 1)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(flat->center), 0.0, 1e-12);
  EXPECT_TRUE(raycast::polygon_plane(twisted(1.5e-6f)));
  EXPECT_FALSE(raycast::polygon_plane(twisted(2e-6f)));
  // Far from the origin a float corner carries more rounding, and the tolerance with it.
  const glm::dmat3 tilt(kTilt);
  std::vector<glm::vec3> moved = twisted(0);
  for (glm::vec3& c : moved) {
    c = glm::vec3(tilt * glm::dvec3(c) * 0.1 + glm::dvec3(1000.3, 2000.7, 1500.1));
  }
  EXPECT_TRUE(raycast::polygon_plane(moved));
  // Degenerate and non-finite polygons are not taken.
  EXPECT_FALSE(
      raycast::polygon_plane(std::vector<glm::vec3>{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}));
  EXPECT_FALSE(
      raycast::polygon_plane(std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 0, 0}}));
  EXPECT_FALSE(raycast::polygon_plane(
      std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {1, std::nanf(""), 0}, {0, 1, 0}}));
  // A twisted quad keeps the triangulation path: two triangles, as before.
  test::MeshBuilder b;
  b.face({b.vertex(2, 2, 0), b.vertex(2, 8, 0.5), b.vertex(8, 8, 0), b.vertex(8, 2, 0.5)});
  b.face({b.vertex(10, 2), b.vertex(10, 8), b.vertex(16, 8), b.vertex(16, 2)});
  const Frame f = render(one_mesh(b.mesh), test::pixel_view(20, 10));
  EXPECT_EQ(f.stats.get("triangles"), 2.0);
  EXPECT_EQ(f.stats.get("polygons"), 1.0);
  EXPECT_EQ(f.face[f.pixel(5, 5)], 0);
  EXPECT_EQ(f.face[f.pixel(13, 5)], 1);
}

TEST(Polygon, QueryReportsTheNewellNormalAndNoBarycentrics) {
  const Scene s = one_mesh(cube_grid(1, false), kTilt);
  const SceneQuery q(s);
  const glm::dvec3 n = glm::dmat3(kTilt) * glm::dvec3(0, 0, 1);
  const glm::dvec3 at = glm::dmat3(kTilt) * glm::dvec3(0.2, -0.3, 1.0);
  const RayHit h = q.first_hit({at + 3.0 * n, -n});
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 3.0, 1e-5);
  EXPECT_NEAR(glm::length(h.point - at), 0.0, 1e-5);
  EXPECT_NEAR(glm::length(h.normal - n), 0.0, 1e-6);
  EXPECT_EQ(h.face, 5);  // the +z quad
  EXPECT_EQ(h.barycentric, glm::dvec2(0.0));
}

// Every polygon of `s` as triangles of its own face, the mapping back to the polygon's id in
// `face`: the ray caster's answers on it are the reference for the polygon path.
Scene triangulated(const Scene& s, std::vector<int32_t>& face) {
  Mesh out;
  const Mesh& m = s.meshes[0];
  out.positions = m.positions;
  std::vector<glm::uvec3> local;
  for (size_t f = 0; f < m.face_count(); ++f) {
    std::vector<glm::dvec3> c;
    const glm::dmat4 t(s.objects[0].transform);
    for (uint32_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) {
      c.emplace_back(glm::vec3(t * glm::dvec4(glm::dvec3(m.positions[m.indices[k]]), 1.0)));
    }
    local.clear();
    triangulate_polygon(c, local);
    const uint32_t* idx = m.indices.data() + m.face_offsets[f];
    for (const glm::uvec3& l : local) {
      out.add_face({idx[l.x], idx[l.y], idx[l.z]});
      face.push_back(int32_t(f));
    }
  }
  Scene r;
  test::add_mesh_object(r, out, s.objects[0].transform);
  return r;
}

// Meshes with polygons: the same face ids and depths as the z-buffer (which snaps vertices to
// 1/256 pixel, so >= 99.9% of covered pixels) and, where the polygons are simple, exactly the
// same face ids as the ray caster on the triangulated polygons (depth within 1e-5).
TEST(Polygon, MeshesAgreeWithTheZBufferAndTheTriangulation) {
  std::vector<std::string> paths = {std::string(VSD_SOURCE_DIR) + "/scenes/house.obj"};
  for (const char* name : {"torus_quad.off", "cross_quad.off", "mpi.off", "P.off",
                           "double-torus-example.off", "corner_poly.off", "cube_poly.off"}) {
    const std::string path = std::string(VSD_MESH_DIR) + "/" + name;
    if (std::filesystem::exists(path)) paths.push_back(path);
  }
  if (paths.size() == 1) std::printf("[ polygon ] CGAL meshes missing: run `make deps`\n");
  for (const std::string& path : paths) {
    const Scene s = load_scene(path);
    SCOPED_TRACE(path);
    std::vector<int32_t> face_of;
    const Scene tri = triangulated(s, face_of);
    for (int view = 0; view < 3; ++view) {
      View v = test::framed(s, 400, 300);
      const glm::dvec3 c = v.camera.target;
      v.camera.eye =
          c + glm::dmat3(glm::rotate(glm::dmat4(1.0), 1.9 * view, glm::dvec3(0.3, 1, 0.2))) *
                  (v.camera.eye - c);
      const Frame ours = render(s, v);
      EXPECT_GT(ours.stats.get("polygons"), 0.0);
      auto zb = make_algorithm("zbuffer");
      zb->build(s);
      const Frame z = zb->render(v, {});
      const Frame t = render(tri, v);
      size_t covered = 0, same_z = 0, same_t = 0;
      for (size_t i = 0; i < ours.face.size(); ++i) {
        const int32_t tf = t.face[i] < 0 ? -1 : face_of[size_t(t.face[i])];
        if (ours.face[i] < 0 && z.face[i] < 0 && tf < 0) continue;
        ++covered;
        if (ours.face[i] == z.face[i]) {
          ++same_z;
          if (ours.face[i] >= 0) {
            EXPECT_NEAR(ours.depth[i], z.depth[i], 1e-4 * z.depth[i]);
          }
        }
        if (ours.face[i] == tf) {
          ++same_t;
          if (tf >= 0) {
            EXPECT_NEAR(ours.depth[i], t.depth[i], 1e-4 * t.depth[i]);
          }
        }
      }
      std::printf("[ polygon ] %-28s view %d: %zu covered, z-buffer %.4f%%, triangulated %zu off\n",
                  std::filesystem::path(path).filename().c_str(), view, covered,
                  100.0 * double(same_z) / double(covered), covered - same_t);
      EXPECT_GT(covered, 2000u);
      EXPECT_GE(double(same_z), 0.999 * double(covered));
      EXPECT_EQ(same_t, covered);
    }
  }
}

}  // namespace
}  // namespace vsd
