# Tests of the chain readers (URDF, DH table), held against KDL (Debian's liborocos-kdl-dev),
# an independent implementation of the kinematics and of Newton–Euler inverse dynamics.
find_package(orocos_kdl REQUIRED)
add_executable(chain_tests urdf_test.cpp dh_test.cpp)
target_link_libraries(chain_tests PRIVATE aic::chain aic::model ${orocos_kdl_LIBRARIES} GTest::gtest_main
  aic_warnings aic_sanitizers)
target_include_directories(chain_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(chain_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(chain_tests PROPERTIES LABELS chain DISCOVERY_TIMEOUT 60)
