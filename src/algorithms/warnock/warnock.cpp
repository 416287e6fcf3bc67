// Warnock's area subdivision: an area of the picture is decided at once when it is simple enough,
// and cut into four quadrants when it is not, down to a pixel.
// This work is based on: J. E. Warnock, "A Hidden-Surface Algorithm for Computer Generated
// Half-Tone Pictures", University of Utah TR 4-15, 1969; the polygon bookkeeping after J. F.
// Blinn's triage table (the lecture notes 003: one array partitioned by two indices, only the
// intersectors re-classified on subdivision, by swaps).
//
// Each projected polygon is classified against an area exactly (core/overlap2d's classify_rect):
// disjoint, contained, intersecting or surrounding. An area is decided when it holds no polygon
// (background), one contained or intersecting polygon and no surrounder (that polygon's pixels,
// background around), or a surrounder nearer than every other polygon at the area's four corners
// (depth keys are planes over the picture, so nearer at the corners is nearer throughout). Else it
// is cut in four; a pixel goes to the nearest polygon covering its centre under the fill rule. So
// the picture is exactly the per-pixel nearest polygon, found with one decision per simple area.
#include "algorithms/warnock/warnock.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "core/backface.hpp"
#include "core/face_table.hpp"
#include "core/flat_scene.hpp"
#include "core/fragments.hpp"
#include "core/overlap2d.hpp"
#include "core/polygon2d.hpp"
#include "core/ray_generator.hpp"
#include "core/threads.hpp"
#include "explain/legend.hpp"
#include "explain/pictures.hpp"
#include "raster/painter.hpp"
#include "raster/rasterizer.hpp"
#include "raster/triangle_setup.hpp"
#include "shade/flat.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace vsd {

namespace {

// The rules that decide an area, in the order they are tried (and a pixel's last resort).
enum Rule : uint8_t { kEmpty, kOneInside, kOneSurrounder, kFrontSurrounder, kPixel, kRules };
constexpr const char* kRuleNames[kRules] = {"empty", "one_polygon", "one_surrounder",
                                            "front_surrounder", "pixel"};
constexpr int kMaxLevels = 32;
// Areas this many levels down are handed to their own tasks (with a copy of the triage array).
constexpr int kTaskLevels = 3;

// A projected polygon: its corners in pixel coordinates (y down) and its depth key as a plane over
// the picture, key = a x + b y + c (the reversed key, 1 - window z: larger is nearer).
struct Polygon {
  uint32_t first = 0, count = 0;
  double a = 0, b = 0, c = 0;
  bool reversed = false;  // its corners run the other way from the rasteriser's winding
  bool flat = false;      // no area on the screen
  Rect bounds;            // of its corners
};

struct Counts {
  std::array<uint64_t, kMaxLevels> areas{};  // areas visited per level
  std::array<uint64_t, kRules> decided{};    // areas decided by each rule
  uint64_t reclassified = 0, depth_comparisons = 0;
  void add(const Counts& o) {
    for (int l = 0; l < kMaxLevels; ++l) areas[size_t(l)] += o.areas[size_t(l)];
    for (int r = 0; r < kRules; ++r) decided[size_t(r)] += o.decided[size_t(r)];
    reclassified += o.reclassified, depth_comparisons += o.depth_comparisons;
  }
};

class Subdivision {
 public:
  // With `rules` and `leaves` (explain pictures), each pixel also gets the rule that decided its
  // area and the area's number.
  Subdivision(const PolygonList& list, const std::vector<Polygon>& polys, int width,
              int32_t* winner, uint8_t* rules, uint32_t* leaves)
      : list_(list),
        polys_(polys),
        width_(width),
        winner_(winner),
        rules_(rules),
        leaves_(leaves) {}

  // Area [x0, x1) x [y0, y1) of whole pixels at `level`; in `idx`, [0, s) surround the parent
  // area and [s, e) are the parent's intersectors (the rest are disjoint from it).
  void area(std::vector<uint32_t>& idx, int x0, int y0, int x1, int y1, uint32_t s, uint32_t e,
            int level, Counts& counts, tbb::task_group& tasks, std::mutex& merge, Counts& total) {
    ++counts.areas[size_t(std::min(level, kMaxLevels - 1))];
    // Blinn's triage: only the parent's intersectors are classified again; new surrounders are
    // swapped to the front of their range, new disjoint ones to its back.
    const Rect rect{{double(x0), double(y0)}, {double(x1), double(y1)}};
    uint32_t i = s, j = e;
    for (uint32_t k = s; k < j;) {
      const Polygon& p = polys_[idx[k]];
      ++counts.reclassified;
      switch (classify(p, rect)) {
        case RectRelation::kSurrounding:
          std::swap(idx[k], idx[i]), ++i, ++k;
          break;
        case RectRelation::kDisjoint:
          std::swap(idx[k], idx[--j]);
          break;
        default:
          ++k;
      }
    }
    const uint32_t surrounders = i, inside = j - i;
    if (surrounders == 0 && inside == 0) return fill(x0, y0, x1, y1, -1, kEmpty, counts);
    if (surrounders == 0 && inside == 1) return one_inside(idx[i], x0, y0, x1, y1, counts);
    // A surrounder nearer than every other polygon at the four corners wins the whole area.
    uint32_t front = idx[0];
    const double cx[4] = {double(x0), double(x1), double(x0), double(x1)};
    const double cy[4] = {double(y0), double(y0), double(y1), double(y1)};
    if (surrounders > 0) {
      for (uint32_t k = 1; k < surrounders; ++k) {
        if (nearer(idx[k], front, cx[0], cy[0], counts)) front = idx[k];
      }
      bool wins = true;
      for (uint32_t k = 0; k < j && wins; ++k) {
        if (idx[k] == front) continue;
        for (int c = 0; c < 4 && wins; ++c) wins = nearer(front, idx[k], cx[c], cy[c], counts);
      }
      if (wins) {
        return fill(x0, y0, x1, y1, int32_t(front), j == 1 ? kOneSurrounder : kFrontSurrounder,
                    counts);
      }
    }
    if (x1 - x0 == 1 && y1 - y0 == 1) return pixel(idx, j, surrounders, x0, y0, counts);
    // Four quadrants (two halves where the area is one pixel wide or high).
    const int mx = x1 - x0 > 1 ? (x0 + x1) / 2 : x1, my = y1 - y0 > 1 ? (y0 + y1) / 2 : y1;
    const int xs[3] = {x0, mx, x1}, ys[3] = {y0, my, y1};
    for (int qy = 0; qy < 2; ++qy) {
      for (int qx = 0; qx < 2; ++qx) {
        const int ax0 = xs[qx], ax1 = xs[qx + 1], ay0 = ys[qy], ay1 = ys[qy + 1];
        if (ax0 >= ax1 || ay0 >= ay1) continue;
        if (level + 1 == kTaskLevels) {
          // A task of its own, with a copy of the surrounders and intersectors.
          auto copy = std::make_shared<std::vector<uint32_t>>(idx.begin(), idx.begin() + j);
          tasks.run([=, this, &tasks, &merge, &total] {
            Counts own;
            area(*copy, ax0, ay0, ax1, ay1, surrounders, j, level + 1, own, tasks, merge, total);
            const std::lock_guard lock(merge);
            total.add(own);
          });
        } else {
          area(idx, ax0, ay0, ax1, ay1, surrounders, j, level + 1, counts, tasks, merge, total);
        }
      }
    }
  }

 private:
  // The exact classification, after the two cases the bounds decide alone: bounds outside the
  // open rectangle (disjoint: touching counts as outside) and bounds inside the closed one.
  RectRelation classify(const Polygon& p, const Rect& r) const {
    const Rect& b = p.bounds;
    if (b.max.x <= r.min.x || b.min.x >= r.max.x || b.max.y <= r.min.y || b.min.y >= r.max.y) {
      return RectRelation::kDisjoint;
    }
    if (b.min.x >= r.min.x && b.max.x <= r.max.x && b.min.y >= r.min.y && b.max.y <= r.max.y) {
      const bool equal = b.min == r.min && b.max == r.max;  // could be the rectangle itself
      if (!equal) return p.flat ? RectRelation::kDisjoint : RectRelation::kContained;
    }
    if (p.flat) return RectRelation::kDisjoint;
    return classify_rect_with_area({list_.points.data() + p.first, p.count}, r);
  }

  double key(uint32_t p, double x, double y) const {
    const Polygon& q = polys_[p];
    return q.a * x + q.b * y + q.c;
  }
  // Nearer at (x, y): the larger key, the first drawn on a tie (as the z-buffer keeps it).
  bool nearer(uint32_t p, uint32_t q, double x, double y, Counts& counts) const {
    ++counts.depth_comparisons;
    const double kp = key(p, x, y), kq = key(q, x, y);
    return kp > kq || (kp == kq && p < q);
  }

  // Whether polygon p covers the centre of pixel (x, y) under the fill rule: inside every edge,
  // or on an edge that is a top or a left one (as raster/triangle_setup decides for triangles).
  bool covers(uint32_t p, int x, int y) const {
    const Polygon& q = polys_[p];
    const glm::dvec2* c = list_.points.data() + q.first;
    const double px = x + 0.5, py = y + 0.5;
    for (uint32_t k = 0; k < q.count; ++k) {
      glm::dvec2 a = c[k], b = c[(k + 1) % q.count];
      if (q.reversed) std::swap(a, b);
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double e = dx * (py - a.y) - dy * (px - a.x);
      if (e < 0 || (e == 0 && !(dy < 0 || (dy == 0 && dx > 0)))) return false;
    }
    return true;
  }

  void mark(int x0, int y0, int x1, int y1, Rule rule) {
    if (!rules_) return;
    const uint32_t leaf = next_leaf_++;
    for (int y = y0; y < y1; ++y) {
      std::fill(rules_ + size_t(y) * width_ + x0, rules_ + size_t(y) * width_ + x1, rule);
      std::fill(leaves_ + size_t(y) * width_ + x0, leaves_ + size_t(y) * width_ + x1, leaf);
    }
  }

  void fill(int x0, int y0, int x1, int y1, int32_t who, Rule rule, Counts& counts) {
    ++counts.decided[rule];
    for (int y = y0; y < y1; ++y) {
      std::fill(winner_ + size_t(y) * width_ + x0, winner_ + size_t(y) * width_ + x1, who);
    }
    mark(x0, y0, x1, y1, rule);
  }

  void one_inside(uint32_t p, int x0, int y0, int x1, int y1, Counts& counts) {
    ++counts.decided[kOneInside];
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        winner_[size_t(y) * width_ + x] = covers(p, x, y) ? int32_t(p) : -1;
      }
    }
    mark(x0, y0, x1, y1, kOneInside);
  }

  // The last resort: the nearest of the polygons covering the pixel centre (a surrounder of the
  // pixel covers it; an intersector may not).
  void pixel(const std::vector<uint32_t>& idx, uint32_t j, uint32_t surrounders, int x, int y,
             Counts& counts) {
    ++counts.decided[kPixel];
    int32_t best = -1;
    const double px = x + 0.5, py = y + 0.5;
    for (uint32_t k = 0; k < j; ++k) {
      const uint32_t p = idx[k];
      if (k >= surrounders && !covers(p, x, y)) continue;
      if (best < 0 || nearer(p, uint32_t(best), px, py, counts)) best = int32_t(p);
    }
    winner_[size_t(y) * width_ + x] = best;
    mark(x, y, x + 1, y + 1, kPixel);
  }

  const PolygonList& list_;
  const std::vector<Polygon>& polys_;
  int width_;
  int32_t* winner_;
  uint8_t* rules_;
  uint32_t* leaves_;
  std::atomic<uint32_t> next_leaf_{0};
};

class Warnock final : public Algorithm {
 public:
  Warnock() : Algorithm(warnock_info()) {}

 private:
  void build_scene(const Scene& scene) override {
    // For the anti-aliased colour: what flat shading needs besides the face table.
    materials_ = scene.materials, light_ = scene.light, background_ = scene.background;
    const FlatScene flat = flatten(scene);
    faces_ = face_table(scene, flat);
    fragments_ = convex_fragments(flat, degenerate_);
    planes_.resize(fragments_.size());
    for (size_t f = 0; f < fragments_.size(); ++f) {
      const Plane& p = fragments_.plane[f];
      planes_[f] = {p.normal, -p.offset};
    }
  }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    const int w = view.width, h = view.height;
    frame.reshape(w, h);
    // Back-face culling per face, then every fragment left, clipped and projected.
    std::vector<uint32_t> order;
    size_t culled = 0;
    std::vector<uint8_t> drawn;
    if (options.cull != CullMode::kNone)
      drawn = cull_faces(faces_, view.camera, options.cull, culled);
    for (uint32_t f = 0; f < fragments_.size(); ++f) {
      if (drawn.empty() || drawn[size_t(fragments_.face[f])]) order.push_back(f);
    }
    list_.clear();
    source_.clear();
    project_fragments(view, fragments_, order, list_, &source_);
    // Corners snapped to 1/256 pixel as the rasteriser snaps them (raster/triangle_setup), so a
    // pixel centre on an edge is exactly on it and the fill rule decides it the same way.
    for (glm::dvec2& c : list_.points) {
      c = glm::round(c * double(kSubpixel)) / double(kSubpixel);
    }
    const Viewport vp(view, true);
    polys_.assign(list_.size(), Polygon{});
    prims_.assign(list_.size(), ResolvePrimitive{});
    for (size_t i = 0; i < list_.size(); ++i) polys_[i] = polygon(i, vp);

    const bool explain = !options.explain_dir.empty();
    if (explain) rules_.assign(size_t(w) * h, 0), leaves_.assign(size_t(w) * h, 0);
    Counts total;
    tbb::task_arena& arena = arena_(options.threads);
    const auto subdivide = [&](const PolygonList& list, const std::vector<Polygon>& polys, int sw,
                               int sh, int32_t* winner, bool pictures, Counts& into) {
      arena.execute([&] {
        std::vector<uint32_t> idx(list.size());
        for (uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
        Subdivision sub(list, polys, sw, winner, pictures ? rules_.data() : nullptr,
                        pictures ? leaves_.data() : nullptr);
        tbb::task_group tasks;
        std::mutex merge;
        Counts root;
        sub.area(idx, 0, 0, sw, sh, 0, uint32_t(idx.size()), 0, root, tasks, merge, into);
        tasks.wait();
        into.add(root);
      });
    };
    subdivide(list_, polys_, w, h, frame.face.data(), explain, total);
    const int n = options.samples;
    Counts sub_pixel;
    if (n > 1) {
      // Anti-aliasing: the same subdivision on a grid n times finer, whose "pixel" centres are the
      // n x n samples of each pixel; a pixel's colour is the mean of its samples' linear colours.
      // Corners scaled by the integer n stay on the 1/256 grid, so the fill rule is exact there
      // too; the key planes scale with them.
      PolygonList fine = list_;
      for (glm::dvec2& c : fine.points) c *= double(n);
      std::vector<Polygon> fine_polys = polys_;
      for (Polygon& p : fine_polys) {
        p.a /= n, p.b /= n;
        p.bounds.min *= double(n), p.bounds.max *= double(n);
      }
      std::vector<int32_t> samples(size_t(w) * n * size_t(h) * n);
      subdivide(fine, fine_polys, w * n, h * n, samples.data(), false, sub_pixel);
      const std::vector<glm::dvec3> face_color =
          face_linear_colors(faces_, materials_, light_, view);
      const glm::dvec3 background(background_);
      frame.color.resize(size_t(w) * h);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          glm::dvec3 sum(0.0);
          for (int j = 0; j < n; ++j) {
            const int32_t* row =
                samples.data() + (size_t(y) * n + j) * size_t(w) * n + size_t(x) * n;
            for (int i = 0; i < n; ++i) {
              sum += row[i] < 0 ? background : face_color[size_t(list_.face[size_t(row[i])])];
            }
          }
          frame.color[frame.pixel(x, y)] = encode_srgb(sum / double(n * n));
        }
      }
    }
    // The exact-depth resolve, from each polygon's fragment's world plane.
    std::vector<WorldPlane> planes(list_.size());
    for (size_t i = 0; i < list_.size(); ++i) planes[i] = planes_[source_[i]];
    const RayGenerator rays(view);
    uint64_t covered = 0;
    for (int y = 0; y < h; ++y) {
      int32_t* face = frame.face.data() + frame.pixel(0, y);
      float* depth = frame.depth.data() + frame.pixel(0, y);
      covered += resolve_pixels(row_rays(rays, y), planes, prims_, 0, w, face, face, depth,
                                [&](int x) { depth[x] = std::numeric_limits<float>::infinity(); });
    }

    Stats& s = frame.stats;
    s.set("fragments", double(fragments_.size()));
    s.set("faces_degenerate", double(degenerate_));
    s.set("faces_culled", double(culled));
    s.set("polygons_projected", double(list_.size()));
    uint64_t areas = 0;
    int levels = 0;
    for (int l = 0; l < kMaxLevels; ++l) {
      areas += total.areas[size_t(l)];
      if (total.areas[size_t(l)]) levels = l + 1;
    }
    for (int l = 0; l < levels; ++l) {
      s.set("areas_level_" + std::to_string(l), double(total.areas[size_t(l)]));
    }
    s.set("areas", double(areas));
    s.set("levels", double(levels));
    for (int r = 0; r < kRules; ++r) {
      s.set(std::string("decided_") + kRuleNames[r], double(total.decided[size_t(r)]));
    }
    s.set("polygons_reclassified", double(total.reclassified));
    s.set("depth_comparisons", double(total.depth_comparisons));
    s.set("pixels_covered", double(covered));
    if (n > 1) {
      uint64_t fine_areas = 0;
      for (int l = 0; l < kMaxLevels; ++l) fine_areas += sub_pixel.areas[size_t(l)];
      s.set("subpixel_areas", double(fine_areas));
      s.set("subpixel_samples", double(uint64_t(w) * h * uint64_t(n) * n));
    }
    if (explain) write_explain(options.explain_dir, view, frame);
  }

  // Polygon i of the projected list: its depth key's plane through three of its corners (the
  // first, the farthest from it and the one making the largest triangle with both), its winding.
  Polygon polygon(size_t i, const Viewport& vp) {
    Polygon p;
    p.first = list_.offsets[i];
    p.count = list_.offsets[i + 1] - p.first;
    const glm::dvec2* c = list_.points.data() + p.first;
    const float* d = list_.depth.data() + p.first;
    float lo = d[0], hi = d[0];
    double area = 0;
    uint32_t far = 0;
    for (uint32_t k = 0; k < p.count; ++k) {
      lo = std::min(lo, d[k]), hi = std::max(hi, d[k]);
      const glm::dvec2 a = c[k], b = c[(k + 1) % p.count];
      area += (a.x - c[0].x) * (b.y - c[0].y) - (a.y - c[0].y) * (b.x - c[0].x);
      if (glm::length(c[k] - c[0]) > glm::length(c[far] - c[0])) far = k;
    }
    uint32_t third = 0;
    double best = 0;
    for (uint32_t k = 0; k < p.count; ++k) {
      const glm::dvec2 u = c[far] - c[0], v = c[k] - c[0];
      const double a = std::abs(u.x * v.y - u.y * v.x);
      if (a > best) best = a, third = k;
    }
    p.reversed = area < 0;
    p.bounds = bounds_of({c, p.count});
    p.flat = !has_area({c, p.count});
    prims_[i] = {{lo * (1 - 0x1p-22f), hi * (1 + 0x1p-22f)}, list_.face[i]};
    if (p.flat || best == 0) {  // no area on the screen: a constant key (it covers no centre)
      p.c = vp.depth_key(d[0]);
      return p;
    }
    const glm::dvec3 q0(c[0], vp.depth_key(d[0])), q1(c[far], vp.depth_key(d[far])),
        q2(c[third], vp.depth_key(d[third]));
    const glm::dvec3 n = glm::cross(q1 - q0, q2 - q0);
    p.a = -n.x / n.z, p.b = -n.y / n.z;
    p.c = q0.z - p.a * q0.x - p.b * q0.y;
    return p;
  }

  void write_explain(const std::string& dir, const View& view, const Frame& frame) const {
    make_explain_folder(dir);
    const Rgba8 colors[kRules] = {{20, 24, 48, 255},
                                  {60, 170, 90, 255},
                                  {90, 140, 230, 255},
                                  {230, 140, 40, 255},
                                  {220, 50, 60, 255}};
    Frame pic(view.width, view.height);
    pic.color.resize(rules_.size());
    for (size_t i = 0; i < rules_.size(); ++i) {
      Rgba8 c = colors[rules_[i]];
      if (frame.face[i] >= 0) {  // the picture shows through, a little
        c = {uint8_t(c.r * 3 / 4 + 40), uint8_t(c.g * 3 / 4 + 40), uint8_t(c.b * 3 / 4 + 40), 255};
      }
      pic.color[i] = c;
    }
    // The quadtree: a dark line where two areas meet (not between single pixels).
    const int w = view.width;
    for (int y = 0; y < view.height; ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t p = size_t(y) * w + x;
        const bool left = x > 0 && leaves_[p - 1] != leaves_[p],
                   up = y > 0 && leaves_[p - w] != leaves_[p];
        const bool pixels = rules_[p] == kPixel && ((left && rules_[p - 1] == kPixel) ||
                                                    (up && rules_[p - size_t(w)] == kPixel));
        if ((left || up) && !pixels) pic.color[p] = Rgba8{10, 10, 10, 255};
      }
    }
    const Legend legend{std::nullopt,
                        "each final area outlined and coloured by the rule that decided it",
                        {{colors[kEmpty], "no polygon: background"},
                         {colors[kOneInside], "one polygon inside or crossing"},
                         {colors[kOneSurrounder], "one surrounder alone"},
                         {colors[kFrontSurrounder], "a surrounder in front of all"},
                         {colors[kPixel], "a single pixel: nearest at its centre"}}};
    write_png(dir + "/warnock_quadtree.png",
              explain_picture(pic, "Warnock: the final areas and their rules", legend));
  }

  std::vector<Material> materials_;
  DirectionalLight light_;
  glm::vec3 background_{0.0f};
  FaceTable faces_;
  Fragments fragments_;
  size_t degenerate_ = 0;
  std::vector<WorldPlane> planes_;  // per fragment
  PolygonList list_;                // per frame: the projected fragments
  std::vector<uint32_t> source_;    // per projected polygon: its fragment
  std::vector<Polygon> polys_;
  std::vector<ResolvePrimitive> prims_;  // per projected polygon: its depth range and face id
  std::vector<uint8_t> rules_;
  std::vector<uint32_t> leaves_;
  ArenaCache arena_;
};

}  // namespace

const AlgorithmInfo& warnock_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{"warnock",
                    "Warnock area subdivision: quadrants until each area is simple, Blinn's "
                    "triage table (Warnock 1969)",
                    {}};
    i.capabilities.supersampling = true;
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_warnock() { return std::make_unique<Warnock>(); }

}  // namespace vsd
