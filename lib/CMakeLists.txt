# One folder per component; only io links yaml-cpp and HDF5.
add_subdirectory(core)
foreach(component io compare)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
