add_executable(bench_core closed_loop_bench.cpp)
target_link_libraries(bench_core PRIVATE aic::core benchmark::benchmark aic_warnings)
