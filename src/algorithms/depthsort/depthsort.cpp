// Depth sort: the painter's algorithm with the priority tests of Newell, Newell and Sancha.
// This work is based on: M. E. Newell, R. G. Newell, T. L. Sancha, "A Solution to the Hidden
// Surface Problem", Proc. ACM Annual Conference 1972, pp. 443-450.
//
// Per frame (the order depends on the view): the scene's convex fragments (core/fragments) that
// culling keeps are clipped to the near and far planes in world space and projected to pixel
// coordinates. They are sorted by their farthest depth; the farthest remaining fragment P is
// drawn only when it cannot hide any fragment Q whose depth range overlaps its own, which the
// tests decide in order, the first that succeeds deciding: (1) the x extents are disjoint, (2) the
// y extents, (3) P lies wholly behind Q's plane, (4) Q wholly in front of P's plane, (5) the
// projections do not overlap. When all fail and Q lies behind P's plane or P in front of Q's (the
// tests reversed), Q must be drawn first: it goes to the front of the list, marked. A marked
// fragment asked to move again closes a cycle, and one of the pair is split by the other's plane;
// when neither reversed test holds, the two pierce each other and Q is split by P's plane. The
// pieces keep their face and its plane and go back into the list. The painter (raster/painter)
// draws the resulting list back to front with the shared rasteriser.
//
// Only fragments whose screen boxes share a cell of a uniform screen grid with P's are tested one
// by one; the other depth-overlapping ones are counted (an order-statistics tree of the farthest
// depths) as decided by the extents. Everything runs in one deterministic sequence, so the order,
// and with the painter the frame, never depends on the thread count.
#include "algorithms/depthsort/depthsort.hpp"

#include <ext/pb_ds/assoc_container.hpp>
#include <ext/pb_ds/tree_policy.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <tbb/task_arena.h>

#include "core/backface.hpp"
#include "core/face_table.hpp"
#include "core/flat_scene.hpp"
#include "core/fragments.hpp"
#include "core/overlap2d.hpp"
#include "core/plane_split.hpp"
#include "core/polygon2d.hpp"
#include "core/threads.hpp"
#include "explain/pictures.hpp"
#include "output/write_file.hpp"
#include "raster/painter.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

// The plane tests' tolerance, relative to the scene's coordinate magnitude (split_tolerance). The
// splitting default (2^-20, for float corners of faces meant to be planar) is far too coarse for
// ordering: a scene of size 1 placed at 10^6 would see every corner within a unit of every plane
// "on" it, and tests 3 and 4 would pass for fragments that do hide each other. 2^-36 is still
// 2^17 times the rounding of a distance; a neighbour whose shared corner lies a float ulp off a
// non-planar quad's plane is then decided by the projections (they only touch) or split into a
// sliver, never misordered.
constexpr double kRelativeTolerance = 0x1p-36;
// Under an orthographic camera a plane is seen edge-on when its unit normal is this close to
// perpendicular to the viewing direction: its projection has no area to speak of.
constexpr double kEdgeOnCosine = 1e-12;
// Splits allowed per frame: 4 per fragment plus a margin, then cycles and piercings that remain
// are drawn in the order they stand (counted as order_fallbacks).
constexpr uint64_t kSplitsPerFragment = 4, kSplitMargin = 1024;
// A uniform screen grid of at most this many cells finds the candidates whose boxes meet P's.
constexpr double kMaxGridCells = double(1 << 18);
// A cycle none of whose neighbours cut each other is searched for any pair among its first this
// many fragments.
constexpr size_t kCyclePairs = 64;
// The explain trace lists at most this many drawn fragments and events.
constexpr size_t kTraceLines = 2000;

// Where a fragment's corners lie against another's plane, as seen from the eye.
constexpr unsigned kEyeSide = 1, kFarSide = 2;

// What decided that P cannot hide Q, in the order the tests run; kGrid: the screen boxes share
// no grid cell (so an extent test would have succeeded; not tested one by one).
enum Decision : int { kX, kY, kPBehindQ, kQInFrontOfP, kDisjoint, kGrid, kDecisions, kUndecided };

struct Counters {
  uint64_t depth_overlaps = 0;
  std::array<uint64_t, kDecisions> decided{};
  uint64_t reorders = 0, cycles = 0, splits = 0, fallbacks = 0;
};

enum class Action : uint8_t { kDraw, kMove, kCycle, kPierce };
struct Verdict {
  Action action;
  uint32_t q;
};

using Key = std::pair<double, uint32_t>;  // (-farthest depth, fragment): the farthest first
using OrderTree =
    __gnu_pbds::tree<Key, __gnu_pbds::null_type, std::less<Key>, __gnu_pbds::rb_tree_tag,
                     __gnu_pbds::tree_order_statistics_node_update>;

// One frame's depth sort: the fragments, their projections and extents, and the Newell loop.
class Sorter {
 public:
  void begin(const View& view, double magnitude, bool trace) {
    const Camera& cam = view.camera;
    const CameraBasis b = camera_basis(cam);
    eye_ = cam.eye, right_ = b.right, up_ = b.up, forward_ = b.forward;
    perspective_ = cam.projection == Projection::kPerspective;
    width_ = view.width, height_ = view.height;
    near_ = cam.near;
    const double aspect = double(view.width) / view.height;
    const double half_h = perspective_ ? std::tan(glm::radians(cam.fovy) * 0.5) : cam.ortho;
    sx_ = 1.0 / (half_h * aspect), sy_ = 1.0 / half_h;
    const double along = glm::dot(forward_, eye_);
    clip_[0] = {forward_, -(along + cam.near)};  // depth >= near in front
    clip_[1] = {-forward_, along + cam.far};     // depth <= far in front
    for (int i = 0; i < 2; ++i) {
      clip_tol_[i] = split_tolerance(clip_[i], magnitude, kMinPlaneRelativeTolerance);
    }
    magnitude_ = magnitude;
    trace_ = trace;
    frags_.clear();
    proj_.clear();
    box_.clear(), dmin_.clear(), dmax_.clear(), tol_.clear();
    eye_side_.clear(), live_.clear(), marked_.clear(), stamp_.clear();
    parent_.clear(), cut_by_.clear();
    order_.clear(), stack_.clear(), trace_rows_.clear(), events_.clear();
    tree_.clear();
    counts_ = {};
    outside_ = edge_on_ = 0;
    events_total_ = 0;
  }

  // A fragment of the scene, clipped to the near and far planes; left out when nothing of it lies
  // between them or its screen box misses the image.
  void add(int32_t face, const Plane& plane, std::span<const glm::dvec3> corners) {
    clipped_.assign(corners.begin(), corners.end());
    for (int i = 0; i < 2; ++i) {
      const PolygonSide s = split_polygon(clipped_, clip_[i], clip_tol_[i], front_, back_);
      if (s == PolygonSide::kBack) {
        ++outside_;
        return;
      }
      if (s == PolygonSide::kSpanning) clipped_.swap(front_);
    }
    if (!push(face, plane, clipped_, -1, -1)) ++outside_;
  }

  void sort() {
    const size_t n = frags_.size();
    in_ = n;
    split_budget_ = kSplitsPerFragment * n + kSplitMargin;
    setup_grid();
    // A fragment whose plane passes through the eye covers no area; drawn first, it can hide
    // nothing, and no plane test needs the eye's side of its plane.
    for (uint32_t f = 0; f < n; ++f) {
      if (eye_side_[f] == 0) {
        ++edge_on_;
        draw(f, false);
      } else {
        insert(f);
      }
    }
    while (!tree_.empty()) {
      const uint32_t p = stack_.empty() ? tree_.begin()->second : stack_.back();
      const Verdict v = examine(p);
      switch (v.action) {
        case Action::kDraw:
          draw(p, true);
          break;
        case Action::kMove:
          marked_[v.q] = 1;
          stack_.push_back(v.q);
          ++counts_.reorders;
          event("move: fragment " + who(v.q) + " before " + who(p));
          break;
        case Action::kCycle:
          ++counts_.cycles;
          event("cycle: fragment " + who(v.q) + " (moved before) must go before " + who(p));
          if (!break_cycle(p, v.q))
            fallback(p, budget_left() ? "no plane cuts the cycle" : "split budget spent");
          break;
        case Action::kPierce:
          event("pierce: fragments " + who(p) + " and " + who(v.q) + " cross each other's plane");
          if (!split(v.q, p)) fallback(p, "split budget spent");
          break;
      }
    }
  }

  const Fragments& fragments() const { return frags_; }
  const std::vector<uint32_t>& order() const { return order_; }
  const Counters& counts() const { return counts_; }
  size_t fragments_in() const { return in_; }
  size_t outside() const { return outside_; }
  size_t edge_on() const { return edge_on_; }
  double cell_size() const { return cell_; }

  void write_trace(const std::string& path) const {
    std::ostringstream out;
    out << "depth sort (Newell, Newell and Sancha 1972): " << in_ << " fragments in, "
        << order_.size() << " drawn, " << counts_.reorders << " reorders, " << counts_.cycles
        << " cycles, " << counts_.splits << " splits, " << counts_.fallbacks << " order fallbacks\n"
        << "screen grid cells of " << cell_ << " pixels\n\n"
        << "Per drawn fragment, in drawing order (first = drawn first, farthest): its face, where\n"
        << "it comes from, whether it was moved to the front of the list, and how its last pass\n"
        << "decided that it hides none of the fragments whose depth ranges overlap its own:\n"
        << "  x, y      the x / y extents are disjoint (tests 1, 2)\n"
        << "  behind    it lies wholly behind the other's plane (test 3)\n"
        << "  front     the other lies wholly in front of its plane (test 4)\n"
        << "  disjoint  the projections do not overlap (test 5)\n"
        << "  grid      the screen boxes share no grid cell (the extents are disjoint)\n\n";
    char line[200];
    std::snprintf(line, sizeof line, "%8s %9s %8s  %-28s %5s %7s %7s %7s %7s %8s %8s\n", "#",
                  "fragment", "face", "origin", "moved", "x", "y", "behind", "front", "disjoint",
                  "grid");
    out << line;
    for (size_t k = 0; k < trace_rows_.size(); ++k) {
      const TraceRow& r = trace_rows_[k];
      const uint32_t f = order_[k];
      std::string origin = "scene";
      if (!r.tested) {
        origin = "edge-on, drawn first";
      } else if (r.fallback) {
        origin = "fallback: drawn as it stood";
      }
      if (parent_[f] >= 0) {
        origin =
            "piece of " + std::to_string(parent_[f]) + " cut by face " + std::to_string(cut_by_[f]);
      }
      std::snprintf(line, sizeof line, "%8zu %9u %8d  %-28s %5s %7u %7u %7u %7u %8u %8u\n", k, f,
                    frags_.face[f], origin.c_str(), marked_[f] ? "yes" : "no", r.decided[kX],
                    r.decided[kY], r.decided[kPBehindQ], r.decided[kQInFrontOfP],
                    r.decided[kDisjoint], r.decided[kGrid]);
      out << line;
    }
    if (trace_rows_.size() < order_.size()) {
      out << "(only the first " << trace_rows_.size() << " of " << order_.size()
          << " drawn fragments are listed)\n";
    }
    out << "\nReorders, cycles, piercings and splits, in the order they happened:\n";
    for (const std::string& e : events_) out << e << '\n';
    if (events_.size() < events_total_) {
      out << "(only the first " << events_.size() << " of " << events_total_
          << " events are listed)\n";
    }
    const std::string text = out.str();
    write_file(path, text.data(), text.size());
  }

 private:
  struct TraceRow {
    std::array<uint32_t, kDecisions> decided{};
    bool tested = false, fallback = false;
  };

  glm::dvec2 project(const glm::dvec3& p, double& depth) const {
    const glm::dvec3 d = p - eye_;
    depth = glm::dot(d, forward_);
    // Corners within the clip tolerance in front of the near plane divide by near.
    const double s = perspective_ ? 1.0 / std::max(depth, near_) : 1.0;
    return {(0.5 + 0.5 * s * sx_ * glm::dot(d, right_)) * width_,
            (0.5 - 0.5 * s * sy_ * glm::dot(d, up_)) * height_};
  }

  // The side of `plane` the eye is on (+1 front, -1 back), 0 when the eye lies on it.
  int eye_side(const Plane& plane, double tolerance) const {
    if (perspective_) {
      const double d = plane.distance(eye_);
      return d > tolerance ? 1 : (d < -tolerance ? -1 : 0);
    }
    const double c = -glm::dot(plane.normal, forward_);
    return c > kEdgeOnCosine ? 1 : (c < -kEdgeOnCosine ? -1 : 0);
  }

  // Appends a fragment with its projection, screen box and depth range; false (and nothing
  // appended) when its box misses the image or is not finite.
  bool push(int32_t face, const Plane& plane, std::span<const glm::dvec3> corners, int32_t parent,
            int32_t cut_by) {
    pixels_.clear();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const glm::dvec3& c : corners) {
      double d = 0;
      pixels_.push_back(project(c, d));
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
    const Rect box = bounds_of(pixels_);
    const bool finite = std::isfinite(box.min.x) && std::isfinite(box.min.y) &&
                        std::isfinite(box.max.x) && std::isfinite(box.max.y);
    if (!finite || box.max.x < 0 || box.max.y < 0 || box.min.x > width_ || box.min.y > height_) {
      return false;
    }
    frags_.add(face, plane, corners);
    proj_.push_back(pixels_);
    box_.push_back(box);
    dmin_.push_back(lo), dmax_.push_back(hi);
    const double tol = split_tolerance(plane, magnitude_, kRelativeTolerance);
    tol_.push_back(tol);
    eye_side_.push_back(int8_t(eye_side(plane, tol)));
    live_.push_back(1), marked_.push_back(0), stamp_.push_back(0);
    parent_.push_back(parent), cut_by_.push_back(cut_by);
    return true;
  }

  // Cells about as large as the mean fragment's box (which minimises the entries a pass
  // visits), at most kMaxGridCells of them.
  void setup_grid() {
    double sum = 0;
    for (const Rect& b : box_) {
      sum += std::min(b.max.x, double(width_)) - std::max(b.min.x, 0.0) +
             std::min(b.max.y, double(height_)) - std::max(b.min.y, 0.0);
    }
    const double area = double(width_) * height_;
    cell_ = std::max({box_.empty() ? 1.0 : 0.5 * sum / double(box_.size()), 1.0,
                      std::sqrt(area / kMaxGridCells)});
    cols_ = std::max(1, int(std::ceil(width_ / cell_)));
    rows_ = std::max(1, int(std::ceil(height_ / cell_)));
    cells_.resize(size_t(cols_) * rows_);
    for (std::vector<uint32_t>& c : cells_) c.clear();
  }

  int cell_of(double v, int cells) const {
    return int(std::clamp(std::floor(v / cell_), 0.0, double(cells - 1)));
  }

  template <class F>
  void for_each_cell(uint32_t f, F&& visit) {
    const Rect& b = box_[f];
    const int x0 = cell_of(b.min.x, cols_), x1 = cell_of(b.max.x, cols_);
    const int y0 = cell_of(b.min.y, rows_), y1 = cell_of(b.max.y, rows_);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if (!visit(cells_[size_t(y) * cols_ + x])) return;
      }
    }
  }

  void insert(uint32_t f) {
    tree_.insert({-dmax_[f], f});
    for_each_cell(f, [&](std::vector<uint32_t>& c) {
      c.push_back(f);
      return true;
    });
  }

  // Removes a fragment from the list (drawn or split).
  void remove(uint32_t f) {
    live_[f] = 0;
    tree_.erase({-dmax_[f], f});
    if (!stack_.empty() && stack_.back() == f) {
      stack_.pop_back();
    } else if (marked_[f]) {
      stack_.erase(std::find(stack_.begin(), stack_.end(), f));
    }
  }

  void draw(uint32_t f, bool tested) {
    if (tested) remove(f);
    live_[f] = 0;
    order_.push_back(f);
    if (trace_ && trace_rows_.size() < kTraceLines) {
      TraceRow r;
      r.tested = tested;
      if (tested) r.decided = last_;
      trace_rows_.push_back(r);
    }
  }

  void fallback(uint32_t p, const char* why) {
    ++counts_.fallbacks;
    event("fallback: fragment " + who(p) + " drawn as it stands (" + why + ")");
    draw(p, true);
    if (trace_ && trace_rows_.size() == order_.size()) trace_rows_.back().fallback = true;
  }

  // Where the corners of fragment a lie against the plane of fragment b: kEyeSide and / or
  // kFarSide bits (corners within b's tolerance of its plane count as on it).
  unsigned sides(uint32_t a, uint32_t b) const {
    const Plane& plane = frags_.plane[b];
    const double tol = tol_[b];
    const int eye = eye_side_[b];
    unsigned s = 0;
    for (const glm::dvec3& c : frags_.corners(a)) {
      const Side k = classify_point(c, plane, tol);
      if (k == Side::kOn) continue;
      s |= int(k) * eye > 0 ? kEyeSide : kFarSide;
      if (s == (kEyeSide | kFarSide)) break;
    }
    return s;
  }
  bool spans(uint32_t a, uint32_t b) const { return sides(a, b) == (kEyeSide | kFarSide); }

  // The first of Newell's tests that shows P cannot hide Q, or kUndecided; the plane tests'
  // results are kept for the reversed tests.
  Decision decide(uint32_t p, uint32_t q, unsigned& ps, unsigned& qs) const {
    const Rect &a = box_[p], &b = box_[q];
    if (a.max.x <= b.min.x || b.max.x <= a.min.x) return kX;
    if (a.max.y <= b.min.y || b.max.y <= a.min.y) return kY;
    ps = sides(p, q);
    if (!(ps & kEyeSide)) return kPBehindQ;
    qs = sides(q, p);
    if (!(qs & kFarSide)) return kQInFrontOfP;
    if (convex_overlap(proj_[p], proj_[q]) != Overlap::kOverlapping) return kDisjoint;
    return kUndecided;
  }

  // P against every other fragment whose depth range overlaps its own.
  Verdict examine(uint32_t p) {
    if (++now_ == 0) {
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      now_ = 1;
    }
    last_ = {};
    uint64_t seen = 0;
    Verdict verdict{Action::kDraw, p};
    for_each_cell(p, [&](std::vector<uint32_t>& cell) {
      std::erase_if(cell, [&](uint32_t f) { return !live_[f]; });
      for (const uint32_t q : cell) {
        if (q == p || stamp_[q] == now_) continue;
        stamp_[q] = now_;
        if (!(dmax_[q] > dmin_[p])) continue;
        ++seen;
        ++counts_.depth_overlaps;
        unsigned ps = 0, qs = 0;
        const Decision d = decide(p, q, ps, qs);
        if (d != kUndecided) {
          ++counts_.decided[d];
          ++last_[d];
          continue;
        }
        // The reversed tests: Q behind P's plane, or P in front of Q's, so Q must go first.
        if (!(qs & kEyeSide) || !(ps & kFarSide)) {
          verdict = {marked_[q] ? Action::kCycle : Action::kMove, q};
        } else {
          verdict = {Action::kPierce, q};
        }
        return false;
      }
      return true;
    });
    if (verdict.action != Action::kDraw) return verdict;
    const uint64_t overlapping = tree_.order_of_key({-dmin_[p], 0}) - (dmax_[p] > dmin_[p] ? 1 : 0);
    const uint64_t unseen = overlapping - seen;
    counts_.depth_overlaps += unseen;
    counts_.decided[kGrid] += unseen;
    last_[kGrid] += uint32_t(unseen);
    return verdict;
  }

  // Splits fragment f by the plane of fragment g into two pieces that take its place; false when
  // the budget is spent (or the plane does not cut it after all).
  bool budget_left() const { return counts_.splits < split_budget_; }
  bool split(uint32_t f, uint32_t g) {
    if (!budget_left()) return false;
    if (split_polygon(frags_.corners(f), frags_.plane[g], tol_[g], front_, back_) !=
        PolygonSide::kSpanning) {
      return false;
    }
    ++counts_.splits;
    const int32_t face = frags_.face[f];
    const Plane plane = frags_.plane[f];
    remove(f);
    std::string pieces;
    for (const std::vector<glm::dvec3>* piece : {&front_, &back_}) {
      if (!push(face, plane, *piece, int32_t(f), frags_.face[g])) continue;
      const auto id = uint32_t(frags_.size() - 1);
      insert(id);
      pieces += " " + std::to_string(id);
    }
    event("split: fragment " + who(f) + " by the plane of " + who(g) + " into" + pieces);
    return true;
  }

  // Q, marked, must again go before P: a cycle through Q, the fragments moved before it since
  // (the list's front up to Q) and P. Split one of them by another's plane: Q by P's or P by Q's
  // first, then a fragment by the next one's, then any two. The cycle's fragments leave the front
  // unmarked, so their order is found again with the pieces.
  bool break_cycle(uint32_t p, uint32_t q) {
    const auto at = std::find(stack_.begin(), stack_.end(), q);
    cycle_.assign(at, stack_.end());
    for (const uint32_t f : cycle_) marked_[f] = 0;
    stack_.erase(at, stack_.end());
    if (spans(q, p)) return split(q, p);
    if (spans(p, q)) return split(p, q);
    const size_t k = cycle_.size();
    for (size_t i = 0; i < k; ++i) {
      const uint32_t a = cycle_[i], b = cycle_[(i + 1) % k];
      if (spans(a, b)) return split(a, b);
      if (spans(b, a)) return split(b, a);
    }
    for (size_t i = 0; i < std::min(k, kCyclePairs); ++i) {
      for (size_t j = 0; j < std::min(k, kCyclePairs); ++j) {
        if (i != j && spans(cycle_[i], cycle_[j])) return split(cycle_[i], cycle_[j]);
      }
    }
    return false;
  }

  std::string who(uint32_t f) const {
    return std::to_string(f) + " (face " + std::to_string(frags_.face[f]) + ")";
  }
  void event(const std::string& text) {
    ++events_total_;
    if (trace_ && events_.size() < kTraceLines) events_.push_back(text);
  }

  // The view.
  glm::dvec3 eye_, right_, up_, forward_;
  bool perspective_ = true;
  int width_ = 0, height_ = 0;
  double near_ = 0, sx_ = 1, sy_ = 1, magnitude_ = 0;
  std::array<Plane, 2> clip_;
  std::array<double, 2> clip_tol_{};
  // Per fragment.
  Fragments frags_;
  PolygonList2d proj_;
  std::vector<Rect> box_;
  std::vector<double> dmin_, dmax_, tol_;
  std::vector<int8_t> eye_side_;
  std::vector<uint8_t> live_, marked_;
  std::vector<uint32_t> stamp_;
  std::vector<int32_t> parent_, cut_by_;  // the fragment a piece was cut from, and by which face
  // The list: the fragments moved to its front (the last moved first), then the others by
  // farthest depth.
  std::vector<uint32_t> stack_;
  OrderTree tree_;
  std::vector<uint32_t> order_;
  // The screen grid.
  double cell_ = 1;
  int cols_ = 1, rows_ = 1;
  std::vector<std::vector<uint32_t>> cells_;
  uint32_t now_ = 0;
  // Counts and the trace.
  Counters counts_;
  std::array<uint32_t, kDecisions> last_{};
  size_t in_ = 0, outside_ = 0, edge_on_ = 0;
  uint64_t split_budget_ = 0, events_total_ = 0;
  bool trace_ = false;
  std::vector<TraceRow> trace_rows_;
  std::vector<std::string> events_;
  // Scratch.
  std::vector<glm::dvec3> clipped_, front_, back_;
  std::vector<uint32_t> cycle_;
  std::vector<glm::dvec2> pixels_;
};

class DepthSort final : public Algorithm {
 public:
  DepthSort() : Algorithm(depthsort_info()) {}

 private:
  void build_scene(const Scene& scene) override {
    const FlatScene flat = flatten(scene);
    faces_ = face_table(scene, flat);
    fragments_ = convex_fragments(flat, degenerate_);
    magnitude_ = coordinate_magnitude(fragments_);
  }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    const auto start = std::chrono::steady_clock::now();
    size_t culled = 0;
    std::vector<uint8_t> drawn;
    if (options.cull != CullMode::kNone) {
      drawn = cull_faces(faces_, view.camera, options.cull, culled);
    }
    sorter_.begin(view, magnitude_, !options.explain_dir.empty());
    for (size_t i = 0; i < fragments_.size(); ++i) {
      if (!drawn.empty() && !drawn[size_t(fragments_.face[i])]) continue;
      sorter_.add(fragments_.face[i], fragments_.plane[i], fragments_.corners(i));
    }
    sorter_.sort();
    const double sort_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    painter_.set_fragments(sorter_.fragments());
    PaintCounts painted;
    tbb::task_arena& arena = arena_(options.threads);
    arena.execute([&] { painted = painter_.paint(view, sorter_.order(), frame); });
    if (options.vector_output) {
      project_fragments(view, sorter_.fragments(), sorter_.order(), frame.polygons);
    }

    const Counters& c = sorter_.counts();
    const auto in = double(sorter_.fragments_in()), out = double(sorter_.order().size());
    Stats& s = frame.stats;
    s.set("fragments_in", in);
    s.set("fragments_out", out);
    s.set("fragments_per_input", in > 0 ? out / in : 1.0);
    s.set("fragments_outside", double(sorter_.outside()));
    s.set("fragments_edge_on", double(sorter_.edge_on()));
    s.set("faces_culled", double(culled));
    s.set("faces_degenerate", double(degenerate_));
    s.set("depth_overlaps", double(c.depth_overlaps));
    s.set("decided_x_extent", double(c.decided[kX]));
    s.set("decided_y_extent", double(c.decided[kY]));
    s.set("decided_p_behind_q", double(c.decided[kPBehindQ]));
    s.set("decided_q_in_front_of_p", double(c.decided[kQInFrontOfP]));
    s.set("decided_projections_disjoint", double(c.decided[kDisjoint]));
    s.set("decided_screen_grid", double(c.decided[kGrid]));
    s.set("reorders", double(c.reorders));
    s.set("cycles", double(c.cycles));
    s.set("splits", double(c.splits));
    s.set("order_fallbacks", double(c.fallbacks));
    s.set("grid_cell_pixels", sorter_.cell_size());
    s.set("pixels_painted", double(painted.painted));
    s.set("pixels_covered", double(painted.covered));
    s.set("sort_ms", sort_ms);
    if (!options.explain_dir.empty()) explain(options.explain_dir, view, arena);
  }

  // The trace, and the picture of the drawing order: each pixel coloured by the place of its
  // fragment in the list (painted again with the place as the id).
  void explain(const std::string& dir, const View& view, tbb::task_arena& arena) {
    make_explain_folder(dir);
    sorter_.write_trace(dir + "/depthsort_trace.txt");
    Fragments ranked = sorter_.fragments();
    const std::vector<uint32_t>& order = sorter_.order();
    for (size_t k = 0; k < order.size(); ++k) ranked.face[order[k]] = int32_t(k);
    painter_.set_fragments(ranked);
    Frame places;
    arena.execute([&] { painter_.paint(view, order, places); });
    std::vector<uint32_t> counts(places.face.size());
    for (size_t i = 0; i < counts.size(); ++i) counts[i] = uint32_t(places.face[i] + 1);
    write_png(dir + "/drawing_order.png",
              heatmap_picture(
                  view.width, view.height, counts, uint32_t(order.size()),
                  {"depth sort: place in the drawing order (dark: drawn first)",
                   "place of the visible fragment in the list, 1 = drawn first", "0: background"}));
  }

  FaceTable faces_;
  Fragments fragments_;
  size_t degenerate_ = 0;
  double magnitude_ = 0;
  Sorter sorter_;
  Painter painter_;
  ArenaCache arena_;
};

}  // namespace

const AlgorithmInfo& depthsort_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{"depthsort",
                    "depth sort: the painter's algorithm with Newell's tests, reordering and "
                    "splitting cycles and piercings (Newell, Newell and Sancha 1972)",
                    {}};
    i.capabilities.vector_output = true;
    // No per-pixel buffer of its own: the frame's 12 bytes.
    i.capabilities.bytes_per_pixel = 12;
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_depthsort() { return std::make_unique<DepthSort>(); }

}  // namespace vsd
