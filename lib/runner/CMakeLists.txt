# Builds the closed loop of a scenario and runs it into a trace file: the glue between the
# physics core and io, so that the programs' mains only parse command lines.
# The lanes of points in lockstep, once per instruction set (src/lockstep_kernels.hpp), objects
# of their own (tests/core/lockstep_isolation.cmake reads them); the runner calls the one the
# processor has.
add_library(aic_runner_lanes OBJECT src/lockstep_sse2.cpp src/lockstep_avx2.cpp
    src/lockstep_avx512.cpp)
# Instrumented builds (sanitizers, fuzzers) compile all three for the baseline: at their -O1 many
# inline functions stay out of line, and a copy compiled for a wider set would not be safe to
# share (tests/core/lockstep_isolation.cmake, which they do not run). Their lanes then compute
# what the release build's do, more slowly.
if(NOT (AIC_SANITIZE OR AIC_SANITIZE_THREAD OR AIC_BUILD_FUZZERS))
  set_source_files_properties(src/lockstep_avx2.cpp PROPERTIES COMPILE_OPTIONS -mavx2)
  set_source_files_properties(src/lockstep_avx512.cpp PROPERTIES COMPILE_OPTIONS -mavx512f)
endif()
target_link_libraries(aic_runner_lanes PRIVATE aic::core aic_warnings aic_sanitizers)
# The fuzz targets' build (clang): the baseline's lanes only (src/lockstep_kernels.hpp).
if(AIC_BUILD_FUZZERS)
  target_compile_definitions(aic_runner_lanes PRIVATE AIC_LANES_BASELINE_ONLY)
endif()
add_library(aic_runner src/build.cpp src/run_scenario.cpp src/batch.cpp src/verdict.cpp
    $<TARGET_OBJECTS:aic_runner_lanes>)
add_library(aic::runner ALIAS aic_runner)
if(AIC_BUILD_FUZZERS)
  target_compile_definitions(aic_runner PRIVATE AIC_LANES_BASELINE_ONLY)
endif()
target_include_directories(aic_runner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(aic_runner PUBLIC aic::core aic::io Threads::Threads PRIVATE $<BUILD_INTERFACE:aic_program> $<BUILD_INTERFACE:aic_warnings> $<BUILD_INTERFACE:aic_sanitizers>)
target_compile_definitions(aic_runner PRIVATE AIC_VERSION="${PROJECT_VERSION}")
target_include_directories(aic_runner PRIVATE ${AIC_GENERATED_DIR})
add_dependencies(aic_runner aic_source_revision)
