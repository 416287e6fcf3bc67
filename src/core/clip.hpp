// Homogeneous clipping (Sutherland-Hodgman in clip space): polygons are cut against planes
// dot(plane, v) >= 0 before the perspective divide, so a face crossing the near plane or reaching
// behind the eye keeps exactly its visible part and nothing ever divides by w <= 0.
#pragma once

#include <array>
#include <span>

#include <glm/glm.hpp>

namespace vsd {

// A convex polygon of at most kMaxClipVertices corners (a triangle cut by six planes has at most
// nine).
inline constexpr int kMaxClipVertices = 16;
struct ClipPolygon {
  std::array<glm::dvec4, kMaxClipVertices> v;
  int n = 0;
};

// Cuts `poly` by the half-space dot(plane, v) >= 0. Edges are always cut from the inside corner
// towards the outside one, so two faces sharing an edge get bit-identical new corners.
void clip_polygon(ClipPolygon& poly, const glm::dvec4& plane);

// The six view-volume planes (OpenGL clip space: -w <= x, y, z <= w), with x and y widened by the
// guard-band factors gx, gy >= 1 (clipping there only cuts what lies far outside the image).
std::array<glm::dvec4, 6> view_volume_planes(double gx = 1.0, double gy = 1.0);

// Outcode: bit i set when v is outside plane i.
unsigned outcode(const glm::dvec4& v, std::span<const glm::dvec4> planes);

}  // namespace vsd
