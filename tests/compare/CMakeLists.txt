# Tests of aic::compare (logic) and of the aic-compare executable (exit status and messages).
# They write their own small aic-trace files with the HDF5 C++ API in a temporary folder.
add_executable(aic_compare_tests
  trace_writer.cpp
  test_cli.cpp
  test_compare.cpp
  test_tolerance.cpp
  test_trace.cpp)
target_include_directories(aic_compare_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(aic_compare_tests PRIVATE ${HDF5_CXX_DEFINITIONS}
  AIC_COMPARE_EXE="$<TARGET_FILE:aic-compare>")
target_link_libraries(aic_compare_tests PRIVATE aic::compare aic::io ${AIC_HDF5_LIBRARIES}
  GTest::gtest_main aic_warnings aic_sanitizers)
add_dependencies(aic_compare_tests aic-compare)
gtest_discover_tests(aic_compare_tests TEST_PREFIX "compare." PROPERTIES LABELS compare DISCOVERY_TIMEOUT 60)
