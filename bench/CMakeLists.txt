# Whole-frame benchmarks against peers in the same run (run by `make bench`, never by `make test`).
add_executable(vsd_bench_mesa mesa_bench.cpp)
target_link_libraries(vsd_bench_mesa PRIVATE vsd_references vsd_warnings)

# vsd's ray caster against Embree 3 (which comes through vsd_references) on the same rays.
add_executable(vsd_bench_embree embree_bench.cpp)
target_link_libraries(vsd_bench_embree PRIVATE vsd_references vsd_warnings TBB::tbb)

# The triangulation of one polygon by its number of corners (Google Benchmark; run by hand).
find_package(benchmark REQUIRED)
add_executable(vsd_bench_triangulate triangulate_bench.cpp)
target_include_directories(vsd_bench_triangulate PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(vsd_bench_triangulate PRIVATE vsd_internal vsd_warnings benchmark::benchmark)

# The occlusion-query API's throughput (triangles/s, queries/s) in its two modes.
add_executable(vsd_bench_occlusion occlusion_bench.cpp)
target_link_libraries(vsd_bench_occlusion PRIVATE vsd_internal vsd_warnings nlohmann_json::nlohmann_json)
