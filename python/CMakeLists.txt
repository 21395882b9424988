# The Python module aic (docs/python.md): the package aic/ with the extension aic._aic, built with
# pybind11 for Debian's /usr/bin/python3 when pybind11 (pybind11-dev, python3-pybind11) and the
# Python headers (python3-dev) are found; else skipped, with a message.
#
# In the build folder: ${PROJECT_BINARY_DIR}/python/aic (PYTHONPATH=${PROJECT_BINARY_DIR}/python).
# Installed: PREFIX/${AIC_PYTHON_INSTALL_DIR}/aic, by default lib/python3/dist-packages, the
# folder of Debian's Python packages under /usr.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # not a python3 earlier on PATH
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module aic: not built (needs pybind11-dev, python3-pybind11 and "
                 "python3-dev; Python3 found: ${Python3_FOUND}, pybind11 found: "
                 "${pybind11_FOUND})")
  return()
endif()
message(STATUS "Python module aic: built for ${Python3_EXECUTABLE} ${Python3_VERSION} with "
               "pybind11 ${pybind11_VERSION}")

set(AIC_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python package aic, relative to the prefix")

# The libraries the module holds are compiled as position-independent code.
set_target_properties(aic_chain aic_mujoco aic_io aic_runner aic_runner_lanes PROPERTIES
                      POSITION_INDEPENDENT_CODE ON)

set(package_dir ${PROJECT_BINARY_DIR}/python/aic)
pybind11_add_module(aic_python MODULE aic_module.cpp)
set_target_properties(aic_python PROPERTIES OUTPUT_NAME _aic
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(aic_python PRIVATE aic::runner aic::io aic_warnings)
# Debian's shared HDF5 and yaml-cpp, not their archives (which are not all position-independent):
# the module and h5py in one process share one HDF5, whose settings aic leaves as it finds them
# (lib/io/src/hdf5_util.hpp, QuietErrors). aic's own libraries, linked in, export nothing.
set_target_properties(aic_python PROPERTIES AIC_SHARED_DEPENDENCIES ON)
target_link_options(aic_python PRIVATE -Wl,--exclude-libs,ALL)
# The package's Python files beside the extension, copied again whenever they change.
add_custom_command(OUTPUT ${package_dir}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/aic/__init__.py
          ${package_dir}/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aic/__init__.py)
add_custom_target(aic_python_files DEPENDS ${package_dir}/__init__.py)
add_dependencies(aic_python aic_python_files)

set(AIC_PYTHON_MODULE_VERSION ${Python3_VERSION} PARENT_SCOPE)  # the package's Depends
install(TARGETS aic_python LIBRARY DESTINATION ${AIC_PYTHON_INSTALL_DIR}/aic)
install(FILES aic/__init__.py DESTINATION ${AIC_PYTHON_INSTALL_DIR}/aic)
