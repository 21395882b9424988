# One folder per component. The physics components are header-only templates over the arm
# model, so the integration loop inlines; they know nothing of YAML or HDF5. io (scenarios,
# traces) and compare (reading traces and tolerance files) are the only ones that link yaml-cpp
# and HDF5; runner joins io and the physics.
foreach(component model environment path control simulation)
  add_library(aic_${component} INTERFACE)
  add_library(aic::${component} ALIAS aic_${component})
  target_include_directories(aic_${component} INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${component}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(aic_${component} INTERFACE cxx_std_20)
endforeach()
# What the programs and the runner's threads do with an exception nothing else handled
# (aic/program/errors.hpp): one line saying what failed; and the programs' check of a KEY=VALUE
# option given as two words (aic/program/key_value_option.hpp). Used inside the build, not
# installed.
add_library(aic_program INTERFACE)
target_include_directories(aic_program INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/program/include)
target_compile_features(aic_program INTERFACE cxx_std_20)
target_link_libraries(aic_model INTERFACE Eigen3::Eigen)
# Eigen's explicit SSE code for 2-vectors and 2×2 matrices is slower here than scalar code: a
# packet loaded right after its two halves were stored one by one (comma initializers, the
# model's closed forms) waits for the stores to retire (a failed store-to-load forwarding), and
# the closed-loop step spent a third of its time there (perf annotate of BM_Test1Rk4Step).
# Element-wise arithmetic is the same either way, but a reduction of more than two values (a
# dot product, a 3×3 or 5-parameter product) may add in another order. Every translation unit of
# the project sees the same Eigen: a definition of the build tree only, not of the installed
# targets, so that it does not change a user's own Eigen code. Without vectorization Eigen would
# also drop the alignment of fixed-size objects (16 bytes on x86-64 to 0), and a struct holding a
# Vector2d (a path, an environment of a Scenario) would have another layout in the libraries than
# in a user's code: the alignment stays that of a default build (aic/model/eigen_layout.hpp checks
# it). A user who wants the library's arithmetic in code of their own compiles it with the same
# definitions (the installed package's aic::eigen_as_built, docs/cpp-api.md, "Eigen's
# vectorization").
set(AIC_EIGEN_DEFINITIONS EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=16
    EIGEN_MAX_ALIGN_BYTES=16)
foreach(component model environment path)
  target_compile_definitions(aic_${component} INTERFACE
    "$<BUILD_INTERFACE:${AIC_EIGEN_DEFINITIONS}>")
endforeach()
# No product and sum fused into one multiply-add (aic/model/scalar.hpp): a point in a lane of
# lockstep and the point alone then round alike whatever instruction set either is compiled for,
# and a build with -march=native gives the traces of a default one.
set(AIC_FLOAT_OPTIONS -ffp-contract=off)
foreach(component model environment path)
  target_compile_options(aic_${component} INTERFACE "$<BUILD_INTERFACE:${AIC_FLOAT_OPTIONS}>")
endforeach()
# The opt-in of the installed package: the same definitions for the targets that link it.
add_library(aic_eigen_as_built INTERFACE)
add_library(aic::eigen_as_built ALIAS aic_eigen_as_built)
target_compile_definitions(aic_eigen_as_built INTERFACE ${AIC_EIGEN_DEFINITIONS})
target_compile_options(aic_eigen_as_built INTERFACE ${AIC_FLOAT_OPTIONS})
target_link_libraries(aic_environment INTERFACE Eigen3::Eigen)
target_link_libraries(aic_path INTERFACE Eigen3::Eigen)
target_link_libraries(aic_control INTERFACE aic_model)
target_link_libraries(aic_simulation INTERFACE aic_model aic_environment aic_path aic_control)

# Umbrella target for the whole physics core.
add_library(aic_core INTERFACE)
add_library(aic::core ALIAS aic_core)
target_link_libraries(aic_core INTERFACE aic_simulation)

foreach(component chain mujoco io runner compare)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# Installed as the CMake package `aic` (cmake/aicConfig.cmake.in): aic::model, aic::environment,
# aic::path, aic::control, aic::simulation, aic::core (header-only physics), aic::chain,
# aic::mujoco, aic::io, aic::runner and aic::compare (static libraries). See README, "Installing".
set(AIC_EXPORTED aic_model aic_environment aic_path aic_control aic_simulation aic_core
    aic_eigen_as_built)
foreach(component chain mujoco io runner compare)
  if(TARGET aic_${component})
    list(APPEND AIC_EXPORTED aic_${component})
  endif()
endforeach()
foreach(target IN LISTS AIC_EXPORTED)
  string(REPLACE "aic_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
endforeach()
install(TARGETS ${AIC_EXPORTED} EXPORT aicTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(component model environment path control simulation chain mujoco io runner compare)
  install(DIRECTORY ${component}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
