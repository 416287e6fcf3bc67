// Comparing two frames pixel by pixel, for the oracle tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "vsd/frame.hpp"

namespace vsd {

struct Agreement {
  size_t covered = 0;     // pixels where either frame has a face
  size_t same_face = 0;   // covered pixels where both have the same face
  size_t depth_bad = 0;   // same-face pixels whose depths differ by more than the tolerance
  double fraction = 1.0;  // same_face / covered (1 when nothing is covered)
};

// Frames must have the same size. Depths count as equal within depth_rel_tol * max(|a|, |b|).
// With `b_ranges` (per face id, the view-axis depth range of its corners), b's depth is first
// clamped to its face's range: a rasteriser's depth at a pixel centre it covers only through
// snapping extrapolates its plane beyond the face, where vsd's convention keeps it on the face.
inline Agreement compare(const Frame& a, const Frame& b, double depth_rel_tol,
                         const std::vector<std::pair<double, double>>* b_ranges = nullptr) {
  Agreement r;
  for (size_t i = 0; i < a.face.size() && i < b.face.size(); ++i) {
    if (a.face[i] < 0 && b.face[i] < 0) continue;
    ++r.covered;
    if (a.face[i] != b.face[i]) continue;
    ++r.same_face;
    const double da = a.depth[i];
    double db = b.depth[i];
    if (b_ranges != nullptr && size_t(b.face[i]) < b_ranges->size()) {
      db = std::clamp(db, (*b_ranges)[size_t(b.face[i])].first,
                      (*b_ranges)[size_t(b.face[i])].second);
    }
    if (!(std::fabs(da - db) <= depth_rel_tol * std::fmax(std::fabs(da), std::fabs(db)))) {
      ++r.depth_bad;
    }
  }
  if (r.covered > 0) r.fraction = static_cast<double>(r.same_face) / static_cast<double>(r.covered);
  return r;
}

// The same for frames of depth alone (no face ids): covered means a finite depth, and a covered
// pixel agrees (counts in same_face) when both are covered with depths equal within the
// tolerance.
inline Agreement compare_depth(const Frame& a, const Frame& b, double depth_rel_tol) {
  Agreement r;
  for (size_t i = 0; i < a.depth.size() && i < b.depth.size(); ++i) {
    const double da = a.depth[i], db = b.depth[i];
    if (std::isinf(da) && std::isinf(db)) continue;
    ++r.covered;
    const bool same = std::fabs(da - db) <= depth_rel_tol * std::fmax(std::fabs(da), std::fabs(db));
    r.same_face += same;
    r.depth_bad += !same;
  }
  if (r.covered > 0) r.fraction = static_cast<double>(r.same_face) / static_cast<double>(r.covered);
  return r;
}

}  // namespace vsd
