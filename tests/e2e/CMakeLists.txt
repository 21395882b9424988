# End-to-end tests through the built aic-sim and aic-batch binaries (and, in build_errors_test.cpp,
# the runner's checks of a Scenario built in code, which no input of the binaries reaches).

# Preloaded into aic-sim by the I/O-error test: makes pwrite() fail (see the file). Built without
# the sanitizers, which aic-sim brings.
add_library(aic_fail_writes MODULE fail_writes.cpp)
target_link_libraries(aic_fail_writes PRIVATE aic_warnings ${CMAKE_DL_LIBS})
add_executable(e2e_tests aic_sim_cli_test.cpp output_faults_test.cpp paper_claims_test.cpp
  step_size_test.cpp batch_test.cpp digital_test.cpp robust_adaptation_test.cpp
  build_errors_test.cpp spatial_test.cpp mujoco_test.cpp verdict_test.cpp)
target_link_libraries(e2e_tests PRIVATE aic::io aic::runner GTest::gtest_main aic_warnings aic_sanitizers)
target_compile_definitions(e2e_tests PRIVATE
  AIC_SIM="$<TARGET_FILE:aic-sim>"
  AIC_BATCH="$<TARGET_FILE:aic-batch>"
  AIC_COMPARE="$<TARGET_FILE:aic-compare>"
  AIC_FAIL_WRITES="$<TARGET_FILE:aic_fail_writes>"
  AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AIC_BAD_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/bad")
# GCC 12 reports a false -Wrestrict inside std::string concatenation at -O3 (GCC bug 105651).
target_compile_options(e2e_tests PRIVATE -Wno-restrict)
add_dependencies(e2e_tests aic-sim aic-batch aic-compare aic_fail_writes)
gtest_discover_tests(e2e_tests PROPERTIES LABELS e2e TIMEOUT 600 DISCOVERY_TIMEOUT 60)

# runner::run in memory against the trace files of the same runs. Its own binary: it replaces the
# global allocation functions to count calls (tests/core/allocation_counter.hpp).
if(NOT AIC_SANITIZE AND NOT AIC_SANITIZE_THREAD AND NOT AIC_BUILD_FUZZERS)
  add_executable(e2e_in_memory_tests in_memory_run_test.cpp stepped_controller_test.cpp)
  target_link_libraries(e2e_in_memory_tests PRIVATE aic::io aic::runner GTest::gtest_main
                        aic_warnings)
  target_compile_definitions(e2e_in_memory_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(e2e_in_memory_tests PRIVATE -Wno-restrict)
  gtest_discover_tests(e2e_in_memory_tests PROPERTIES LABELS e2e TIMEOUT 300 DISCOVERY_TIMEOUT 60)
endif()

# Validation at every entry of the controller's parameters (control::validate) and the runner's.
add_executable(e2e_validation_tests parameter_validation_test.cpp)
target_link_libraries(e2e_validation_tests PRIVATE aic::io aic::runner GTest::gtest_main
                      aic_warnings aic_sanitizers)
target_compile_definitions(e2e_validation_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(e2e_validation_tests PRIVATE -Wno-restrict)
gtest_discover_tests(e2e_validation_tests PROPERTIES LABELS e2e DISCOVERY_TIMEOUT 60)

# runner::run_lockstep against runner::run, once per instruction set of the lanes (skipped where
# the processor lacks it).
add_executable(e2e_lockstep_tests lockstep_run_test.cpp)
target_link_libraries(e2e_lockstep_tests PRIVATE aic::io aic::runner GTest::gtest_main
                      aic_warnings aic_sanitizers)
target_compile_definitions(e2e_lockstep_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(e2e_lockstep_tests PRIVATE -Wno-restrict)
foreach(isa sse2 avx2 avx512)
  gtest_discover_tests(e2e_lockstep_tests TEST_SUFFIX .${isa}
    PROPERTIES LABELS e2e ENVIRONMENT AIC_LOCKSTEP_ISA=${isa} TIMEOUT 300 DISCOVERY_TIMEOUT 60)
endforeach()
