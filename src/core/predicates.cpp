#include "core/predicates.hpp"

#include <cmath>
#include <cstdint>

namespace vsd {
namespace {

constexpr double kEpsilon = 0x1p-53;  // half an ulp of 1: the relative rounding error bound
// Shewchuk's ccwerrboundA = (3 + 16 eps) eps, with 16 eps more as room for gradual underflow:
// a product that lands below 2^-1022 is off by up to 2^-1075 absolute, which is far below the
// extra 16 eps^2 detsum as long as detsum >= 2^-900 (the filter's other condition).
constexpr double kFilterBound = (3.0 + 32.0 * kEpsilon) * kEpsilon;

int sign(double v) { return (v > 0) - (v < 0); }

// Shewchuk's Two-Sum and Two-Diff (Theorems 7 and 8): x + y == a + b (resp. a - b) exactly.
void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bvirt = x - a;
  const double avirt = x - bvirt;
  y = (a - avirt) + (b - bvirt);
}

void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bvirt = a - x;
  const double avirt = x + bvirt;
  y = (a - avirt) + (bvirt - b);
}

// Two-Product with a fused multiply-add: x + y == a * b exactly unless y underflows.
void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// Shewchuk's Grow-Expansion (Theorem 10) with zero elimination, in place: e[0..n) is a
// nonoverlapping expansion in increasing magnitude; adds b and returns the new length.
int grow_expansion(double* e, int n, double b) {
  double q = b;
  int k = 0;
  for (int i = 0; i < n; ++i) {
    double h;
    two_sum(q, e[i], q, h);
    if (h != 0) e[k++] = h;  // k <= i: never overwrites a component still to be read
  }
  if (q != 0) e[k++] = q;
  return k;
}

// Inside [2^-485, 2^500] every double is a multiple of 2^-537, so every product of two
// differences' parts is a multiple of 2^-1074 and its rounding error is representable; and
// nothing (at most 16 terms below 2^1003) overflows.
bool expansion_safe(double v) {
  const double m = std::abs(v);
  return m == 0 || (m >= 0x1p-485 && m <= 0x1p500);
}

__extension__ typedef unsigned __int128 U128;

// A two's complement fixed-point number with its lowest bit at 2^-2252, the weight of the lowest
// bit of a product of two doubles (each at least 2^-1074, i.e. a 53-bit integer times
// 2^-1126 after frexp), and room above for 2^2048 plus carries: 68 limbs = 4352 bits.
class ProductAccumulator {
 public:
  void add_product(double x, double y, bool negate) {
    if (x == 0 || y == 0) return;
    int ex, ey;
    const double fx = std::frexp(std::abs(x), &ex), fy = std::frexp(std::abs(y), &ey);
    const uint64_t mx = static_cast<uint64_t>(std::ldexp(fx, 53));
    const uint64_t my = static_cast<uint64_t>(std::ldexp(fy, 53));
    const U128 p = static_cast<U128>(mx) * my;  // exact: 106 bits at most
    const int shift = (ex - 53) + (ey - 53) - kLowestExponent;
    const int k = shift / 64, b = shift % 64;
    const uint64_t lo = static_cast<uint64_t>(p), hi = static_cast<uint64_t>(p >> 64);
    const uint64_t w[3] = {lo << b, b ? (lo >> (64 - b)) | (hi << b) : hi, b ? hi >> (64 - b) : 0};
    if (((x < 0) != (y < 0)) != negate) {
      subtract(k, w);
    } else {
      add(k, w);
    }
  }

  int sign() const {
    if (limb_[kLimbs - 1] >> 63) return -1;
    for (uint64_t l : limb_) {
      if (l != 0) return 1;
    }
    return 0;
  }

 private:
  static constexpr int kLimbs = 68;
  static constexpr int kLowestExponent = -2252;

  void add(int k, const uint64_t (&w)[3]) {
    uint64_t carry = 0;
    for (int i = k; i < kLimbs; ++i) {
      const uint64_t v = i - k < 3 ? w[i - k] : 0;
      if (i - k >= 3 && carry == 0) break;
      const uint64_t s = limb_[i] + v;
      const uint64_t c1 = s < v;
      limb_[i] = s + carry;
      carry = c1 | (limb_[i] < s);
    }
  }

  void subtract(int k, const uint64_t (&w)[3]) {
    uint64_t borrow = 0;
    for (int i = k; i < kLimbs; ++i) {
      const uint64_t v = i - k < 3 ? w[i - k] : 0;
      if (i - k >= 3 && borrow == 0) break;
      const uint64_t d = limb_[i] - v;
      const uint64_t b1 = limb_[i] < v;
      limb_[i] = d - borrow;
      borrow = b1 | (d < borrow);
    }
  }

  uint64_t limb_[kLimbs] = {};
};

int orient2d_slow(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  // Rounding never changes the sign of a difference, so when a product is exactly zero or the
  // two products differ in sign, the determinant's sign is known without any arithmetic.
  const int l = sign(a.x - c.x) * sign(b.y - c.y), r = sign(a.y - c.y) * sign(b.x - c.x);
  if (l == 0) return -r;
  if (r == 0 || l != r) return l;
  const bool safe = expansion_safe(a.x) && expansion_safe(a.y) && expansion_safe(b.x) &&
                    expansion_safe(b.y) && expansion_safe(c.x) && expansion_safe(c.y);
  return safe ? detail::orient2d_expansion(a, b, c) : detail::orient2d_accumulator(a, b, c);
}

}  // namespace

int orient2d(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  const double detleft = (a.x - c.x) * (b.y - c.y);
  const double detright = (a.y - c.y) * (b.x - c.x);
  const double det = detleft - detright;
  const double detsum = std::abs(detleft) + std::abs(detright);
  // Shewchuk's stage A: the rounded determinant is within kFilterBound * detsum of the true one
  // (away from underflow and overflow, hence the range; NaN fails it too).
  if (detsum >= 0x1p-900 && detsum <= 0x1p1000) {
    const double bound = kFilterBound * detsum;
    if (det > bound) return 1;
    if (-det > bound) return -1;
  }
  return orient2d_slow(a, b, c);
}

namespace detail {

int orient2d_expansion(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  // Each difference exactly as a two-component expansion, then the 16 exact partial products of
  // (acx + acxt)(bcy + bcyt) - (acy + acyt)(bcx + bcxt) summed into one expansion, whose largest
  // (last) component has the sign of the whole.
  double acx, acxt, bcx, bcxt, acy, acyt, bcy, bcyt;
  two_diff(a.x, c.x, acx, acxt);
  two_diff(b.x, c.x, bcx, bcxt);
  two_diff(a.y, c.y, acy, acyt);
  two_diff(b.y, c.y, bcy, bcyt);
  const double left[2] = {acx, acxt}, left2[2] = {bcy, bcyt};
  const double right[2] = {-acy, -acyt}, right2[2] = {bcx, bcxt};
  double e[16];
  int n = 0;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      double x, y;
      two_product(left[i], left2[j], x, y);
      n = grow_expansion(e, n, y);
      n = grow_expansion(e, n, x);
      two_product(right[i], right2[j], x, y);
      n = grow_expansion(e, n, y);
      n = grow_expansion(e, n, x);
    }
  }
  return n == 0 ? 0 : sign(e[n - 1]);
}

int orient2d_accumulator(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  // The determinant multiplied out, so that only products of input coordinates appear:
  // ax by - ax cy - cx by - ay bx + ay cx + cy bx (the cx cy terms cancel).
  ProductAccumulator acc;
  acc.add_product(a.x, b.y, false);
  acc.add_product(a.x, c.y, true);
  acc.add_product(c.x, b.y, true);
  acc.add_product(a.y, b.x, true);
  acc.add_product(a.y, c.x, false);
  acc.add_product(c.y, b.x, false);
  return acc.sign();
}

}  // namespace detail
}  // namespace vsd
