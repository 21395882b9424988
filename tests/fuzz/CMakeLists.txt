# libFuzzer targets (AIC_BUILD_FUZZERS, clang, a build tree of their own; scripts/check.sh runs
# them): the scenario loader, the --set overrides, aic-batch's points file and the trace
# readers. Each CTest test fuzz.NAME runs one target for AIC_FUZZ_SECONDS from its seeds and
# fails on a crash, a leak, undefined behaviour, an escaped exception or an input that takes
# longer than AIC_FUZZ_INPUT_TIMEOUT. The inputs it finds are kept in CORPUS_DIR/NAME (reused by
# the next run); a failing input is written to ARTIFACT_DIR as NAME-crash-..., NAME-leak-...
set(AIC_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz.* test runs its target")
set(AIC_FUZZ_INPUT_TIMEOUT 10 CACHE STRING "Seconds one input may take before it is a hang")
set(corpus_dir ${CMAKE_CURRENT_BINARY_DIR}/corpus)
set(artifact_dir ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
set(scratch_dir ${CMAKE_CURRENT_BINARY_DIR}/scratch)  # the targets' files (TMPDIR)
file(MAKE_DIRECTORY ${artifact_dir} ${scratch_dir})

add_library(aic_fuzz_support STATIC fuzz_support.cpp)
target_compile_definitions(aic_fuzz_support PUBLIC AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(aic_fuzz_support PRIVATE aic::io aic_warnings aic_sanitizers)

# Seeds of fuzz_trace_bytes besides the golden traces: small files written at build time.
add_executable(make_trace_seeds make_trace_seeds.cpp ${PROJECT_SOURCE_DIR}/tests/compare/trace_writer.cpp)
target_include_directories(make_trace_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/compare)
target_include_directories(make_trace_seeds SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(make_trace_seeds PRIVATE ${HDF5_CXX_DEFINITIONS})
target_link_libraries(make_trace_seeds PRIVATE ${AIC_HDF5_LIBRARIES} aic_warnings aic_sanitizers)
set(trace_seed_dir ${CMAKE_CURRENT_BINARY_DIR}/trace_seeds)
add_custom_command(OUTPUT ${trace_seed_dir}/rows4.h5
  COMMAND make_trace_seeds ${trace_seed_dir}
  DEPENDS make_trace_seeds
  COMMENT "Writing the small seed traces of fuzz_trace")
add_custom_target(fuzz_trace_seeds DEPENDS ${trace_seed_dir}/rows4.h5)

# fuzz_NAME.cpp, its libraries and its seed folders (read recursively by libFuzzer).
set(fuzz_scenario_libraries aic::io)
set(fuzz_scenario_seeds ${PROJECT_SOURCE_DIR}/configs ${PROJECT_SOURCE_DIR}/tests/e2e/bad
  ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scenario)
set(fuzz_set_libraries aic::io)
set(fuzz_set_seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/set)
set(fuzz_points_libraries aic::runner)
set(fuzz_points_seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/points)
set(fuzz_trace_libraries aic::compare aic::io ${AIC_HDF5_LIBRARIES})
set(fuzz_trace_seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/trace)

add_custom_target(fuzzers)
foreach(name scenario set points trace)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${fuzz_${name}_libraries} aic_fuzz_support
    aic_warnings aic_sanitizers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${name})
  file(MAKE_DIRECTORY ${corpus_dir}/${name})
  add_test(NAME fuzz.${name}
    COMMAND fuzz_${name} -max_total_time=${AIC_FUZZ_SECONDS} -timeout=${AIC_FUZZ_INPUT_TIMEOUT}
            -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${artifact_dir}/${name}-
            ${corpus_dir}/${name} ${fuzz_${name}_seeds})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz
    TIMEOUT 600
    ENVIRONMENT
      "TMPDIR=${scratch_dir};ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endforeach()
target_include_directories(fuzz_trace SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})

# The readers on the raw bytes of a file, by hand only: HDF5 1.10.8's own parser reads corrupt
# files out of bounds within seconds (fuzz_trace_bytes.cpp). Seeds: the small traces written at
# build time and the golden traces, e.g.
#   fuzz_trace_bytes -fork=1 -ignore_crashes=1 -max_total_time=300 CORPUS trace_seeds GOLDEN_DIR
add_executable(fuzz_trace_bytes fuzz_trace_bytes.cpp)
target_link_libraries(fuzz_trace_bytes PRIVATE aic::compare aic::io aic_fuzz_support
  aic_warnings aic_sanitizers)
target_link_options(fuzz_trace_bytes PRIVATE -fsanitize=fuzzer)
add_dependencies(fuzz_trace_bytes fuzz_trace_seeds)
