# Micro-benchmarks (Google Benchmark). Wired in by the top-level CMakeLists.
add_executable(bench_extract bench_extract.cpp)
target_link_libraries(bench_extract PRIVATE isocut_cut benchmark::benchmark)

# Traversal and hit-finder kernels (isocut-bench measures whole frames).
add_executable(bench_traverse bench_traverse.cpp)
target_link_libraries(bench_traverse PRIVATE isocut_bench benchmark::benchmark)
add_executable(bench_hits bench_hits.cpp)
target_link_libraries(bench_hits PRIVATE isocut_intersect benchmark::benchmark)

# A whole first-hit frame of CThead, for profiling the cast.
add_executable(bench_cast bench_cast.cpp)
target_link_libraries(bench_cast PRIVATE isocut_bench benchmark::benchmark)
