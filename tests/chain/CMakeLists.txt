# The generic serial arm (aic::chain): the readers (URDF, DH table) and the model derived from a
# Chain, held against the closed-form planar2r, against KDL (Debian's liborocos-kdl-dev, an
# independent implementation of the kinematics and of Newton–Euler inverse dynamics), against
# finite differences, and the base-parameter reduction.
find_package(orocos_kdl REQUIRED)
add_executable(chain_tests urdf_test.cpp dh_test.cpp serial_arm_test.cpp serial_arm_kdl_test.cpp)
target_link_libraries(chain_tests PRIVATE aic::chain aic::model GTest::gtest_main aic_warnings
  aic_sanitizers ${orocos_kdl_LIBRARIES})
target_include_directories(chain_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(chain_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# GCC 12 reports a false -Wrestrict inside std::string concatenation at -O3 (GCC bug 105651).
target_compile_options(chain_tests PRIVATE -Wno-restrict)
gtest_discover_tests(chain_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

# Its own binary: it replaces the global allocation functions to count calls. Not built with the
# sanitizers, which replace them too.
if(NOT AIC_SANITIZE)
  add_executable(chain_allocation_tests serial_arm_allocation_test.cpp)
  target_link_libraries(chain_allocation_tests PRIVATE aic::chain GTest::gtest_main aic_warnings)
  target_compile_options(chain_allocation_tests PRIVATE -Wno-restrict)
  gtest_discover_tests(chain_allocation_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
endif()
