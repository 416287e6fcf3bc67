// Depth formats: how a z-buffer stores window z. The comparison and the stored value are what make
// z-fighting appear (or not): float window z wastes its precision near the far plane, 16-bit fixed
// point runs out quickly as near shrinks, and reversed float z keeps relative precision everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "vsd/options.hpp"

namespace vsd {

template <DepthFormat F>
struct DepthTraits;

template <>
struct DepthTraits<DepthFormat::kFloat32> {
  using Stored = float;
  static constexpr bool kReversed = false;
  static constexpr Stored kClear = std::numeric_limits<float>::infinity();
  static Stored encode(double z) { return static_cast<float>(z); }
  static double decode(Stored v) { return v; }  // the depth key a stored value stands for
  static bool closer(Stored a, Stored b) { return a < b; }
};

// encode() takes the depth key the rasteriser interpolates (Viewport::reversed): 1 - window z here.
template <>
struct DepthTraits<DepthFormat::kReversedFloat32> {
  using Stored = float;
  static constexpr bool kReversed = true;
  static constexpr Stored kClear = -std::numeric_limits<float>::infinity();
  static Stored encode(double r) { return static_cast<float>(r); }
  static double decode(Stored v) { return v; }
  static bool closer(Stored a, Stored b) { return a > b; }
};

template <int Bits>
struct UnormTraits {
  using Stored = uint32_t;
  static constexpr bool kReversed = false;
  static constexpr double kMax = double((uint64_t{1} << Bits) - 1);
  static constexpr Stored kClear = static_cast<Stored>(kMax) + 1;
  static Stored encode(double z) {
    const double v = z * kMax + 0.5;
    return v <= 0 ? 0u : (v >= kMax ? static_cast<Stored>(kMax) : static_cast<Stored>(v));
  }
  static double decode(Stored v) { return double(v) / kMax; }
  static bool closer(Stored a, Stored b) { return a < b; }
};

template <>
struct DepthTraits<DepthFormat::kUnorm24> : UnormTraits<24> {};
template <>
struct DepthTraits<DepthFormat::kUnorm16> : UnormTraits<16> {};

}  // namespace vsd
