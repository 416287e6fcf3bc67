// BSP trees as a visible-surface algorithm: the tree is built once per scene (bsp_tree.hpp); per
// view its traversal gives every fragment in back-to-front order for the eye, and the painter
// (raster/painter) paints them so, with no depth buffer at all. Objects marked dynamic stay out of
// the tree: they are z-buffered into the painted frame (raster/object_pass), so moving them
// (Algorithm::update) rebuilds nothing.
// This work is based on: H. Fuchs, Z. M. Kedem, B. F. Naylor, "On Visible Surface Generation by
// A Priori Tree Structures", SIGGRAPH 1980; B. F. Naylor, "Constructing Good Partitioning
// Trees", Graphics Interface 1993 (the default splitter choice).
#include "algorithms/bsp/bsp.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include <tbb/task_arena.h>

#include "algorithms/bsp/bsp_tree.hpp"
#include "core/fingerprint.hpp"
#include "core/threads.hpp"
#include "explain/legend.hpp"
#include "explain/pictures.hpp"
#include "output/write_file.hpp"
#include "raster/object_pass.hpp"
#include "raster/painter.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

// Levels of the tree drawn in the explain diagram (2^6 - 1 nodes at most: still readable).
constexpr uint32_t kDiagramLevels = 6;

class Bsp final : public Algorithm {
 public:
  Bsp() : Algorithm(bsp_info()) {}

 private:
  void build_scene(const Scene& scene) override {
    static_ = static_fingerprint(scene);
    objects_.set_objects(scene);
    dynamic_objects_ = first_dynamic(scene);
    input_ = convex_fragments(flatten(scene, ObjectSet::kStatic), degenerate_);
    // The splitter is a render option, but the tree belongs to the scene: it is built here with
    // the default splitter (so the build step times it) and rebuilt only when a render asks for
    // another.
    built_with_.clear();
    ensure_tree(info().capabilities.options[0].default_value);
  }

  // Only the dynamic objects are redone while the static ones are those the tree was built from.
  void update_scene(const Scene& scene) override {
    if (static_fingerprint(scene) != static_) return build_scene(scene);
    objects_.set_objects(scene);
    dynamic_objects_ = first_dynamic(scene);
  }

  // The first dynamic mesh object, for the error the vector output gives; -1: none.
  static int64_t first_dynamic(const Scene& scene) {
    for (size_t o = 0; o < scene.objects.size(); ++o) {
      const Object& obj = scene.objects[o];
      if (obj.dynamic && obj.kind == Object::Kind::kMesh) return int64_t(o);
    }
    return -1;
  }

  void ensure_tree(const std::string& splitter) {
    if (splitter == built_with_) return;
    ++builds_;
    tree_.build(input_, splitter == "first"    ? Splitter::kFirst
                        : splitter == "random" ? Splitter::kRandom
                                               : Splitter::kHeuristic);
    painter_.set_fragments(tree_.fragments());
    built_with_ = splitter;
  }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    if (options.vector_output && dynamic_objects_ >= 0) {
      throw Error("bsp: --svg / --visible-polygons need every polygon in the tree, and objects[" +
                  std::to_string(dynamic_objects_) +
                  "] is dynamic (z-buffered apart); drop its \"dynamic\" or use --algo depthsort");
    }
    tbb::task_arena& arena = arena_(options.threads);
    arena.execute([&] { ensure_tree(option(options, "splitter")); });
    const bool front_to_back = option(options, "traversal") == "front-to-back";
    const auto start = std::chrono::steady_clock::now();
    uint64_t culled = 0;
    order_.clear();
    tree_.order(view.camera, !front_to_back, options.cull, order_, culled);
    const double traverse_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    PaintCounts painted;
    const bool explain = !options.explain_dir.empty();
    arena.execute([&] {
      painted = painter_.paint(view, order_, frame, front_to_back, explain ? &winners_ : nullptr);
    });
    ObjectPassCounts objects;
    arena.execute(
        [&] { objects = objects_.draw(view, options.cull, frame, explain ? &winners_ : nullptr); });
    if (options.vector_output) {
      // The display list is back to front whatever the traversal.
      if (front_to_back) std::reverse(order_.begin(), order_.end());
      project_fragments(view, tree_.fragments(), order_, frame.polygons);
    }
    const BspStats& t = tree_.stats();
    Stats& s = frame.stats;
    s.set("fragments_in", double(t.fragments_in));
    s.set("fragments_out", double(t.fragments_out));
    s.set("fragments_per_input",
          t.fragments_in ? double(t.fragments_out) / double(t.fragments_in) : 0.0);
    s.set("splits", double(t.splits));
    s.set("nodes", double(t.nodes));
    s.set("tree_depth", double(t.max_depth));
    s.set("tree_build_ms", t.build_ms);
    s.set("faces_degenerate", double(degenerate_));
    s.set("fragments_culled", double(culled));
    s.set("fragments_drawn", double(order_.size()));
    s.set("traverse_ms", traverse_ms);
    s.set("pixels_painted", double(painted.painted));
    s.set("pixels_covered", double(painted.covered + objects.uncovered));
    s.set("tree_builds", double(builds_));
    s.set("dynamic_triangles", double(objects.triangles));
    s.set("dynamic_faces_culled", double(objects.culled));
    s.set("dynamic_pixels", double(objects.shown));
    if (explain) write_explain(options.explain_dir, view);
  }

  void write_explain(const std::string& dir, const View& view) const {
    make_explain_folder(dir);
    const std::vector<BspNode>& nodes = tree_.nodes();
    std::vector<uint32_t> depth(winners_.size(), 0);
    uint32_t max_depth = 0;
    for (size_t i = 0; i < winners_.size(); ++i) {
      if (winners_[i] < 0) continue;
      depth[i] = nodes[tree_.node_of()[size_t(winners_[i])]].depth + 1;
      max_depth = std::max(max_depth, depth[i]);
    }
    write_png(dir + "/bsp_depth.png",
              heatmap_picture(view.width, view.height, depth, max_depth,
                              {"BSP: tree depth of the node each visible fragment lies on",
                               "1 + depth of the fragment's node (1: the root)",
                               "0: background or a dynamic object"}));

    // Split pieces stand out in a colour per fragment; whole polygons stay grey.
    Frame pic(view.width, view.height);
    pic.color.resize(winners_.size());
    const Rgba8 background{20, 24, 48, 255}, whole{110, 110, 110, 255}, dynamic{70, 150, 230, 255};
    for (size_t i = 0; i < winners_.size(); ++i) {
      const int32_t f = winners_[i];
      if (f == -2) {
        pic.color[i] = dynamic;
      } else if (f < 0) {
        pic.color[i] = background;
      } else if (!tree_.split()[size_t(f)]) {
        pic.color[i] = whole;
      } else {
        const uint32_t h = uint32_t(f) * 2654435761u;
        pic.color[i] = heat_color(0.35 + 0.65 * double(h >> 8) / double(1u << 24));
      }
    }
    Legend legend{std::nullopt,
                  "",
                  {{whole, "a whole polygon"},
                   {heat_color(0.8), "a piece of a split (a colour per piece)"},
                   {background, "background"}}};
    if (!objects_.empty()) {
      legend.swatches.insert(legend.swatches.end() - 1,
                             {dynamic, "a dynamic object (z-buffered, not in the tree)"});
    }
    write_png(dir + "/bsp_splits.png",
              explain_picture(pic,
                              "BSP: " + std::to_string(tree_.stats().splits) + " splits, " +
                                  std::to_string(tree_.stats().fragments_out) + " fragments from " +
                                  std::to_string(tree_.stats().fragments_in),
                              legend));
    write_diagram(dir + "/bsp_tree.svg");
  }

  // The top levels of the tree as a node-link diagram: each node with its face and the fragments
  // on its plane, front children joined in green and back children in red, and the size of what
  // lies below the levels drawn.
  void write_diagram(const std::string& path) const {
    const std::vector<BspNode>& nodes = tree_.nodes();
    std::vector<uint64_t> below(nodes.size(), 0);  // fragments in the subtree
    for (size_t i = nodes.size(); i-- > 0;) {      // children come after their parents
      const BspNode& n = nodes[i];
      below[i] = n.same + n.opposite + (n.front >= 0 ? below[size_t(n.front)] : 0) +
                 (n.back >= 0 ? below[size_t(n.back)] : 0);
    }
    const double width = 1600, level_height = 110, top = 60;
    std::string svg =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
        "width=\"1600\" height=\"" +
        std::to_string(int(top + level_height * kDiagramLevels + 40)) +
        "\" font-family=\"sans-serif\" font-size=\"11\" text-anchor=\"middle\">\n"
        "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        "<text x=\"800\" y=\"24\" font-size=\"16\">BSP tree: " +
        std::to_string(nodes.size()) + " nodes, depth " + std::to_string(tree_.stats().max_depth) +
        ", " + std::to_string(tree_.stats().splits) +
        " splits (top levels; green: front child, red: back child)</text>\n";
    char buf[512];
    // Each node gets the horizontal slot [x0, x1); its children split it in halves.
    struct Item {
      int32_t node;
      double x0, x1;
      uint32_t level;
    };
    std::vector<Item> stack;
    if (!nodes.empty()) stack.push_back({0, 0, width, 0});
    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      const BspNode& n = nodes[size_t(it.node)];
      const double x = (it.x0 + it.x1) / 2, y = top + level_height * it.level + 20;
      const double mid = x;
      for (const auto& [child, front] : {std::pair{n.front, true}, std::pair{n.back, false}}) {
        if (child < 0) continue;
        const double cx0 = front ? it.x0 : mid, cx1 = front ? mid : it.x1;
        const double cx = (cx0 + cx1) / 2, cy = y + level_height;
        const char* color = front ? "#2a9d4a" : "#c0392b";
        if (it.level + 1 < kDiagramLevels) {
          std::snprintf(buf, sizeof buf,
                        "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                        "stroke-width=\"1.5\"/>\n",
                        x, y + 14, cx, cy - 14, color);
          svg += buf;
          stack.push_back({child, cx0, cx1, it.level + 1});
        } else {
          std::snprintf(buf, sizeof buf,
                        "<text x=\"%.1f\" y=\"%.1f\" fill=\"%s\">%s: %llu</text>\n", cx, y + 36,
                        color, front ? "F" : "B",
                        static_cast<unsigned long long>(below[size_t(child)]));
          svg += buf;
        }
      }
      const int32_t face = tree_.fragments().face[n.first];
      std::snprintf(buf, sizeof buf,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"64\" height=\"28\" rx=\"4\" "
                    "fill=\"#eef2f7\" stroke=\"#34495e\"/>\n<text x=\"%.1f\" y=\"%.1f\">face "
                    "%d</text>\n<text x=\"%.1f\" y=\"%.1f\" fill=\"#555\">%u on plane</text>\n",
                    x - 32, y - 14, x, y - 2, int(face), x, y + 10, n.same + n.opposite);
      svg += buf;
    }
    svg += "</svg>\n";
    write_file(path, svg.data(), svg.size());
  }

  uint64_t static_ = 0;  // static_fingerprint of the scene the tree was built from
  ObjectPass objects_;   // the dynamic objects
  int64_t dynamic_objects_ = -1;
  Fragments input_;
  size_t degenerate_ = 0;
  BspTree tree_;
  std::string built_with_;
  uint64_t builds_ = 0;  // trees built by this instance (update() with only dynamic changes: none)
  Painter painter_;
  std::vector<uint32_t> order_;
  std::vector<int32_t> winners_;
  ArenaCache arena_;
};

}  // namespace

const AlgorithmInfo& bsp_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{"bsp",
                    "BSP tree: built once, traversed back to front for each eye and painted "
                    "(Fuchs, Kedem, Naylor 1980)",
                    {}};
    i.capabilities.vector_output = true;
    i.capabilities.options = {
        {"splitter",
         "how each node's splitting polygon is chosen: the first of its list, one at random, or "
         "the best of 16 candidates weighing splits against balance (Naylor 1993)",
         {"heuristic", "first", "random"},
         "heuristic"},
        {"traversal",
         "paint back to front (over what is drawn), or front to back (only where nothing is "
         "drawn yet): the same frame",
         {"back-to-front", "front-to-back"},
         "back-to-front"}};
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_bsp() { return std::make_unique<Bsp>(); }

}  // namespace vsd
