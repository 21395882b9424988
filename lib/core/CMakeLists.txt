# The physics and control core: arm models, environments, desired paths, the adaptive impedance
# controller and the fixed-step integrator. Header-only templates over the arm model, so that the
# hot loop inlines; knows nothing of YAML or HDF5.
add_library(aic_core INTERFACE)
add_library(aic::core ALIAS aic_core)
target_include_directories(aic_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aic_core INTERFACE Eigen3::Eigen)
target_compile_features(aic_core INTERFACE cxx_std_20)
