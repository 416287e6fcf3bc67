// Comparing two frames pixel by pixel, for the oracle tests.
#pragma once

#include <cmath>
#include <cstddef>

#include "vsd/frame.hpp"

namespace vsd {

struct Agreement {
  size_t covered = 0;     // pixels where either frame has a face
  size_t same_face = 0;   // covered pixels where both have the same face
  size_t depth_bad = 0;   // same-face pixels whose depths differ by more than the tolerance
  double fraction = 1.0;  // same_face / covered (1 when nothing is covered)
};

// Frames must have the same size. Depths count as equal within depth_rel_tol * max(|a|, |b|).
inline Agreement compare(const Frame& a, const Frame& b, double depth_rel_tol) {
  Agreement r;
  for (size_t i = 0; i < a.face.size() && i < b.face.size(); ++i) {
    if (a.face[i] < 0 && b.face[i] < 0) continue;
    ++r.covered;
    if (a.face[i] != b.face[i]) continue;
    ++r.same_face;
    const double da = a.depth[i], db = b.depth[i];
    if (!(std::fabs(da - db) <= depth_rel_tol * std::fmax(std::fabs(da), std::fabs(db)))) {
      ++r.depth_bad;
    }
  }
  if (r.covered > 0) r.fraction = static_cast<double>(r.same_face) / static_cast<double>(r.covered);
  return r;
}

}  // namespace vsd
