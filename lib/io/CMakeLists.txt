# Scenario loading (YAML) and the HDF5 trace writer/reader. Data and files; of the physics it
# uses only the arm model (header-only), to derive θk, θd from a physical description and to
# check the initial inertia matrices. The only component that links yaml-cpp and HDF5.
add_library(aic_io
  src/scenario.cpp
  src/validate.cpp
  src/trace_writer.cpp
  src/trace_writer_thread.cpp
  src/trace_dimension_scales.cpp
  src/temporary_file.cpp
  src/trace_reader.cpp
  src/text.cpp)
add_library(aic::io ALIAS aic_io)
target_include_directories(aic_io
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(aic_io PUBLIC cxx_std_20)
target_include_directories(aic_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(aic_io
  PRIVATE ${AIC_YAML_CPP_LIBRARY} aic_model ${AIC_HDF5_LIBRARIES} $<BUILD_INTERFACE:aic_warnings>
  PUBLIC aic_simulation $<BUILD_INTERFACE:aic_sanitizers>)
