cmake_minimum_required(VERSION 3.25)
project(aic VERSION 0.1.0 DESCRIPTION "Adaptive impedance control batch simulator" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AIC_BUILD_TESTS "Build the test suite" ON)
option(AIC_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(AIC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AIC_SANITIZE_THREAD "Build with ThreadSanitizer (not with AIC_SANITIZE)" OFF)
option(AIC_BUILD_FUZZERS
       "Build the libFuzzer targets of tests/fuzz, everything with ASan+UBSan (clang only)" OFF)
if(AIC_SANITIZE AND AIC_SANITIZE_THREAD)
  message(FATAL_ERROR "AIC_SANITIZE and AIC_SANITIZE_THREAD exclude each other: "
                      "ThreadSanitizer cannot run beside AddressSanitizer; use two build trees")
endif()
if(AIC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AIC_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure a separate build tree with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(AIC_SANITIZE OR AIC_SANITIZE_THREAD)
    message(FATAL_ERROR "AIC_BUILD_FUZZERS instruments with ASan+UBSan itself: leave "
                        "AIC_SANITIZE and AIC_SANITIZE_THREAD off")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX HL)  # HL: dimension scales of the trace
option(AIC_STATIC_DEPENDENCIES
       "Link HDF5, yaml-cpp and Boost.Program_options statically (a faster process start)" ON)
set(Boost_USE_STATIC_LIBS ${AIC_STATIC_DEPENDENCIES})
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(Threads REQUIRED)
include(cmake/static_dependencies.cmake)  # AIC_HDF5_LIBRARIES, AIC_YAML_CPP_LIBRARY

# Source revision recorded in every output file: a header regenerated at every build (not only
# at configure time), so a trace names the tree it was really built from.
set(AIC_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
add_custom_target(aic_source_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${AIC_GENERATED_DIR}/aic/source_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/source_revision.cmake
  BYPRODUCTS ${AIC_GENERATED_DIR}/aic/source_revision.hpp
  COMMENT "Recording the source revision")

# Warnings (as errors) for the project's own code only.
add_library(aic_warnings INTERFACE)
target_compile_options(aic_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Werror
  # GCC notes that a vector type passed by value has another ABI under another instruction set;
  # the lanes of aic/model/scalar.hpp are inline templates whose instruction set is part of
  # their type (AIC_LANES_TARGET), never passed between translation units of different ones.
  -Wno-psabi)

# Instrumented builds (the three options above) compile at -O1 with line tables only (-g1), as
# the sanitizers advise: reports still give FILE:LINE of every frame, and the build takes about
# half of RelWithDebInfo's -O2 -g time for tests that run somewhat longer (measured in
# docs/install.md, "The test command"). Set it empty to keep the build type's flags.
set(AIC_INSTRUMENTED_FLAGS "-O1;-g1" CACHE STRING
    "Compile flags added to the project's code in an instrumented build (sanitizers, fuzzers)")

add_library(aic_sanitizers INTERFACE)
if(AIC_SANITIZE OR AIC_SANITIZE_THREAD OR AIC_BUILD_FUZZERS)
  target_compile_options(aic_sanitizers INTERFACE ${AIC_INSTRUMENTED_FLAGS})
endif()
if(AIC_SANITIZE)
  # GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (std::regex, std::function)
  # when instrumenting; keep it a warning there.
  target_compile_options(aic_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
    -Wno-error=maybe-uninitialized)
  target_link_options(aic_sanitizers INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(aic_sanitizers INTERFACE AIC_NO_FLATTEN)
elseif(AIC_SANITIZE_THREAD)
  # GCC 12 warns that atomic_thread_fence is not supported by ThreadSanitizer (-Wtsan) in
  # libstdc++ headers; the project's own code uses no fences.
  target_compile_options(aic_sanitizers INTERFACE -fsanitize=thread -fno-omit-frame-pointer
    -Wno-error=maybe-uninitialized -Wno-tsan)
  target_link_options(aic_sanitizers INTERFACE -fsanitize=thread)
  target_compile_definitions(aic_sanitizers INTERFACE AIC_NO_FLATTEN)
elseif(AIC_BUILD_FUZZERS)
  # Every library the fuzz targets link is instrumented for ASan+UBSan and carries libFuzzer's
  # coverage counters (fuzzer-no-link); the targets themselves link libFuzzer (tests/fuzz).
  target_compile_options(aic_sanitizers INTERFACE
    -fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(aic_sanitizers INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(aic_sanitizers INTERFACE AIC_NO_FLATTEN)
endif()

include(GNUInstallDirs)
add_subdirectory(lib)
add_subdirectory(apps)
add_subdirectory(python)  # the Python module aic, when pybind11 and the Python headers are found
include(cmake/install.cmake)

if(AIC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(AIC_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

if(AIC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
