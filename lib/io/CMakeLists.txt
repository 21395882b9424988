# Scenario loading (YAML) and the HDF5 trace writer/reader. Data and files. A scenario holds the
# physics' own types (the environment, the path, the controller's choices: header-only, and they
# know nothing of io); of the arm model it uses the derivation of θk, θd from a physical
# description, the list lengths and the exact check of the inertia matrices; of the simulation, the
# trace's channels, metrics and format version (trace_format.hpp). The only component that links
# yaml-cpp and HDF5.
add_library(aic_io
  src/scenario_loader.cpp
  src/scenario_reader.cpp
  src/scenario_rules.cpp
  src/overrides.cpp
  src/scenario_writer.cpp
  src/scenario_reference.cpp
  src/validate.cpp
  src/scenario_checker.cpp
  src/trace_writer.cpp
  src/trace_writer_thread.cpp
  src/trace_dimension_scales.cpp
  src/temporary_file.cpp
  src/trace_reader.cpp
  src/text.cpp
  src/serial_description.cpp
  src/mujoco_plant.cpp)
add_library(aic::io ALIAS aic_io)
target_include_directories(aic_io
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(aic_io PUBLIC cxx_std_20)
target_include_directories(aic_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
# A shared module that links aic_io sets its property AIC_SHARED_DEPENDENCIES (python/): it links
# the shared yaml-cpp and HDF5 (cmake/static_dependencies.cmake).
set(aic_io_shared "$<BOOL:$<TARGET_PROPERTY:AIC_SHARED_DEPENDENCIES>>")
target_link_libraries(aic_io
  PUBLIC aic_model aic_chain aic_environment aic_path aic_control aic_simulation aic_mujoco
  PRIVATE
    "$<BUILD_INTERFACE:$<IF:${aic_io_shared},${AIC_YAML_CPP_SHARED_LIBRARY};${AIC_HDF5_SHARED_LIBRARIES},${AIC_YAML_CPP_LIBRARY};${AIC_HDF5_LIBRARIES}>>"
    # Installed: the imported targets of the consumer's own find_dependency (aicConfig.cmake).
    "$<INSTALL_INTERFACE:${AIC_INSTALLED_YAML_CPP};${AIC_INSTALLED_HDF5}>"
    $<BUILD_INTERFACE:aic_warnings>
  PUBLIC $<BUILD_INTERFACE:aic_sanitizers>)
