# The batch engine's cost per point beyond the simulation (aic-batch, docs/sweeps.md).
add_executable(bench_runner batch_bench.cpp)
target_link_libraries(bench_runner PRIVATE aic::runner benchmark::benchmark_main aic_warnings)
target_compile_definitions(bench_runner PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The in-process C++ run of Test 1 in memory, which aic.run is measured against (docs/python.md).
add_executable(bench_run_in_memory in_memory_bench.cpp)
target_link_libraries(bench_run_in_memory PRIVATE aic::runner benchmark::benchmark_main
                      aic_warnings)
target_compile_definitions(bench_run_in_memory PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A step of the closed loop on the MuJoCo plant against the closed-form one (docs/mujoco.md).
add_executable(bench_mujoco mujoco_bench.cpp)
target_link_libraries(bench_mujoco PRIVATE aic::runner benchmark::benchmark_main aic_warnings)
target_compile_definitions(bench_mujoco PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Monte Carlo points one at a time against a lockstep group (docs/lockstep.md).
add_executable(bench_lockstep lockstep_bench.cpp)
target_link_libraries(bench_lockstep PRIVATE aic::runner benchmark::benchmark_main aic_warnings)
target_compile_definitions(bench_lockstep PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
