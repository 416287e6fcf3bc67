// The registry: every algorithm vsd has, in a stable order (`vsd algos` lists them so).
#include <string>

#include "algorithms/abuffer/abuffer.hpp"
#include "algorithms/bsp/bsp.hpp"
#include "algorithms/depthsort/depthsort.hpp"
#include "algorithms/hzb/hzb.hpp"
#include "algorithms/raycast/raycast.hpp"
#include "algorithms/scanline/scanline.hpp"
#include "algorithms/warnock/warnock.hpp"
#include "algorithms/zbuffer/zbuffer.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"

namespace vsd {

namespace {

struct Entry {
  const AlgorithmInfo& (*info)();
  std::unique_ptr<Algorithm> (*make)();
};

constexpr Entry kEntries[] = {{zbuffer_info, make_zbuffer}, {hzb_info, make_hzb},
                              {raycast_info, make_raycast}, {depthsort_info, make_depthsort},
                              {bsp_info, make_bsp},         {scanline_info, make_scanline},
                              {warnock_info, make_warnock}, {abuffer_info, make_abuffer}};

}  // namespace

const std::vector<AlgorithmInfo>& algorithms() {
  static const std::vector<AlgorithmInfo> infos = [] {
    std::vector<AlgorithmInfo> v;
    for (const Entry& e : kEntries) v.push_back(e.info());
    return v;
  }();
  return infos;
}

namespace {

const Entry& entry(std::string_view name) {
  std::string known;
  for (const Entry& e : kEntries) {
    if (e.info().name == name) return e;
    known += (known.empty() ? "" : ", ") + e.info().name;
  }
  throw Error("unknown algorithm '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace

const AlgorithmInfo& algorithm_info(std::string_view name) { return entry(name).info(); }

std::unique_ptr<Algorithm> make_algorithm(std::string_view name) { return entry(name).make(); }

}  // namespace vsd
