# Google Benchmark micro benchmarks (make bench).
add_executable(talus_bench bench_main.cpp)
target_link_libraries(talus_bench PRIVATE talus_app benchmark::benchmark)
