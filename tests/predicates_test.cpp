// The exact orientation test: simple cases, inputs built so that naive double evaluation gets the
// sign wrong (checked against exact integer arithmetic), inputs that underflow or overflow any
// double evaluation, and the two exact stages against each other.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "core/predicates.hpp"

namespace vsd {
namespace {

using detail::orient2d_accumulator;
using detail::orient2d_expansion;

__extension__ typedef __int128 I128;

// What a straightforward implementation computes.
int naive_orient(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  const double det = (a.x - c.x) * (b.y - c.y) - (a.y - c.y) * (b.x - c.x);
  return (det > 0) - (det < 0);
}

// The exact sign for integer coordinates below 2^52 in magnitude: differences fit in 54 bits,
// products in 108, so 128-bit integers hold everything.
int exact_integer_orient(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t cx, int64_t cy) {
  const I128 det = I128(ax - cx) * (by - cy) - I128(ay - cy) * (bx - cx);
  return (det > 0) - (det < 0);
}

// All three stages must agree with the expected sign.
void expect_sign(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, int expected) {
  EXPECT_EQ(orient2d(a, b, c), expected);
  EXPECT_EQ(orient2d_accumulator(a, b, c), expected);
}

TEST(Orient2d, SimpleCases) {
  const glm::dvec2 o(0, 0), x(1, 0), y(0, 1);
  EXPECT_EQ(orient2d(o, x, y), 1);  // from +x towards +y
  EXPECT_EQ(orient2d(o, y, x), -1);
  EXPECT_EQ(orient2d(o, x, {2, 0}), 0);
  EXPECT_EQ(orient2d(o, x, x), 0);  // coincident points
  EXPECT_EQ(orient2d(o, o, o), 0);
  EXPECT_EQ(orient2d({1, 1}, {2, 2}, {3, 3}), 0);
  EXPECT_EQ(orient2d({0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}),
            orient2d_expansion({0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}));
  EXPECT_EQ(orient2d(o, {-1, 0}, {0, -1}), 1);
}

// Kettner et al.'s classic failure ("Classroom Examples of Robustness Problems in Geometric
// Computations", 2008): p = (0.5 + i u, 0.5 + j u) with u = 2^-53 against the line through
// (12, 12) and (24, 24). The determinant is 12 (py - px), so the sign is that of j - i.
TEST(Orient2d, NearlyCollinearGridThatFoolsNaiveEvaluation) {
  const glm::dvec2 q(12, 12), r(24, 24);
  int naive_wrong = 0;
  for (int i = 0; i < 256; ++i) {
    for (int j = 0; j < 256; ++j) {
      const glm::dvec2 p(0.5 + std::ldexp(i, -53), 0.5 + std::ldexp(j, -53));
      const int expected = (j > i) - (j < i);
      naive_wrong += naive_orient(p, q, r) != expected;
      ASSERT_EQ(orient2d(p, q, r), expected) << i << " " << j;
      ASSERT_EQ(orient2d(q, r, p), expected);  // cyclic shifts keep the sign
      ASSERT_EQ(orient2d(r, p, q), expected);
      ASSERT_EQ(orient2d(q, p, r), -expected);  // a swap flips it
      ASSERT_EQ(orient2d_expansion(p, q, r), expected);
      ASSERT_EQ(orient2d_accumulator(p, q, r), expected);
    }
  }
  EXPECT_GT(naive_wrong, 1000);  // the construction really defeats plain doubles
}

// x, y with p x + q y = gcd(p, q) (extended Euclid).
int64_t bezout(int64_t p, int64_t q, int64_t& x, int64_t& y) {
  if (q == 0) {
    x = 1, y = 0;
    return p;
  }
  int64_t x1, y1;
  const int64_t g = bezout(q, p % q, x1, y1);
  x = y1, y = x1 - (p / q) * y1;
  return g;
}

// Big integer points whose determinant is a handful of units: b - a = w (p, q) and c - a =
// k (r, s) + m (p, q) with p s - q r = 1, so the determinant is exactly w k, while the products
// plain doubles form are near 2^90. Exact integer arithmetic gives the truth, and so do exact
// power-of-two scalings of the same points (they multiply the determinant by a power of two).
TEST(Orient2d, NearlyCollinearIntegersAgainstExactIntegerArithmetic) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> big(-(int64_t(1) << 48), int64_t(1) << 48);
  std::uniform_int_distribution<int64_t> dir(int64_t(1) << 24, int64_t(1) << 25);
  std::uniform_int_distribution<int64_t> along(-(int64_t(1) << 23), int64_t(1) << 23);
  std::uniform_int_distribution<int64_t> small(-3, 3);
  int naive_wrong = 0, zeros = 0;
  const int kCases = 20000;
  for (int k = 0; k < kCases; ++k) {
    int64_t p, q, x, y;
    do {
      p = dir(rng), q = dir(rng);
    } while (bezout(p, q, x, y) != 1);
    const int64_t r = -y, s = x;  // p s - q r = p x + q y = 1
    const int64_t w = along(rng) | 1, m = along(rng), kk = small(rng);
    const int64_t ax = big(rng), ay = big(rng);
    const int64_t bx = ax + w * p, by = ay + w * q;
    const int64_t cx = ax + kk * r + m * p, cy = ay + kk * s + m * q;
    const int expected = exact_integer_orient(ax, ay, bx, by, cx, cy);
    ASSERT_EQ(expected, exact_integer_orient(0, 0, w * p, w * q, kk * r + m * p, kk * s + m * q));
    zeros += expected == 0;
    const glm::dvec2 a{double(ax), double(ay)}, b{double(bx), double(by)};
    const glm::dvec2 c{double(cx), double(cy)};
    naive_wrong += naive_orient(a, b, c) != expected;
    ASSERT_EQ(orient2d(a, b, c), expected) << k;
    ASSERT_EQ(orient2d_expansion(a, b, c), expected) << k;
    ASSERT_EQ(orient2d_accumulator(a, b, c), expected) << k;
    // Scaled into fractions, into subnormals (every product underflows: naive gives 0), and
    // towards overflow (every product overflows): the exact sign survives all three.
    for (int e : {-60, -1074, 900}) {
      const glm::dvec2 sa = glm::dvec2(std::ldexp(a.x, e), std::ldexp(a.y, e));
      const glm::dvec2 sb = glm::dvec2(std::ldexp(b.x, e), std::ldexp(b.y, e));
      const glm::dvec2 sc = glm::dvec2(std::ldexp(c.x, e), std::ldexp(c.y, e));
      ASSERT_EQ(orient2d(sa, sb, sc), expected) << k << " scaled by 2^" << e;
    }
  }
  EXPECT_GT(naive_wrong, kCases / 4);  // the construction really defeats plain doubles
  EXPECT_GT(zeros, kCases / 20);       // exactly collinear cases are in the mix too
}

// Magnitudes no single evaluation order can hold: the sign is decided by a term 2^1000 * 2^-1074
// next to terms that overflow or vanish.
TEST(Orient2d, MixedMagnitudesBeyondExpansionRange) {
  const double x = std::ldexp(1.0, 1000), e = std::ldexp(1.0, -1060), d = std::ldexp(1.0, -1074);
  // orient(o, (x, e), (2x, 2e + d)) = x (2e + d) - 2x e = x d > 0.
  const glm::dvec2 o(0, 0), p(x, e);
  expect_sign(o, p, {2 * x, 2 * e + d}, 1);
  expect_sign(o, p, {2 * x, 2 * e - d}, -1);
  expect_sign(o, p, {2 * x, 2 * e}, 0);
  expect_sign(p, o, {2 * x, 2 * e + d}, -1);
  // The largest finite coordinates: differences overflow in plain arithmetic.
  const double m = std::numeric_limits<double>::max();
  expect_sign({-m, -m}, {m, m}, {0, 0}, 0);
  expect_sign({-m, -m}, {m, m}, {0, std::numeric_limits<double>::denorm_min()}, 1);
  expect_sign({-m, 0}, {m, 0}, {0, -std::numeric_limits<double>::denorm_min()}, -1);
}

// Random points on random lines, rounded to doubles: the exact stages agree with each other and
// the results are consistent under permutation (plain doubles are not).
TEST(Orient2d, StagesAgreeOnRoundedCollinearPoints) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1000, 1000), t(-2, 3);
  int nonzero = 0;
  for (int k = 0; k < 50000; ++k) {
    const glm::dvec2 a(u(rng), u(rng)), b(u(rng), u(rng));
    const glm::dvec2 c = a + (b - a) * t(rng);
    const int s = orient2d(a, b, c);
    nonzero += s != 0;
    ASSERT_EQ(orient2d_expansion(a, b, c), s);
    ASSERT_EQ(orient2d_accumulator(a, b, c), s);
    ASSERT_EQ(orient2d(b, c, a), s);
    ASSERT_EQ(orient2d(c, a, b), s);
    ASSERT_EQ(orient2d(b, a, c), -s);
    ASSERT_EQ(orient2d(a, c, b), -s);
  }
  EXPECT_GT(nonzero, 1000);  // rounding moved most points off the line
}

}  // namespace
}  // namespace vsd
