# Regression of the paper scenarios against the golden traces of this folder: each line of
# manifest.txt becomes a test golden.NAME that reruns the scenario with aic-sim and compares the
# output with NAME.h5 under tolerances.yaml. See docs/compare.md for when and how to regenerate.
if(TARGET aic-sim AND TARGET aic-compare)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${CMAKE_CURRENT_SOURCE_DIR}/manifest.txt)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/manifest.txt manifest_lines)
  set(line_number 0)
  foreach(line IN LISTS manifest_lines)
    math(EXPR line_number "${line_number} + 1")
    string(STRIP "${line}" line)
    if(line STREQUAL "" OR line MATCHES "^#")
      continue()
    endif()
    string(REGEX REPLACE "[ \t]+" ";" fields "${line}")
    list(LENGTH fields field_count)
    if(field_count LESS 2)
      message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}/manifest.txt:${line_number}: expected "
                          "NAME SCENARIO [KEY=VALUE]..., got '${line}'")
    endif()
    list(POP_FRONT fields name scenario)
    foreach(override IN LISTS fields)
      if(NOT override MATCHES "^[^=]+=")
        message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}/manifest.txt:${line_number}: override "
                            "'${override}' is not KEY=VALUE")
      endif()
    endforeach()
    list(JOIN fields "|" overrides)  # a ';' would split the test's command line
    add_test(NAME golden.${name}
      COMMAND ${CMAKE_COMMAND}
        -DSIM=$<TARGET_FILE:aic-sim>
        -DCOMPARE=$<TARGET_FILE:aic-compare>
        -DSCENARIO=${PROJECT_SOURCE_DIR}/${scenario}
        -DOVERRIDES=${overrides}
        -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/${name}.h5
        -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/${name}.h5
        -DTOLERANCES=${CMAKE_CURRENT_SOURCE_DIR}/tolerances.yaml
        -P ${CMAKE_CURRENT_SOURCE_DIR}/run_golden.cmake)
    set_tests_properties(golden.${name} PROPERTIES LABELS golden TIMEOUT 600)
  endforeach()
endif()

# The paper's arm read from a URDF through the generic serial-arm model reproduces the closed-form
# planar2r with the same physical parameters (configs/serial/), under serial_tolerances.yaml.
if(TARGET aic-sim AND TARGET aic-compare)
  foreach(test IN ITEMS test1 test2)
    add_test(NAME golden.serial_urdf_reproduces_planar2r_${test}
      COMMAND ${CMAKE_COMMAND}
        -DSIM=$<TARGET_FILE:aic-sim>
        -DCOMPARE=$<TARGET_FILE:aic-compare>
        -DREFERENCE=${PROJECT_SOURCE_DIR}/configs/paper/${test}_physical_arm.yaml
        -DCANDIDATE=${PROJECT_SOURCE_DIR}/configs/serial/${test}_paper_arm_urdf.yaml
        -DOUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/serial_${test}
        -DTOLERANCES=${CMAKE_CURRENT_SOURCE_DIR}/serial_tolerances.yaml
        -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pair.cmake)
    set_tests_properties(golden.serial_urdf_reproduces_planar2r_${test} PROPERTIES
      LABELS golden TIMEOUT 600)
  endforeach()
endif()

# The same arm given as a DH table in the scenario (configs/serial/test1_paper_arm_dh.yaml)
# reproduces the URDF's run: the same chain built by different operations, under the same
# tolerances.
if(TARGET aic-sim AND TARGET aic-compare)
  add_test(NAME golden.serial_dh_reproduces_urdf_test1
    COMMAND ${CMAKE_COMMAND}
      -DSIM=$<TARGET_FILE:aic-sim>
      -DCOMPARE=$<TARGET_FILE:aic-compare>
      -DREFERENCE=${PROJECT_SOURCE_DIR}/configs/serial/test1_paper_arm_urdf.yaml
      -DCANDIDATE=${PROJECT_SOURCE_DIR}/configs/serial/test1_paper_arm_dh.yaml
      -DOUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/serial_dh_test1
      -DTOLERANCES=${CMAKE_CURRENT_SOURCE_DIR}/serial_tolerances.yaml
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pair.cmake)
  set_tests_properties(golden.serial_dh_reproduces_urdf_test1 PROPERTIES LABELS golden TIMEOUT 600)
endif()

# Test 1 on the MuJoCo plant (configs/mujoco/test1_paper_arm.yaml) reproduces the closed-form
# plant's (configs/paper/test1_physical_arm.yaml): in free space the two are the same physics, and
# MuJoCo's forward dynamics integrated by the same RK4 agrees to round-off (docs/mujoco.md).
if(TARGET aic-sim AND TARGET aic-compare)
  add_test(NAME golden.mujoco_reproduces_closed_form_test1
    COMMAND ${CMAKE_COMMAND}
      -DSIM=$<TARGET_FILE:aic-sim>
      -DCOMPARE=$<TARGET_FILE:aic-compare>
      -DREFERENCE=${PROJECT_SOURCE_DIR}/configs/paper/test1_physical_arm.yaml
      -DCANDIDATE=${PROJECT_SOURCE_DIR}/configs/mujoco/test1_paper_arm.yaml
      -DOUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/mujoco_test1
      -DTOLERANCES=${CMAKE_CURRENT_SOURCE_DIR}/serial_tolerances.yaml
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pair.cmake)
  set_tests_properties(golden.mujoco_reproduces_closed_form_test1 PROPERTIES
    LABELS golden TIMEOUT 600)
endif()
