# One folder per component. The physics components are header-only templates over the arm
# model, so the integration loop inlines; they know nothing of YAML or HDF5. io (scenarios,
# traces) and compare (reading traces and tolerance files) are the only ones that link yaml-cpp
# and HDF5; runner joins io and the physics.
foreach(component model environment path control simulation)
  add_library(aic_${component} INTERFACE)
  add_library(aic::${component} ALIAS aic_${component})
  target_include_directories(aic_${component} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/${component}/include)
  target_compile_features(aic_${component} INTERFACE cxx_std_20)
endforeach()
target_link_libraries(aic_model INTERFACE Eigen3::Eigen)
target_link_libraries(aic_environment INTERFACE Eigen3::Eigen)
target_link_libraries(aic_path INTERFACE Eigen3::Eigen)
target_link_libraries(aic_control INTERFACE aic_model)
target_link_libraries(aic_simulation INTERFACE aic_model aic_environment aic_path aic_control)

# Umbrella target for the whole physics core.
add_library(aic_core INTERFACE)
add_library(aic::core ALIAS aic_core)
target_link_libraries(aic_core INTERFACE aic_simulation)

foreach(component io runner compare)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
