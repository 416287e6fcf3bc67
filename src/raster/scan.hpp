// Scan conversion of a set-up triangle into horizontal spans, one per scan line, walking the edges
// incrementally from line to line. Each edge's boundary x = ceil or floor of (-E_row / (256*ea)) is
// kept as an exact quotient and remainder that step by a constant per scan line (a DDA in
// integers), so no span needs a division and the fill rule holds exactly.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>

#include "raster/triangle_setup.hpp"

namespace vsd {

namespace detail {

// floor(n / d) for a numerator that grows by a constant step each scan line; d > 0.
struct FloorStepper {
  int64_t quotient = 0, remainder = 0, d = 1, step_q = 0, step_r = 0;
  FloorStepper() = default;
  FloorStepper(int64_t n, int64_t den, int64_t step) : d(den) {
    quotient = n / d;
    remainder = n % d;
    if (remainder < 0) remainder += d, --quotient;
    step_q = step / d;
    step_r = step % d;
    if (step_r < 0) step_r += d, --step_q;
  }
  void next() {  // branch-free: whether the remainder carries is data, not a pattern
    remainder += step_r;
    const int64_t carry = remainder >= d;
    remainder -= carry * d;
    quotient += step_q + carry;
  }
};

}  // namespace detail

// Calls span(row, first, last) for every row of samples in scan lines [y_begin, y_end) that the
// triangle covers, with the inclusive range of covered samples. Each pixel holds SX x SY samples on
// a regular grid, sample (i, j) of pixel (x, y) at (x + (i + 0.5) / SX, y + (j + 0.5) / SY); rows
// and columns count samples from the image's top-left corner (row = y * SY + j, column =
// x * SX + i). Every sample lies on the 1/256 grid the edge functions are exact on, so the fill
// rule holds for samples as for pixel centres (SX = SY = 1): a sample on a shared edge belongs to
// exactly one of the triangles. The triangle's bounds limit the columns to [SX xmin, SX xmax + SX).
template <int SX, int SY, class SpanFn>
inline void for_each_sample_span(const RasterTriangle& t, int y_begin, int y_end, SpanFn&& span) {
  static_assert(kSubpixel % (2 * SX) == 0 && kSubpixel % (2 * SY) == 0);
  constexpr int64_t kStepX = kSubpixel / SX, kStepY = kSubpixel / SY;
  const int y0 = std::max<int>(t.ymin, y_begin), y1 = std::min<int>(t.ymax, y_end - 1);
  if (y0 > y1) return;
  // For edge i on sample row r: E(c) = D*c + N with D = ea*kStepX and
  // N = ea*kStepX/2 + eb*(kStepY*r + kStepY/2) + ec. D > 0 bounds c from below by
  // -floor(N / D); D < 0 bounds it from above by floor(N / -D); D = 0 (a horizontal edge) keeps
  // or removes the whole row by the sign of N.
  detail::FloorStepper stepper[3];
  int64_t flat_n[3] = {0, 0, 0};
  int kind[3];  // +1 lower bound, -1 upper bound, 0 horizontal
  const int64_t r0 = int64_t(y0) * SY;
  for (int i = 0; i < 3; ++i) {
    const int64_t d = t.ea[i] * kStepX;
    const int64_t n = t.ea[i] * (kStepX / 2) + t.eb[i] * (r0 * kStepY + kStepY / 2) + t.ec[i];
    const int64_t step = t.eb[i] * kStepY;
    kind[i] = d > 0 ? 1 : (d < 0 ? -1 : 0);
    if (kind[i] != 0) {
      stepper[i] = detail::FloorStepper(n, d > 0 ? d : -d, step);
    } else {
      flat_n[i] = n;
    }
  }
  const int64_t c_lo = int64_t(t.xmin) * SX, c_hi = int64_t(t.xmax) * SX + (SX - 1);
  for (int64_t r = r0, r1 = (int64_t(y1) + 1) * SY; r < r1; ++r) {
    int64_t lo = c_lo, hi = c_hi;
    for (int i = 0; i < 3; ++i) {  // selects, not branches: the edges' kinds vary by triangle
      const int64_t q = stepper[i].quotient;
      lo = kind[i] > 0 ? std::max(lo, -q) : lo;
      hi = kind[i] < 0 ? std::min(hi, q) : hi;
      stepper[i].next();
      hi = kind[i] == 0 && flat_n[i] < 0 ? std::numeric_limits<int64_t>::min() : hi;
      flat_n[i] += t.eb[i] * kStepY;
    }
    if (lo <= hi) span(static_cast<int>(r), static_cast<int>(lo), static_cast<int>(hi));
  }
}

// Calls span(y, x_first, x_last) for every scan line y in [y_begin, y_end) that the triangle
// covers, with the inclusive range of covered pixels: one sample per pixel, at its centre.
template <class SpanFn>
inline void for_each_span(const RasterTriangle& t, int y_begin, int y_end, SpanFn&& span) {
  for_each_sample_span<1, 1>(t, y_begin, y_end, std::forward<SpanFn>(span));
}

}  // namespace vsd
