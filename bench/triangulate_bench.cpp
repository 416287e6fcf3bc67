// The cost of triangulating one non-convex polygon, by its number of corners: a comb, a star and a
// spiral (tests/geometry_test_util.hpp) as core/triangle_scene triangulates them (3-D, in a tilted
// plane) and as the 2-D code does (core/polygon2d). Run by hand, never by `make test`:
//   build/bin/vsd_bench_triangulate --benchmark_filter=...
#include <benchmark/benchmark.h>

#include <vector>

#include "core/polygon.hpp"
#include "core/polygon2d.hpp"
#include "geometry_test_util.hpp"

namespace vsd {
namespace {

using Shape = test::Poly2 (*)(int);

// Times triangulate_polygon on `corners` (2-D or 3-D), n = the benchmark's argument.
template <class Corner>
void time_triangulation(benchmark::State& state, const std::vector<Corner>& corners) {
  std::vector<glm::uvec3> out;
  for (auto _ : state) {
    out.clear();
    triangulate_polygon(corners, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetComplexityN(state.range(0));
}

void triangulate_3d(benchmark::State& state, Shape shape) {
  std::vector<glm::dvec3> corners;
  for (const glm::dvec2& p : shape(int(state.range(0)))) corners.push_back({p.x, p.y, 0.5 * p.x});
  time_triangulation(state, corners);
}

void triangulate_2d(benchmark::State& state, Shape shape) {
  time_triangulation(state, shape(int(state.range(0))));
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {1000, 2000, 4000, 8000, 100000, 1000000}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK_CAPTURE(triangulate_3d, comb, test::comb)->Apply(sizes);
BENCHMARK_CAPTURE(triangulate_3d, star, test::star)->Apply(sizes);
BENCHMARK_CAPTURE(triangulate_3d, spiral, test::spiral)->Apply(sizes);
BENCHMARK_CAPTURE(triangulate_2d, comb, test::comb)->Apply(sizes);
BENCHMARK_CAPTURE(triangulate_2d, star, test::star)->Apply(sizes);
BENCHMARK_CAPTURE(triangulate_2d, spiral, test::spiral)->Apply(sizes);

}  // namespace
}  // namespace vsd

BENCHMARK_MAIN();
