// next_up / next_down (core/float_step.hpp) against std::nextafter towards the infinities.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/float_step.hpp"

namespace vsd {
namespace {

TEST(FloatStep, EqualsNextafterTowardsTheInfinities) {
  using L = std::numeric_limits<float>;
  std::vector<float> xs = {
      0.0f,     -0.0f,     L::denorm_min(), -L::denorm_min(), L::min(), -L::min(),
      L::max(), -L::max(), L::infinity(),   -L::infinity(),   1.0f,     -1.0f,
      0.1f,     -3.5e-39f, 1e30f,           L::quiet_NaN()};
  std::mt19937 rng(1);
  for (int i = 0; i < 100000; ++i) xs.push_back(std::bit_cast<float>(uint32_t(rng())));
  for (const float x : xs) {
    const float up = std::nextafter(x, L::infinity()), down = std::nextafter(x, -L::infinity());
    if (std::isnan(x)) {
      EXPECT_TRUE(std::isnan(next_up(x)));
      EXPECT_TRUE(std::isnan(next_down(x)));
      continue;
    }
    EXPECT_EQ(std::bit_cast<uint32_t>(next_up(x)), std::bit_cast<uint32_t>(up)) << x;
    EXPECT_EQ(std::bit_cast<uint32_t>(next_down(x)), std::bit_cast<uint32_t>(down)) << x;
  }
}

}  // namespace
}  // namespace vsd
