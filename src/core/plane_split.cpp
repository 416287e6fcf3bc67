#include "core/plane_split.hpp"

#include <algorithm>
#include <cmath>

#include "core/polygon.hpp"

namespace vsd {

Plane supporting_plane(std::span<const glm::dvec3> corners) {
  Plane plane;
  const glm::dvec3 n = newell_normal(corners);
  const double length = glm::length(n);
  plane.normal = length > 0 ? n / length : glm::dvec3(0.0);
  glm::dvec3 centroid(0.0);
  for (const glm::dvec3& c : corners) centroid += c;
  if (!corners.empty()) centroid /= static_cast<double>(corners.size());
  plane.offset = -glm::dot(plane.normal, centroid);
  return plane;
}

double coordinate_magnitude(std::span<const glm::dvec3> corners) {
  double m = 0;
  for (const glm::dvec3& c : corners) {
    m = std::max({m, std::abs(c.x), std::abs(c.y), std::abs(c.z)});
  }
  return m;
}

double split_tolerance(const Plane& plane, double magnitude, double relative) {
  return relative * std::max(magnitude, std::abs(plane.offset));
}

namespace {

Side side_of(double d, double tolerance) {
  if (d > tolerance) return Side::kFront;
  if (d < -tolerance) return Side::kBack;
  return Side::kOn;
}

}  // namespace

Side classify_point(const glm::dvec3& p, const Plane& plane, double tolerance) {
  return side_of(plane.distance(p), tolerance);
}

PolygonSide classify_polygon(std::span<const glm::dvec3> corners, const Plane& plane,
                             double tolerance) {
  bool front = false, back = false;
  for (const glm::dvec3& c : corners) {
    const Side s = classify_point(c, plane, tolerance);
    front |= s == Side::kFront;
    back |= s == Side::kBack;
  }
  if (front && back) return PolygonSide::kSpanning;
  if (front) return PolygonSide::kFront;
  if (back) return PolygonSide::kBack;
  return glm::dot(newell_normal(corners), plane.normal) >= 0 ? PolygonSide::kCoplanarSame
                                                             : PolygonSide::kCoplanarOpposite;
}

PolygonSide split_polygon(std::span<const glm::dvec3> corners, const Plane& plane, double tolerance,
                          std::vector<glm::dvec3>& front, std::vector<glm::dvec3>& back) {
  front.clear();
  back.clear();
  const PolygonSide side = classify_polygon(corners, plane, tolerance);
  if (side != PolygonSide::kSpanning) return side;
  const size_t n = corners.size();
  std::vector<double> d(n);
  std::vector<Side> s(n);
  for (size_t i = 0; i < n; ++i) {
    d[i] = plane.distance(corners[i]);
    s[i] = side_of(d[i], tolerance);
  }
  // Which part each corner goes to: its side's, or for corners on the plane the side of the run
  // of on-plane corners they belong to. Where the polygon passes from one side to the other
  // through such a run, only the corner nearest the plane goes to both parts and the others
  // follow the side before or after it, so that one chord divides the polygon: were all shared,
  // the parts would overlap in a band as wide as tolerance / sin(angle between the planes).
  enum : uint8_t { kToFront = 1, kToBack = 2 };
  std::vector<uint8_t> to(n);
  auto to_side = [](Side x) { return x == Side::kFront ? kToFront : kToBack; };
  size_t start = 0;
  while (s[start] == Side::kOn) ++start;  // spanning: some corner is off the plane
  for (size_t k = 0; k < n; ++k) {
    const size_t i = (start + k) % n;
    if (s[i] != Side::kOn) {
      to[i] = to_side(s[i]);
      continue;
    }
    size_t len = 0;  // the run of on-plane corners from i
    while (s[(i + len) % n] == Side::kOn) ++len;
    const Side before = s[(i + n - 1) % n], after = s[(i + len) % n];
    size_t pivot = 0;
    for (size_t r = 1; r < len; ++r) {
      if (std::abs(d[(i + r) % n]) < std::abs(d[(i + pivot) % n])) pivot = r;
    }
    for (size_t r = 0; r < len; ++r) {
      const size_t c = (i + r) % n;
      if (before == after) {
        to[c] = to_side(before);
      } else {
        to[c] = r < pivot ? to_side(before) : (r > pivot ? to_side(after) : kToFront | kToBack);
      }
    }
    k += len - 1;
  }
  for (size_t i = 0; i < n; ++i) {
    const size_t j = i + 1 == n ? 0 : i + 1;
    if (to[i] & kToFront) front.push_back(corners[i]);
    if (to[i] & kToBack) back.push_back(corners[i]);
    if (s[i] != Side::kOn && s[j] != Side::kOn && s[i] != s[j]) {
      // Always from the front corner towards the back one, so the edge's direction (which a
      // neighbour sharing it sees reversed) cannot change the result.
      const bool i_front = s[i] == Side::kFront;
      const glm::dvec3& f = i_front ? corners[i] : corners[j];
      const glm::dvec3& b = i_front ? corners[j] : corners[i];
      const double df = i_front ? d[i] : d[j], db = i_front ? d[j] : d[i];
      const glm::dvec3 q = f + (b - f) * (df / (df - db));  // df > tol > -tol > db: t in (0, 1)
      front.push_back(q);
      back.push_back(q);
    }
  }
  return side;
}

}  // namespace vsd
