add_executable(bench_chain serial_arm_bench.cpp)
target_link_libraries(bench_chain PRIVATE aic::chain benchmark::benchmark aic_warnings)
target_include_directories(bench_chain PRIVATE ${PROJECT_SOURCE_DIR}/tests/chain)
# GCC 12 reports a false -Wrestrict inside std::string concatenation at -O3 (GCC bug 105651).
target_compile_options(bench_chain PRIVATE -Wno-restrict)

# One closed-loop RK4 step of the generic serial arm against planar2r, from the shipped scenarios.
add_executable(bench_chain_loop closed_loop_step_bench.cpp)
target_link_libraries(bench_chain_loop PRIVATE aic::runner benchmark::benchmark aic_warnings)
target_compile_definitions(bench_chain_loop PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
