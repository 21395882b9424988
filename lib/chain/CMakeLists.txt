# The generic serial arm: a Chain (chain.hpp) as the URDF reader (urdf.cpp: urdfdom, with TinyXML,
# the parser urdfdom uses, for the lines of elements) and the DH reader (dh.cpp) produce it, and
# the model derived from it at construction (serial_arm.hpp, derivation.cpp). Its run-time
# functions are inline in the header, so the closed loop inlines them as it does the closed-form
# models'.
find_package(urdfdom REQUIRED)
find_library(AIC_TINYXML_LIBRARY tinyxml REQUIRED)
add_library(aic_chain
  src/derivation.cpp
  src/serial_arm.cpp
  src/urdf.cpp
  src/dh.cpp)
add_library(aic::chain ALIAS aic_chain)
target_include_directories(aic_chain
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(aic_chain SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_features(aic_chain PUBLIC cxx_std_20)
target_link_libraries(aic_chain
  PUBLIC aic_model Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model ${console_bridge_LIBRARIES}
    # Installed: aic::tinyxml, which aicConfig.cmake finds on the consumer's machine.
    "$<BUILD_INTERFACE:${AIC_TINYXML_LIBRARY}>" "$<INSTALL_INTERFACE:aic::tinyxml>"
    $<BUILD_INTERFACE:aic_warnings>
  PUBLIC $<BUILD_INTERFACE:aic_sanitizers>)
