# Regression comparison of two aic-trace HDF5 files: reading, tolerances, the comparison on the
# reference's time grid and the text/JSON reports. Traces are read with aic::io's TraceFile;
# yaml-cpp stays private.
add_library(aic_compare
  src/compare.cpp
  src/report.cpp
  src/scenario.cpp
  src/tolerance.cpp
  src/trace.cpp)
add_library(aic::compare ALIAS aic_compare)
target_include_directories(aic_compare PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aic_compare PRIVATE aic_io "$<BUILD_INTERFACE:${AIC_YAML_CPP_LIBRARY}>"
  "$<INSTALL_INTERFACE:${AIC_INSTALLED_YAML_CPP}>" $<BUILD_INTERFACE:aic_warnings>
  PUBLIC $<BUILD_INTERFACE:aic_sanitizers>)
target_compile_features(aic_compare PUBLIC cxx_std_20)
