# The MuJoCo plant (docs/mujoco.md): loading an arm's MJCF with the environment as MuJoCo geometry
# (model.cpp), and the plant part of the closed loops over MuJoCo's forward dynamics (plant.hpp,
# header-only, inlined into the loop as the closed-form plant is). Debian's libmujoco-dev.
find_package(mujoco REQUIRED)
add_library(aic_mujoco src/model.cpp)
add_library(aic::mujoco ALIAS aic_mujoco)
target_include_directories(aic_mujoco
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(aic_mujoco PUBLIC cxx_std_20)
target_link_libraries(aic_mujoco
  PUBLIC aic_model aic_environment mujoco::mujoco Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:aic_warnings>
  PUBLIC $<BUILD_INTERFACE:aic_sanitizers>)
