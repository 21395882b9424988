# Tests of the io component: scenario loading (messages compared exactly), the reference in
# docs/scenario.md, and the HDF5 trace writer/reader (read back with the HDF5 C++ API).
add_executable(io_tests
  scenario_test.cpp
  scenario_reference_test.cpp
  physical_arm_test.cpp
  serial_arm_test.cpp
  spatial_scenario_test.cpp
  mujoco_scenario_test.cpp
  dh_arm_test.cpp
  robust_adaptation_scenario_test.cpp
  text_test.cpp
  trace_test.cpp)
target_link_libraries(io_tests PRIVATE aic::io GTest::gtest_main aic_warnings aic_sanitizers
  ${AIC_HDF5_LIBRARIES})
target_include_directories(io_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(io_tests PRIVATE
  AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AIC_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(io_tests PROPERTIES LABELS io DISCOVERY_TIMEOUT 60)
