// The float next to a float, as std::nextafter towards an infinity gives it, inline: the library
// call took a tenth of the preparation of a query ray.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>

namespace vsd {

// std::nextafter(x, +infinity): +infinity and NaN stay, a zero of either sign steps to the least
// positive denormal.
inline float next_up(float x) {
  if (!(x < std::numeric_limits<float>::infinity())) return x;
  if (x == 0.0f) return std::numeric_limits<float>::denorm_min();
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  return std::bit_cast<float>(x > 0.0f ? bits + 1 : bits - 1);
}

// std::nextafter(x, -infinity).
inline float next_down(float x) { return -next_up(-x); }

// The smallest float not below x (a bound kept a bound in float).
inline float float_up(double x) {
  const float f = float(x);
  return double(f) < x ? next_up(f) : f;
}

}  // namespace vsd
