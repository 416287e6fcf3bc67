// Splitting planar polygons by a plane: corner and polygon classification with the tolerance,
// splits through corners and near corners, random polygons and planes (nearly coplanar ones and
// ones through corners included) whose parts' areas add up, and a closed mesh cut by a plane
// that stays watertight because neighbours make bit-identical new corners.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "core/plane_split.hpp"
#include "core/polygon.hpp"

namespace vsd {
namespace {

using Poly = std::vector<glm::dvec3>;

double area(const Poly& p) { return 0.5 * glm::length(newell_normal(p)); }

TEST(PlaneSplit, ClassifiesCornersWithTheTolerance) {
  const Plane z{{0, 0, 1}, -1};  // z = 1
  EXPECT_EQ(classify_point({5, 5, 2}, z, 1e-3), Side::kFront);
  EXPECT_EQ(classify_point({5, 5, 0}, z, 1e-3), Side::kBack);
  EXPECT_EQ(classify_point({5, 5, 1.0009}, z, 1e-3), Side::kOn);
  EXPECT_EQ(classify_point({5, 5, 0.9991}, z, 1e-3), Side::kOn);
  EXPECT_EQ(classify_point({5, 5, 1.0011}, z, 1e-3), Side::kFront);
  // The tolerance grows with the coordinates and with the plane's distance from the origin.
  EXPECT_DOUBLE_EQ(split_tolerance(z, 10), 10 * kPlaneRelativeTolerance);
  EXPECT_DOUBLE_EQ(split_tolerance(Plane{{0, 0, 1}, -50}, 10), 50 * kPlaneRelativeTolerance);
  EXPECT_DOUBLE_EQ(split_tolerance(z, 10, 1e-9), 1e-8);
  EXPECT_EQ(coordinate_magnitude(Poly{{1, -7, 2}, {3, 4, -5}}), 7);
}

TEST(PlaneSplit, ClassifiesPolygons) {
  const Plane z{{0, 0, 1}, 0};
  const Poly ccw{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};  // counter-clockwise seen from +z
  const Poly cw{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  const Poly above{{0, 0, 1}, {1, 0, 2}, {0, 1, 1}};
  const Poly touching_below{{0, 0, 0}, {1, 0, -1}, {0, 1, -1}};  // one corner on the plane
  const Poly spanning{{0, 0, -1}, {1, 0, 1}, {0, 1, 0}};
  const double tol = 1e-9;
  EXPECT_EQ(classify_polygon(ccw, z, tol), PolygonSide::kCoplanarSame);
  EXPECT_EQ(classify_polygon(cw, z, tol), PolygonSide::kCoplanarOpposite);
  EXPECT_EQ(classify_polygon(above, z, tol), PolygonSide::kFront);
  EXPECT_EQ(classify_polygon(touching_below, z, tol), PolygonSide::kBack);
  EXPECT_EQ(classify_polygon(spanning, z, tol), PolygonSide::kSpanning);
  // Within the tolerance a tilted polygon is coplanar.
  const Poly tilted{{0, 0, 0}, {1, 0, 0.5e-9}, {0, 1, -0.5e-9}};
  EXPECT_EQ(classify_polygon(tilted, z, tol), PolygonSide::kCoplanarSame);
  EXPECT_EQ(classify_polygon(tilted, z, 1e-10), PolygonSide::kSpanning);
  // The polygon's own plane.
  const Plane own = supporting_plane(spanning);
  EXPECT_EQ(classify_polygon(spanning, own, split_tolerance(own, 1)), PolygonSide::kCoplanarSame);
  EXPECT_NEAR(glm::length(own.normal), 1.0, 1e-15);
  // No area: a zero normal, and everything is on that "plane".
  const Poly line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  EXPECT_EQ(supporting_plane(line).normal, glm::dvec3(0.0));
  EXPECT_EQ(classify_polygon(line, z, tol), PolygonSide::kFront);
  EXPECT_EQ(classify_polygon(above, supporting_plane(line), tol), PolygonSide::kCoplanarSame);
}

TEST(PlaneSplit, SplitsASquareAcrossTwoEdges) {
  const Poly square{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  const Plane x1{{1, 0, 0}, -1};  // x = 1, front towards +x
  Poly front, back;
  ASSERT_EQ(split_polygon(square, x1, 1e-9, front, back), PolygonSide::kSpanning);
  EXPECT_EQ(front, (Poly{{1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 2, 0}}));
  EXPECT_EQ(back, (Poly{{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 0}}));
  // Not spanning: both parts left empty, even if they held something before.
  EXPECT_EQ(split_polygon(front, Plane{{1, 0, 0}, 1}, 1e-9, front, back), PolygonSide::kFront);
  EXPECT_TRUE(front.empty());
  EXPECT_TRUE(back.empty());
}

TEST(PlaneSplit, PlaneThroughCornersMakesNoNewCorners) {
  const Poly square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  // The diagonal from (0, 0) to (1, 1); front is where x > y.
  const Plane diagonal{glm::normalize(glm::dvec3(1, -1, 0)), 0};
  Poly front, back;
  ASSERT_EQ(split_polygon(square, diagonal, 1e-9, front, back), PolygonSide::kSpanning);
  EXPECT_EQ(front, (Poly{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}));
  EXPECT_EQ(back, (Poly{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  // A corner just off the plane, within the tolerance, counts as on it: no sliver beside it.
  const Poly nudged{{0, 0, 0}, {1, 0, 0}, {1 + 1e-12, 1, 0}, {0, 1, 0}};
  ASSERT_EQ(split_polygon(nudged, diagonal, 1e-9, front, back), PolygonSide::kSpanning);
  EXPECT_EQ(front.size(), 3u);
  EXPECT_EQ(back.size(), 3u);
  EXPECT_EQ(front[2], nudged[2]);  // kept where it was, not moved onto the plane
  EXPECT_EQ(back[1], nudged[2]);
  // Touching the plane at one corner only is not spanning.
  const Plane through_corner{glm::normalize(glm::dvec3(1, 1, 0)), 0};
  EXPECT_EQ(split_polygon(square, through_corner, 1e-9, front, back), PolygonSide::kFront);
}

// A random convex polygon of n corners on an ellipse in a random plane around `center`.
Poly random_convex(std::mt19937_64& rng, int n, const glm::dvec3& center, double size) {
  std::uniform_real_distribution<double> u(-1, 1), angle(0, 2 * std::numbers::pi);
  glm::dvec3 normal;
  do {
    normal = {u(rng), u(rng), u(rng)};
  } while (glm::length(normal) < 0.1);
  normal = glm::normalize(normal);
  const glm::dvec3 e1 = glm::normalize(
      glm::cross(normal, std::abs(normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
  const glm::dvec3 e2 = glm::cross(normal, e1);
  const double ra = size * (0.3 + 0.7 * std::abs(u(rng))),
               rb = size * (0.3 + 0.7 * std::abs(u(rng)));
  std::vector<double> angles(n);
  for (double& a : angles) a = angle(rng);
  std::sort(angles.begin(), angles.end());
  Poly p;
  for (double a : angles) p.push_back(center + e1 * (ra * std::cos(a)) + e2 * (rb * std::sin(a)));
  return p;
}

// The stated bound on |area(front) + area(back) - area| for a convex polygon of n corners:
// (12 n + 20) 2^-53 M^2, M the largest coordinate or plane offset (rounding of the new corners,
// about 2^-51 M each, times the edges next to them, plus the rounding of three Newell normals).
double area_bound(size_t n, double m) { return (12.0 * double(n) + 20.0) * 0x1p-53 * m * m; }

// Every property the split promises, for one polygon and plane; worst_area_error is the largest
// area error seen as a fraction of area_bound.
void check_split(const Poly& poly, const Plane& plane, double tol, double& worst_area_error,
                 int& spanning) {
  Poly front, back;
  const PolygonSide side = split_polygon(poly, plane, tol, front, back);
  ASSERT_EQ(side, classify_polygon(poly, plane, tol));
  if (side != PolygonSide::kSpanning) {
    ASSERT_TRUE(front.empty() && back.empty());
    for (const glm::dvec3& c : poly) {
      const Side s = classify_point(c, plane, tol);
      if (side == PolygonSide::kFront) {
        ASSERT_NE(s, Side::kBack);
      }
      if (side == PolygonSide::kBack) {
        ASSERT_NE(s, Side::kFront);
      }
      if (side >= PolygonSide::kCoplanarSame && side <= PolygonSide::kCoplanarOpposite) {
        ASSERT_EQ(s, Side::kOn);
      }
    }
    return;
  }
  ++spanning;
  ASSERT_GE(front.size(), 3u);
  ASSERT_GE(back.size(), 3u);
  // Sides: nothing beyond the tolerance on the wrong side, something beyond it on the right one.
  double front_max = -INFINITY, back_min = INFINITY;
  for (const glm::dvec3& c : front) {
    ASSERT_GE(plane.distance(c), -tol);
    front_max = std::max(front_max, plane.distance(c));
  }
  for (const glm::dvec3& c : back) {
    ASSERT_LE(plane.distance(c), tol);
    back_min = std::min(back_min, plane.distance(c));
  }
  ASSERT_GT(front_max, tol);
  ASSERT_LT(back_min, -tol);
  // Every input corner is kept: off the plane in its side's part, on the plane in one part or
  // both. Only on-plane and new corners are shared, and a new corner lies on the plane up to
  // rounding.
  for (const glm::dvec3& c : poly) {
    const Side s = classify_point(c, plane, tol);
    const bool in_front = std::find(front.begin(), front.end(), c) != front.end();
    const bool in_back = std::find(back.begin(), back.end(), c) != back.end();
    if (s == Side::kOn) {
      ASSERT_TRUE(in_front || in_back);
    } else {
      ASSERT_EQ(in_front, s == Side::kFront);
      ASSERT_EQ(in_back, s == Side::kBack);
    }
  }
  size_t shared = 0, fresh = 0;
  const double m = std::max(coordinate_magnitude(poly), std::abs(plane.offset));
  for (const glm::dvec3& c : front) {
    const bool original = std::find(poly.begin(), poly.end(), c) != poly.end();
    if (!original) {
      ++fresh;
      ASSERT_LE(std::abs(plane.distance(c)), 1e-14 * m);
    }
    if (std::find(back.begin(), back.end(), c) == back.end()) {
      ASSERT_TRUE(original);
      continue;
    }
    ++shared;
    if (original) {
      ASSERT_EQ(classify_point(c, plane, tol), Side::kOn);
    }
  }
  ASSERT_LE(fresh, 2u);  // a convex polygon crosses the plane twice
  ASSERT_EQ(front.size() + back.size(), poly.size() + shared + fresh);
  // Wound like the input; areas add up.
  const glm::dvec3 n = newell_normal(poly);
  ASSERT_GT(glm::dot(newell_normal(front), n), 0);
  ASSERT_GT(glm::dot(newell_normal(back), n), 0);
  const double error = std::abs(area(front) + area(back) - area(poly));
  worst_area_error = std::max(worst_area_error, error / area_bound(poly.size(), m));
}

TEST(PlaneSplit, RandomPolygonsAndPlanesAreasAddUp) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> corners(3, 16);
  double worst = 0;
  int spanning = 0;
  for (int k = 0; k < 4000; ++k) {
    const double scale = std::pow(10.0, std::uniform_int_distribution<int>(-3, 4)(rng));
    const glm::dvec3 center = glm::dvec3(u(rng), u(rng), u(rng)) * scale * 5.0;
    const Poly poly = random_convex(rng, corners(rng), center, scale);
    const double m = coordinate_magnitude(poly);
    const Plane own = supporting_plane(poly);
    auto plane_through = [](const glm::dvec3& p, glm::dvec3 n) {
      n = glm::normalize(n);
      return Plane{n, -glm::dot(n, p)};
    };
    const glm::dvec3 dir(u(rng), u(rng), u(rng));
    std::vector<Plane> planes = {
        plane_through(center + dir * (0.3 * scale), {u(rng), u(rng), u(rng)}),  // anywhere
        plane_through(poly[0], glm::cross(poly[2] - poly[0], own.normal)),      // corners 0, 2
        plane_through(poly[1], {u(rng), u(rng), u(rng)}),                       // corner 1
    };
    // Nearly coplanar: the polygon's plane tilted by 1e-4 .. 1e-8 radians, through its centroid,
    // so corners fall on both sides, within and beyond the tolerance.
    for (double tilt : {1e-4, 1e-6, 1e-7, 1e-8}) {
      planes.push_back(plane_through(center, own.normal + dir * tilt));
    }
    for (const Plane& plane : planes) {
      const double tol = split_tolerance(plane, m);
      check_split(poly, plane, tol, worst, spanning);
      // Same with a much thinner plane, as a caller with exact double data might use (but still
      // above the rounding of the distances, see kMinPlaneRelativeTolerance).
      check_split(poly, plane, split_tolerance(plane, m, kMinPlaneRelativeTolerance), worst,
                  spanning);
    }
  }
  EXPECT_GT(spanning, 20000);
  EXPECT_LE(worst, 1.0);
  std::printf("[ info ] worst |front + back - area| = %.3g of the stated bound\n", worst);
}

// Two consecutive corners within the tolerance where the polygon crosses a nearly coplanar
// plane: only the one nearer the plane is shared, so one chord divides the polygon and the parts
// do not overlap (sharing both would count the triangle between them twice).
TEST(PlaneSplit, RunOfCornersOnThePlaneSharesOnlyTheNearest) {
  // The square [0, 4]^2 at z = 0 against the plane z = 1e-3 (y - 2), tilted by 1e-3 and
  // front towards y < 2: the corners at y = 1.5 and 2.4 are 5e-4 and 4e-4 off it, inside a
  // tolerance of 1e-3.
  const Poly p{{0, 0, 0}, {4, 0, 0}, {4, 1.5, 0}, {4, 2.4, 0}, {4, 4, 0}, {0, 4, 0}};
  const glm::dvec3 n = glm::normalize(glm::dvec3(0, -1e-3, 1));
  const Plane tilted{n, -glm::dot(n, glm::dvec3(0, 2, 0))};
  ASSERT_EQ(classify_point(p[1], tilted, 1e-3), Side::kFront);
  ASSERT_EQ(classify_point(p[2], tilted, 1e-3), Side::kOn);
  ASSERT_EQ(classify_point(p[3], tilted, 1e-3), Side::kOn);
  ASSERT_EQ(classify_point(p[4], tilted, 1e-3), Side::kBack);
  Poly front, back;
  ASSERT_EQ(split_polygon(p, tilted, 1e-3, front, back), PolygonSide::kSpanning);
  EXPECT_NEAR(area(front) + area(back), 16.0, 1e-12);
  // Corner 3, the nearer, is shared; corner 2 follows the side before the run (front).
  EXPECT_EQ(front, (Poly{p[0], p[1], p[2], p[3], {0, 2, 0}}));
  EXPECT_EQ(back, (Poly{p[3], p[4], p[5], {0, 2, 0}}));
}

// A non-convex polygon cut across both arms of its U: each part is two pieces joined along the
// plane, and the areas still add up.
TEST(PlaneSplit, NonConvexPolygonPartsAreWeaklySimpleWithTheRightArea) {
  const Poly u{{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {2, 3, 0},
               {2, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}};
  const Plane y2{{0, 1, 0}, -2};  // y = 2
  Poly front, back;
  ASSERT_EQ(split_polygon(u, y2, 1e-9, front, back), PolygonSide::kSpanning);
  EXPECT_NEAR(area(front), 2.0, 1e-14);  // the two arm tops, 1 x 1 each
  EXPECT_NEAR(area(back), 5.0, 1e-14);
  EXPECT_EQ(front.size(), 8u);  // 4 arm-top corners and 4 new ones
}

// A closed, consistently wound triangle mesh (a jittered sphere) cut by planes, with one
// tolerance for the whole mesh: every directed edge of every output polygon has its reverse in
// another, so the parts are watertight. Bit-identical new corners on shared edges are what make
// this hold.
TEST(PlaneSplit, ClosedMeshStaysWatertightBecauseNewCornersAreBitIdentical) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 12;
  std::map<std::array<int, 3>, glm::dvec3> vertex;
  auto at = [&](std::array<int, 3> l) {
    auto [it, fresh] = vertex.try_emplace(l);
    if (fresh) {
      const glm::dvec3 p = glm::dvec3(l[0], l[1], l[2]) * (2.0 / n) - 1.0;
      it->second = glm::normalize(p) * (10.0 + 0.5 * u(rng)) + glm::dvec3(100, -40, 7);
    }
    return it->second;
  };
  std::vector<Poly> mesh;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int side : {0, n}) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          std::array<glm::dvec3, 4> q;
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> l;
            l[a] = side, l[b] = i + di[k], l[c] = j + dj[k];
            q[k] = at(l);
          }
          if (side == 0) std::swap(q[1], q[3]);  // outward winding on both sides
          mesh.push_back({q[0], q[1], q[2]});
          mesh.push_back({q[0], q[2], q[3]});
        }
      }
    }
  }
  double magnitude = 0;
  for (const Poly& t : mesh) magnitude = std::max(magnitude, coordinate_magnitude(t));
  using Key = std::array<uint64_t, 6>;
  auto key = [](const glm::dvec3& a, const glm::dvec3& b) {
    return Key{std::bit_cast<uint64_t>(a.x), std::bit_cast<uint64_t>(a.y),
               std::bit_cast<uint64_t>(a.z), std::bit_cast<uint64_t>(b.x),
               std::bit_cast<uint64_t>(b.y), std::bit_cast<uint64_t>(b.z)};
  };
  for (int trial = 0; trial < 20; ++trial) {
    glm::dvec3 normal = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    // Half the planes pass exactly through a mesh vertex and the centre, so corners on the plane
    // occur; the others pass up to 6 from the centre.
    const glm::dvec3 centre(100, -40, 7), v = mesh[trial * 37][0];
    glm::dvec3 through = centre + normal * (1.5 * (trial % 5));
    if (trial % 2) {
      normal = glm::normalize(glm::cross(v - centre, normal));
      through = v;
    }
    const Plane plane{normal, -glm::dot(normal, through)};
    const double tol = split_tolerance(plane, magnitude);
    std::map<Key, int> edges;
    int split = 0;
    Poly front, back;
    auto add = [&](const Poly& p) {
      for (size_t i = 0; i < p.size(); ++i) ++edges[key(p[i], p[(i + 1) % p.size()])];
    };
    for (const Poly& t : mesh) {
      if (split_polygon(t, plane, tol, front, back) == PolygonSide::kSpanning) {
        ++split;
        add(front);
        add(back);
      } else {
        add(t);
      }
    }
    ASSERT_GT(split, 24);  // the plane cuts the sphere
    for (const auto& [k, count] : edges) {
      const Key reverse{k[3], k[4], k[5], k[0], k[1], k[2]};
      auto it = edges.find(reverse);
      ASSERT_TRUE(it != edges.end()) << "an edge without its twin in trial " << trial;
      ASSERT_EQ(it->second, count);
    }
  }
}

}  // namespace
}  // namespace vsd
