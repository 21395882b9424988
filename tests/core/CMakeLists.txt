add_executable(core_tests
  model_test.cpp
  environment_path_test.cpp
  rk4_test.cpp
  filter_test.cpp
  closed_loop_test.cpp
  lyapunov_test.cpp
  paper_test1_test.cpp)
target_link_libraries(core_tests PRIVATE aic::core GTest::gtest_main aic_warnings aic_sanitizers)
gtest_discover_tests(core_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
