# The batch engine's cost per point beyond the simulation (aic-batch, docs/sweeps.md).
add_executable(bench_runner batch_bench.cpp)
target_link_libraries(bench_runner PRIVATE aic::runner benchmark::benchmark_main aic_warnings)
target_compile_definitions(bench_runner PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
