// Exact 2-D orientation: the sign every other 2-D test in core/ (point in polygon, overlap,
// clipping's side decisions, Warnock's rectangle cases) is built on.
//
// This work is based on: J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast
// Robust Geometric Predicates", Discrete & Computational Geometry 18(3):305-363, 1997 (the
// floating-point filter, Two-Sum, Two-Product and Grow-Expansion). For inputs so large or so
// small that expansion arithmetic would overflow or underflow, a fixed-point accumulator wide
// enough for any product of two doubles (U. Kulisch, "Computer Arithmetic and Validity", 2008)
// finishes the job, so the sign is exact for every finite input.
#pragma once

#include <glm/glm.hpp>

namespace vsd {

// The sign of the determinant (a - c) x (b - c) = (ax - cx)(by - cy) - (ay - cy)(bx - cx):
// +1 when a, b, c turn from +x towards +y (c left of the directed line a -> b in a y-up frame;
// in y-down pixel coordinates that is clockwise on screen), -1 for the other turn, 0 when the
// three points are collinear (or two coincide). Exact for all finite inputs; NaN or infinite
// coordinates give an unspecified sign.
int orient2d(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c);

namespace detail {

// The two exact stages behind orient2d, exposed so the tests can check them against each other.
// orient2d_expansion is exact when every coordinate is 0 or has magnitude in [2^-485, 2^500]
// (then no product error underflows and nothing overflows); orient2d_accumulator is exact for all
// finite inputs.
int orient2d_expansion(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c);
int orient2d_accumulator(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c);

}  // namespace detail
}  // namespace vsd
