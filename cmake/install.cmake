# `cmake --install build --prefix PREFIX` and `cpack -G DEB` (README, "Installing"):
#   PREFIX/bin/                  aic-sim, aic-compare, aic-sweep, aic-plot
#   PREFIX/include/aic/          headers
#   PREFIX/lib/                  libaic_chain.a, libaic_io.a, libaic_runner.a, libaic_compare.a
#   PREFIX/lib/cmake/aic/        the CMake package (aicConfig.cmake)
#   PREFIX/share/aic/configs/    the shipped scenarios and sweeps
#   PREFIX/share/aic/python/     aic_tools, the Python package of aic-sweep and aic-plot
#   PREFIX/share/aic/examples/   the C++ examples of docs/cpp-api.md (a CMake project)
#   PREFIX/lib/python3/dist-packages/aic/   the Python module aic, when built (python/)
#   PREFIX/share/doc/aic/        README.md and docs/
include(CMakePackageConfigHelpers)

install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/aic-sweep ${PROJECT_SOURCE_DIR}/scripts/aic-plot
        DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/aic_tools
        DESTINATION ${CMAKE_INSTALL_DATADIR}/aic/python
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/aic/configs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/aic/examples)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

set(AIC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/aic)
install(EXPORT aicTargets NAMESPACE aic:: DESTINATION ${AIC_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aicConfig.cmake.in
  ${PROJECT_BINARY_DIR}/aicConfig.cmake INSTALL_DESTINATION ${AIC_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aicConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aicConfig.cmake ${PROJECT_BINARY_DIR}/aicConfigVersion.cmake
        DESTINATION ${AIC_CMAKE_DIR})

# Debian package: aic_VERSION_amd64.deb, installed under /usr. Depends: the shared libraries the
# binaries link (dpkg-shlibdeps, from dpkg-dev) and the Python packages of the scripts. Linking
# against the CMake package needs the -dev packages as well (Suggests).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME aic)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "aic maintainers <aic@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "python3, python3-h5py, python3-numpy, python3-matplotlib, python3-yaml")
if(AIC_PYTHON_MODULE_VERSION)
  # The module is built for one Python minor version (its extension's ABI).
  string(REPLACE "." ";" python_version "${AIC_PYTHON_MODULE_VERSION}")
  list(GET python_version 1 python_minor)
  math(EXPR python_next "${python_minor} + 1")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
         ", python3 (>= 3.${python_minor}), python3 (<< 3.${python_next})")
endif()
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "python3-xarray, python3-h5netcdf, python3-pandas, python3-tqdm, cmake, g++, libeigen3-dev, libyaml-cpp-dev, libhdf5-dev, liburdfdom-dev, libtinyxml-dev, libmujoco-dev, libqhull-dev, libopengl-dev, libglx-dev, libgl-dev")
set(CPACK_PACKAGE_DESCRIPTION "aic-sim, aic-compare, aic-sweep and aic-plot; the shipped \
scenarios in /usr/share/aic; the headers, static libraries and CMake package (find_package(aic)); \
the Python module aic.")
include(CPack)
