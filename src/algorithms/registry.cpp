#include <string>

#include "algorithms/raycast/raycast.hpp"
#include "algorithms/zbuffer/zbuffer.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"

namespace vsd {

namespace {

struct Entry {
  AlgorithmInfo info;
  std::unique_ptr<Algorithm> (*make)();
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = {
      {{"zbuffer",
        "z-buffer: scan conversion with incremental depth, top-left fill rule (Catmull 1974)"},
       make_zbuffer},
      {{"raycast", "ray casting: a BVH (binned SAH) and a watertight triangle test; the reference"},
       make_raycast},
  };
  return list;
}

}  // namespace

const std::vector<AlgorithmInfo>& algorithms() {
  static const std::vector<AlgorithmInfo> infos = [] {
    std::vector<AlgorithmInfo> v;
    for (const Entry& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

std::unique_ptr<Algorithm> make_algorithm(std::string_view name) {
  std::string known;
  for (const Entry& e : entries()) {
    if (e.info.name == name) return e.make();
    known += (known.empty() ? "" : ", ") + e.info.name;
  }
  throw Error("unknown algorithm '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace vsd
