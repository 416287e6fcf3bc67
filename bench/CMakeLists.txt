# Whole-frame benchmarks against peers in the same run (run by `make bench`, never by `make test`).
add_executable(vsd_bench_mesa mesa_bench.cpp)
target_link_libraries(vsd_bench_mesa PRIVATE vsd_references vsd_warnings)
