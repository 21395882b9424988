add_executable(core_tests
  model_test.cpp
  environment_path_test.cpp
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
  robust_adaptation_test.cpp)
target_link_libraries(core_tests PRIVATE aic::core GTest::gtest_main aic_warnings aic_sanitizers)
gtest_discover_tests(core_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

# Its own binary: it replaces the global allocation functions to count calls. Not built with the
# sanitizers, which replace them too.
if(NOT AIC_SANITIZE)
  add_executable(core_allocation_tests no_allocation_test.cpp)
  target_link_libraries(core_allocation_tests PRIVATE aic::core GTest::gtest_main aic_warnings)
  gtest_discover_tests(core_allocation_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
endif()
