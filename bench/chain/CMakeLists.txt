add_executable(bench_chain serial_arm_bench.cpp)
target_link_libraries(bench_chain PRIVATE aic::chain benchmark::benchmark aic_warnings)
target_include_directories(bench_chain PRIVATE ${PROJECT_SOURCE_DIR}/tests/chain)
# GCC 12 reports a false -Wrestrict inside std::string concatenation at -O3 (GCC bug 105651).
target_compile_options(bench_chain PRIVATE -Wno-restrict)
