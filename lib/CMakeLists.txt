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
# Element-wise arithmetic is the same either way, so results do not change. An interface
# definition, so that every translation unit sees the same Eigen.
foreach(component model environment path)
  target_compile_definitions(aic_${component} INTERFACE EIGEN_DONT_VECTORIZE)
endforeach()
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
set(AIC_EXPORTED aic_model aic_environment aic_path aic_control aic_simulation aic_core)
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
