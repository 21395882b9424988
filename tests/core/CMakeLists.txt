add_executable(core_tests
  model_test.cpp
  environment_path_test.cpp
  environment_path_3d_test.cpp
  rk4_test.cpp
  filter_test.cpp
  closed_loop_test.cpp
  lyapunov_test.cpp
  paper_test1_test.cpp
  summary_test.cpp sampled_loop_test.cpp
  kinematic_discretization_test.cpp
  loop_hooks_test.cpp
  physical_model_test.cpp
  singular_test.cpp
  robust_adaptation_test.cpp
  dynamic_sized_test.cpp
  lockstep_test.cpp)
target_link_libraries(core_tests PRIVATE aic::core GTest::gtest_main aic_warnings aic_sanitizers)
gtest_discover_tests(core_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

# Its own binary: it replaces the global allocation functions to count calls. Not built with the
# sanitizers, which replace them too.
if(NOT AIC_SANITIZE)
  add_executable(core_allocation_tests no_allocation_test.cpp)
  target_link_libraries(core_allocation_tests PRIVATE aic::core aic::chain GTest::gtest_main
    aic_warnings)
  target_compile_definitions(core_allocation_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(core_allocation_tests PRIVATE -Wno-restrict)
  gtest_discover_tests(core_allocation_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
endif()

# The shipped paper scenarios, simulation/paper_tests.hpp and the benchmark's yardstick hold the
# same values. Its own binary: it loads the scenarios through aic::runner (YAML and HDF5).
add_executable(core_paper_parameters_tests paper_parameters_test.cpp)
target_link_libraries(core_paper_parameters_tests PRIVATE aic::runner aic::core GTest::gtest_main
  aic_warnings aic_sanitizers)
target_include_directories(core_paper_parameters_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench/core)
target_compile_definitions(core_paper_parameters_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(core_paper_parameters_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

# The closed loop in space on the PUMA 560's first three joints (aic::chain reads its URDF).
add_executable(core_spatial_tests closed_loop_3d_test.cpp)
target_link_libraries(core_spatial_tests PRIVATE aic::core aic::chain GTest::gtest_main aic_warnings
  aic_sanitizers)
target_compile_definitions(core_spatial_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(core_spatial_tests PRIVATE -Wno-restrict)
gtest_discover_tests(core_spatial_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

# The lanes' objects compiled for AVX2 and AVX-512 share no function with the rest of the
# program (lockstep_isolation.cmake). Instrumented builds compile them for the baseline
# (lib/runner/CMakeLists.txt) and have no such objects to check.
if(NOT AIC_SANITIZE AND NOT AIC_SANITIZE_THREAD)
  add_test(NAME core.lockstep_objects_define_only_their_own_symbols
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
            "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:aic_runner_lanes>,|>"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_isolation.cmake)
  set_tests_properties(core.lockstep_objects_define_only_their_own_symbols PROPERTIES
                       LABELS core)
endif()
