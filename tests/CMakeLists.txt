include(GoogleTest)
foreach(suite core chain mujoco io compare e2e scripts python golden install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()

# The project's C++ sources follow the committed .clang-format.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE AIC_FORMATTED_SOURCES CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/lib/*.cpp ${PROJECT_SOURCE_DIR}/lib/*.hpp
    ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  add_test(NAME format.sources_follow_clang_format
           COMMAND ${CLANG_FORMAT} --dry-run --Werror ${AIC_FORMATTED_SOURCES})
  set_tests_properties(format.sources_follow_clang_format PROPERTIES LABELS format)
endif()
