# The generic serial arm: a Chain (chain.hpp) as the URDF and DH readers produce it, and the model
# derived from it at construction (serial_arm.hpp). Its run-time functions are inline in the
# header, so the closed loop inlines them as it does the closed-form models'.
add_library(aic_chain
  src/derivation.cpp
  src/serial_arm.cpp)
add_library(aic::chain ALIAS aic_chain)
target_include_directories(aic_chain
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(aic_chain PUBLIC cxx_std_20)
target_link_libraries(aic_chain
  PUBLIC aic_model Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:aic_warnings>
  PUBLIC $<BUILD_INTERFACE:aic_sanitizers>)
