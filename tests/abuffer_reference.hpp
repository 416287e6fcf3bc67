// References for anti-aliased colour (the A-buffer's tests and oracles): a picture filtered from
// per-sample linear colours, and the error between two pictures.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "algorithms/abuffer/filter.hpp"
#include "core/face_table.hpp"
#include "core/flat_scene.hpp"
#include "shade/flat.hpp"
#include "vsd/frame.hpp"
#include "vsd/scene.hpp"
#include "vsd/shade.hpp"

namespace vsd::test {

// The flat linear colour of each sample of `ids` (face ids of any grid; -1 background).
inline std::vector<glm::dvec3> sample_colors(const Scene& s, const View& v,
                                             const std::vector<int32_t>& ids) {
  const std::vector<glm::dvec3> color =
      face_linear_colors(face_table(s, flatten(s)), s.materials, s.light, v);
  std::vector<glm::dvec3> out(ids.size());
  for (size_t p = 0; p < out.size(); ++p) {
    out[p] = ids[p] < 0 ? glm::dvec3(s.background) : color[size_t(ids[p])];
  }
  return out;
}

// The w x h picture of `samples` (sx x sy per pixel, rows of w * sx) under the filter, weighted
// by abuffer::filter_weight at each sample's position and normalised over the samples in reach.
inline std::vector<Rgba8> filtered(const std::vector<glm::dvec3>& samples, int w, int h, int sx,
                                   int sy, abuffer::PixelFilter filter) {
  std::vector<Rgba8> out(size_t(w) * h);
  const int reach = filter == abuffer::PixelFilter::kBox ? 0 : 1;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      glm::dvec3 sum(0.0);
      double weight = 0;
      for (int qy = std::max(0, (y - reach) * sy); qy < std::min(h, y + reach + 1) * sy; ++qy) {
        for (int qx = std::max(0, (x - reach) * sx); qx < std::min(w, x + reach + 1) * sx; ++qx) {
          const double u = (qx + 0.5) / sx - (x + 0.5), v = (qy + 0.5) / sy - (y + 0.5);
          const double wt = abuffer::filter_weight(filter, u, v);
          sum += wt * samples[size_t(qy) * size_t(w * sx) + size_t(qx)];
          weight += wt;
        }
      }
      out[size_t(y) * w + x] = encode_srgb(sum / weight);
    }
  }
  return out;
}

// Per channel, the mean absolute difference in 1/255 steps.
inline glm::dvec3 mean_abs_error(const std::vector<Rgba8>& a, const std::vector<Rgba8>& b) {
  glm::dvec3 e(0.0);
  for (size_t p = 0; p < a.size(); ++p) {
    e += glm::abs(glm::dvec3(a[p].r, a[p].g, a[p].b) - glm::dvec3(b[p].r, b[p].g, b[p].b));
  }
  return e / double(a.size());
}

// Prints the error of `ours` against `ref` and expects every channel's within `tolerance` / 255.
inline void expect_colour_close(const std::vector<Rgba8>& ours, const std::vector<Rgba8>& ref,
                                double tolerance, const std::string& what) {
  const glm::dvec3 e = mean_abs_error(ours, ref);
  std::printf("[ colour ] %-44s MAE r %.3f g %.3f b %.3f (of 255)\n", what.c_str(), e.x, e.y, e.z);
  EXPECT_LE(std::max({e.x, e.y, e.z}), tolerance) << what;
}

}  // namespace vsd::test
