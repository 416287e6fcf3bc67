// Planar 3-D polygons against a plane: which side each corner is on, which side the polygon is on,
// and the two parts of a polygon the plane cuts. Depth sort's plane tests (Newell's tests 2 and 3)
// and its splitting, and BSP trees' construction, are built on these.
//
// Tolerance. A corner is on the plane when its distance from it is at most an absolute
// `tolerance`; split_tolerance derives one from the plane and the coordinates' magnitude M (the
// largest absolute coordinate, coordinate_magnitude): relative * max(M, |offset|), by default
// 2^-20 (about 1e-6) times the magnitude. Why that much: mesh corners are floats, so a face the
// file meant to be planar is planar only to a few float ulps (2^-24 M), and its neighbours' shared
// corners sit that far off its plane; anything thinner would cut such neighbours into slivers. The
// rounding of the distance itself (about 4 * 2^-53 M) is far below it. Use one tolerance for every
// polygon cut by one plane (a magnitude covering them all): then a corner shared by two polygons is
// classified alike in both, and so is every edge they share.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace vsd {

// The points x with dot(normal, x) + offset == 0; the front is where the unit normal points.
struct Plane {
  glm::dvec3 normal{0.0, 0.0, 1.0};
  double offset = 0.0;
  double distance(const glm::dvec3& p) const { return glm::dot(normal, p) + offset; }
};

// The plane of a planar polygon: its Newell normal, normalised (front is the side from which the
// polygon is counter-clockwise), through the corners' centroid. A polygon with no area gives a
// zero normal, which classifies everything as on the plane.
Plane supporting_plane(std::span<const glm::dvec3> corners);

// The largest absolute coordinate of the corners (0 for none).
double coordinate_magnitude(std::span<const glm::dvec3> corners);

inline constexpr double kPlaneRelativeTolerance = 0x1p-20;
// Below this a tolerance drowns in the rounding of the distances and of the new corners (each a
// few 2^-53 M): the guarantees of split_polygon need relative >= kMinPlaneRelativeTolerance.
inline constexpr double kMinPlaneRelativeTolerance = 0x1p-46;

// relative * max(magnitude, |plane.offset|): the absolute on-plane distance for geometry whose
// coordinates are at most `magnitude` in absolute value.
double split_tolerance(const Plane& plane, double magnitude,
                       double relative = kPlaneRelativeTolerance);

enum class Side : int8_t { kBack = -1, kOn = 0, kFront = 1 };

// kOn when |plane.distance(p)| <= tolerance, otherwise the sign of the distance.
Side classify_point(const glm::dvec3& p, const Plane& plane, double tolerance);

enum class PolygonSide : uint8_t {
  kFront,             // no corner behind (some may be on the plane)
  kBack,              // no corner in front
  kCoplanarSame,      // every corner on the plane, facing the way the plane's normal points
  kCoplanarOpposite,  // every corner on the plane, facing the other way
  kSpanning,          // corners both in front and behind
};

// Where a planar polygon lies with respect to the plane. Coplanar facing compares the polygon's
// Newell normal with the plane's: a polygon with no area counts as facing the same way.
PolygonSide classify_polygon(std::span<const glm::dvec3> corners, const Plane& plane,
                             double tolerance);

// Classifies the polygon as classify_polygon does and, when it spans the plane, writes its front
// and back parts (otherwise both are left empty). Both parts keep the input's corner order and
// winding, and corners are never moved. A corner on the plane where the polygon passes from one
// side to the other is kept once in each part; where several consecutive corners are on the plane
// there, only the one nearest to it is shared, and those before it go with the side before, those
// after with the side after (sharing them all would make the parts overlap, in a band as wide as
// tolerance / sin(angle between the planes)); so one chord divides the polygon and the areas add
// up. A new corner is made only on an edge from a corner in front to one behind, computed from
// the front corner towards the back one whatever the edge's direction, so polygons that share
// that edge get bit-identical new corners. No part has a corner more than `tolerance` beyond the
// plane on its wrong side, and each has one more than `tolerance` off the plane on its own side:
// no slivers from corners within the tolerance. A face id or any other tag is the caller's: give
// both parts the input's.
//
// For a convex polygon the parts are convex. A non-convex polygon that the plane cuts more than
// twice gives weakly simple parts: the true pieces of each side joined by zero-width bridges along
// the plane (areas still add up; triangulate first where pieces must be simple).
PolygonSide split_polygon(std::span<const glm::dvec3> corners, const Plane& plane, double tolerance,
                          std::vector<glm::dvec3>& front, std::vector<glm::dvec3>& back);

}  // namespace vsd
