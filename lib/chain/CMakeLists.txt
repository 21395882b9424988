# A serial chain of revolute joints as a URDF file or a DH table describes it (chain.hpp), and
# its readers: urdf.cpp (urdfdom, with TinyXML, the parser urdfdom uses, for the lines of
# elements) and dh.cpp.
find_package(urdfdom REQUIRED)
find_library(AIC_TINYXML_LIBRARY tinyxml REQUIRED)
add_library(aic_chain src/urdf.cpp src/dh.cpp)
add_library(aic::chain ALIAS aic_chain)
target_include_directories(aic_chain
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(aic_chain SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_features(aic_chain PUBLIC cxx_std_20)
target_link_libraries(aic_chain
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model ${console_bridge_LIBRARIES} ${AIC_TINYXML_LIBRARY}
    $<BUILD_INTERFACE:aic_warnings>
  PUBLIC $<BUILD_INTERFACE:aic_sanitizers>)
