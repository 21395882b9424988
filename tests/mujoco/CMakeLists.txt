# The MuJoCo plant (aic::mujoco): its models against the closed forms, its geometry and contact
# law, its checks, determinism and the convergence of RK4 over it.
add_executable(mujoco_tests mujoco_plant_test.cpp)
target_link_libraries(mujoco_tests PRIVATE aic::runner aic::mujoco aic::chain GTest::gtest_main
  aic_warnings aic_sanitizers)
target_compile_definitions(mujoco_tests PRIVATE AIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(mujoco_tests PRIVATE -Wno-restrict)
gtest_discover_tests(mujoco_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
