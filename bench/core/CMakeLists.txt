add_executable(bench_core closed_loop_bench.cpp)
target_link_libraries(bench_core PRIVATE aic::core aic::runner benchmark::benchmark aic_warnings)
target_compile_definitions(bench_core PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
