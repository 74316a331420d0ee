# Micro-benchmarks (Google Benchmark). Wired in by the top-level CMakeLists.
add_executable(bench_extract bench_extract.cpp)
target_link_libraries(bench_extract PRIVATE isocut_cut benchmark::benchmark)
