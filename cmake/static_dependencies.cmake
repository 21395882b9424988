# AIC_STATIC_DEPENDENCIES: the programs link HDF5 (with its szip and zlib), yaml-cpp and
# Boost.Program_options from their static archives (Debian's -dev packages ship them). Debian's
# shared HDF5 pulls in about 40 shared libraries (curl, TLS, Kerberos, LDAP, for a remote-file
# driver aic never uses): loading and relocating them was about 12 ms of CPU of every aic-sim
# process (`aic-sim --version`: 17 ms against 5 ms linked statically).
#
# Sets AIC_HDF5_LIBRARIES (the C, high-level and C++ libraries and what they need) and
# AIC_YAML_CPP_LIBRARY for lib/io and lib/compare; and AIC_HDF5_SHARED_LIBRARIES and
# AIC_YAML_CPP_SHARED_LIBRARY, the shared libraries, for a shared module that links lib/io (the
# Python module): Debian's archives are not all position-independent code (libyaml-cpp.a is not),
# so they cannot go into a shared object.

# The archive beside a shared library: .../libfoo.so[.N] -> .../libfoo.a.
function(aic_static_archive out shared)
  get_filename_component(dir "${shared}" DIRECTORY)
  get_filename_component(name "${shared}" NAME)
  string(REGEX REPLACE "\\.so(\\.[0-9.]*)?$" ".a" archive "${name}")
  if(NOT EXISTS "${dir}/${archive}")
    message(FATAL_ERROR "AIC_STATIC_DEPENDENCIES: no static archive ${dir}/${archive} beside "
                        "${shared} (install the -dev package, or -DAIC_STATIC_DEPENDENCIES=OFF)")
  endif()
  set(${out} "${dir}/${archive}" PARENT_SCOPE)
endfunction()

# The programs carry the C++ runtime as well (apps/CMakeLists.txt), except in the sanitizer
# builds, whose runtimes replace the allocator that libstdc++ would bring.
if(AIC_STATIC_DEPENDENCIES AND NOT AIC_SANITIZE AND NOT AIC_SANITIZE_THREAD AND NOT AIC_BUILD_FUZZERS)
  set(AIC_STATIC_RUNTIME ON)
else()
  set(AIC_STATIC_RUNTIME OFF)
endif()

if(AIC_STATIC_DEPENDENCIES)
  set(AIC_HDF5_LIBRARIES)
  # Order matters for archives: the C++ and high-level libraries before the C library.
  foreach(component hdf5_cpp hdf5_hl hdf5 sz z)
    if(NOT HDF5_CXX_LIBRARY_${component})
      message(FATAL_ERROR "AIC_STATIC_DEPENDENCIES: HDF5's ${component} library was not found")
    endif()
    aic_static_archive(archive "${HDF5_CXX_LIBRARY_${component}}")
    list(APPEND AIC_HDF5_LIBRARIES "${archive}")
    if(component STREQUAL "sz")  # libsz is a wrapper of libaec
      get_filename_component(dir "${archive}" DIRECTORY)
      if(EXISTS "${dir}/libaec.a")
        list(APPEND AIC_HDF5_LIBRARIES "${dir}/libaec.a")
      endif()
    endif()
  endforeach()
  list(APPEND AIC_HDF5_LIBRARIES ${CMAKE_DL_LIBS} m Threads::Threads)
  get_target_property(yaml_location yaml-cpp IMPORTED_LOCATION_RELEASE)
  if(NOT yaml_location)
    get_target_property(yaml_location yaml-cpp IMPORTED_LOCATION_NONE)
  endif()
  if(NOT yaml_location)
    get_target_property(yaml_location yaml-cpp IMPORTED_LOCATION)
  endif()
  aic_static_archive(AIC_YAML_CPP_LIBRARY "${yaml_location}")
else()
  set(AIC_HDF5_LIBRARIES ${HDF5_CXX_LIBRARIES} ${HDF5_CXX_HL_LIBRARIES})
  set(AIC_YAML_CPP_LIBRARY yaml-cpp)
endif()
set(AIC_HDF5_SHARED_LIBRARIES ${HDF5_CXX_LIBRARIES} ${HDF5_CXX_HL_LIBRARIES})
set(AIC_YAML_CPP_SHARED_LIBRARY yaml-cpp)

# What an installed libaic_io.a and libaic_compare.a link in a consumer's build: imported targets
# that aicConfig.cmake's find_dependency(yaml-cpp) and find_dependency(HDF5) define there, the
# shared libraries of the consumer's machine (no path of this machine in the package).
set(AIC_INSTALLED_YAML_CPP yaml-cpp)
set(AIC_INSTALLED_HDF5 aic::hdf5)  # aicConfig.cmake: the C++ and high-level libraries found there
