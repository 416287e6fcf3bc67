// Scan conversion of a set-up triangle into horizontal spans, one per scan line, walking the edges
// incrementally from line to line. Each edge's boundary x = ceil or floor of (-E_row / (256*ea)) is
// kept as an exact quotient and remainder that step by a constant per scan line (a DDA in
// integers), so no span needs a division and the fill rule holds exactly.
#pragma once

#include <algorithm>
#include <cstdint>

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
  void next() {
    quotient += step_q;
    remainder += step_r;
    if (remainder >= d) remainder -= d, ++quotient;
  }
};

}  // namespace detail

// Calls span(y, x_first, x_last) for every scan line y in [y_begin, y_end) that the triangle
// covers, with the inclusive range of covered pixels.
template <class SpanFn>
inline void for_each_span(const RasterTriangle& t, int y_begin, int y_end, SpanFn&& span) {
  const int y0 = std::max<int>(t.ymin, y_begin), y1 = std::min<int>(t.ymax, y_end - 1);
  if (y0 > y1) return;
  // For edge i on row y: E(x) = D*x + N with D = 256*ea and N = 128*ea + eb*(256*y + 128) + ec.
  // D > 0 bounds x from below by -floor(N / D); D < 0 bounds it from above by floor(N / -D);
  // D = 0 (a horizontal edge) keeps or removes the whole row by the sign of N.
  detail::FloorStepper stepper[3];
  int64_t flat_n[3] = {0, 0, 0};
  int kind[3];  // +1 lower bound, -1 upper bound, 0 horizontal
  for (int i = 0; i < 3; ++i) {
    const int64_t d = t.ea[i] * kSubpixel;
    const int64_t n =
        t.ea[i] * (kSubpixel / 2) + t.eb[i] * (y0 * kSubpixel + kSubpixel / 2) + t.ec[i];
    const int64_t step = t.eb[i] * kSubpixel;
    kind[i] = d > 0 ? 1 : (d < 0 ? -1 : 0);
    if (kind[i] != 0) {
      stepper[i] = detail::FloorStepper(n, d > 0 ? d : -d, step);
    } else {
      flat_n[i] = n;
    }
  }
  for (int y = y0; y <= y1; ++y) {
    int64_t lo = t.xmin, hi = t.xmax;
    for (int i = 0; i < 3; ++i) {
      if (kind[i] > 0) {
        lo = std::max(lo, -stepper[i].quotient);
        stepper[i].next();
      } else if (kind[i] < 0) {
        hi = std::min(hi, stepper[i].quotient);
        stepper[i].next();
      } else {
        if (flat_n[i] < 0) hi = lo - 1;
        flat_n[i] += t.eb[i] * kSubpixel;
      }
    }
    if (lo <= hi) span(y, static_cast<int>(lo), static_cast<int>(hi));
  }
}

}  // namespace vsd
