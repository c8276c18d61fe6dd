# Google Benchmark programs (Debian libbenchmark-dev). Configure with -DKINEMA_BUILD_BENCHMARKS=ON.
find_package(benchmark REQUIRED)

# Tagged (frame-checked) vs untagged compose/act.
add_executable(bench_frames bench_frames.cpp)
target_link_libraries(bench_frames PRIVATE kinema::kinema kinema_warnings benchmark::benchmark)

# SO(3)/SE(3) operations with and without Jacobians against Eigen baselines (run_lie_bench.py).
add_executable(bench_lie bench_lie.cpp)
target_link_libraries(bench_lie PRIVATE kinema::kinema kinema_warnings benchmark::benchmark)
