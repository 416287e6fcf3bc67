// The A-buffer's sub-pixel coverage masks (Carpenter 1984): 8 x 4 samples per pixel, one bit each,
// bit 8 j + i for the sample in column i (left to right) of row j (top to bottom), at
// (x + (i + 0.5) / 8, y + (j + 0.5) / 4) in pixel (x, y).
//
// A polygon's mask is built from its edges' masks combined with XOR: an edge's mask has ones on and
// to the right of the edge on the sample rows the edge passes through, so XOR-ing the masks of a
// row's left and right edges leaves exactly the samples between them (notes 003, "Computing the bit
// mask"). Here a row's edges are where the rasteriser's exact edge functions put its first and
// last covered sample (raster/scan.hpp's for_each_sample_span), so two triangles sharing an edge
// never both cover, nor both miss, a sample.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

namespace vsd::abuffer {

using Mask = uint32_t;
inline constexpr int kMaskColumns = 8, kMaskRows = 4, kMaskSamples = kMaskColumns * kMaskRows;
inline constexpr Mask kFullMask = ~Mask{0};

// One row of an edge's mask in a pixel: ones from column c (0..8, clamped) to the right edge.
inline constexpr uint32_t edge_row_mask(int c) {
  return (0xFFu << std::clamp(c, 0, kMaskColumns)) & 0xFFu;
}

// The row of pixel x's mask covered by the samples [first, last] of a sample row (columns counted
// from the image's left edge, 8 per pixel; first > last for none): the XOR of the edge masks of
// the span's left edge, before sample `first`, and its right edge, after sample `last`.
inline constexpr uint32_t span_row_mask(int first, int last, int x) {
  const int base = x * kMaskColumns;
  return first > last ? 0u : edge_row_mask(first - base) ^ edge_row_mask(last + 1 - base);
}

// A sample's offset from the pixel centre, in pixels.
inline constexpr float sample_dx(int i) { return (float(i) + 0.5f) / kMaskColumns - 0.5f; }
inline constexpr float sample_dy(int j) { return (float(j) + 0.5f) / kMaskRows - 0.5f; }

// The samples where c + dx * (sample's x offset) + dy * (its y offset) > 0: where one plane is
// nearer than another when (c, dx, dy) is their difference at the pixel centre and its steps.
inline Mask positive_mask(float c, float dx, float dy) {
  Mask m = 0;
  for (int j = 0; j < kMaskRows; ++j) {
    const float row = c + dy * sample_dy(j);
    for (int i = 0; i < kMaskColumns; ++i) {
      if (row + dx * sample_dx(i) > 0.0f) m |= Mask{1} << (j * kMaskColumns + i);
    }
  }
  return m;
}

inline int coverage(Mask m) { return std::popcount(m); }

}  // namespace vsd::abuffer
