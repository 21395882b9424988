add_executable(bench_core closed_loop_bench.cpp yardstick_bench.cpp lockstep_bench.cpp)
target_link_libraries(bench_core PRIVATE aic::core aic::runner benchmark::benchmark aic_warnings)
target_compile_definitions(bench_core PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The dynamic-sized model adaptor of the core tests (tests/core/dynamic_sized.hpp).
target_include_directories(bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)

# The whole-process yardstick: the hand-written Test 1 loop for Test 1's duration, no trace.
add_executable(yardstick_test1_process yardstick_test1_process.cpp)
target_link_libraries(yardstick_test1_process PRIVATE aic_warnings)
