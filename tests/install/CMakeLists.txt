# Installing and packaging (README, "Installing"): an install into a temporary prefix with a
# consumer project built against it, the Debian package's contents and Depends, the package
# unpacked into a throwaway root and run, and (as root) installed on this machine and removed.
# Label: install. They read the same build tree, so one at a time.
if(NOT (TARGET aic-sim AND TARGET aic-compare))
  return()
endif()
set(AIC_PYTHON /usr/bin/python3)
set(consumer_flags "")
if(AIC_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
set(static_runtime 0)
if(AIC_STATIC_RUNTIME)
  set(static_runtime 1)
endif()
set(python_module 0)
if(TARGET aic_python)
  set(python_module 1)
endif()
set(install_env
  "AIC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "AIC_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "AIC_TEST_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch" "AIC_VERSION=${PROJECT_VERSION}"
  "AIC_CMAKE=${CMAKE_COMMAND}" "AIC_CPACK=${CMAKE_CPACK_COMMAND}"
  "AIC_CONSUMER_FLAGS=${consumer_flags}" "AIC_STATIC_RUNTIME=${static_runtime}"
  "AIC_PYTHON_MODULE=${python_module}"
  "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
foreach(case
    "install.tree_has_programs_headers_configs_and_a_cmake_package_a_consumer_links:InstallTree"
    "install.deb_has_computed_depends_and_runs_from_a_throwaway_root:DebianPackage"
    "install.deb_installs_with_apt_resolving_its_depends_runs_and_is_removed:DebianPackageOnThisMachine")
  string(REPLACE ":" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 class)
  add_test(NAME ${name}
           COMMAND ${AIC_PYTHON} test_install.py ${class}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${install_env}" LABELS install
                       TIMEOUT 900 SKIP_RETURN_CODE 77 RESOURCE_LOCK aic_install_tree)
endforeach()
