# Two scenarios that must give the same trace: runs both with aic-sim and compares them with
# aic-compare under TOLERANCES. Invoked by CTest as
#   cmake -DSIM=... -DCOMPARE=... -DREFERENCE=... -DCANDIDATE=... -DOUTPUT_DIR=... -DTOLERANCES=...
#         -P run_pair.cmake
foreach(var SIM COMPARE REFERENCE CANDIDATE OUTPUT_DIR TOLERANCES)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_pair.cmake: -D${var}=... is required")
  endif()
endforeach()

file(MAKE_DIRECTORY "${OUTPUT_DIR}")
set(outputs)
foreach(scenario IN ITEMS "${REFERENCE}" "${CANDIDATE}")
  get_filename_component(name "${scenario}" NAME_WE)
  set(output "${OUTPUT_DIR}/${name}.h5")
  file(REMOVE "${output}")  # a stale output from an earlier run must never be compared
  execute_process(COMMAND "${SIM}" "${scenario}" -o "${output}" --quiet RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "aic-sim ${scenario} exited with ${result}")
  endif()
  list(APPEND outputs "${output}")
endforeach()

execute_process(COMMAND "${COMPARE}" ${outputs} --tolerances "${TOLERANCES}"
                RESULT_VARIABLE compare_result)
if(NOT compare_result EQUAL 0)
  message(FATAL_ERROR "aic-compare: ${CANDIDATE} does not reproduce ${REFERENCE} "
                      "(exit ${compare_result}, report above)")
endif()
