# One golden regression test: reruns a scenario with aic-sim and compares the output with the
# golden trace using aic-compare. Invoked by CTest as
#   cmake -DSIM=... -DCOMPARE=... -DSCENARIO=... -DOVERRIDES='k=v|k=v' -DGOLDEN=... -DOUTPUT=...
#         -DTOLERANCES=... -P run_golden.cmake
foreach(var SIM COMPARE SCENARIO GOLDEN OUTPUT TOLERANCES)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_golden.cmake: -D${var}=... is required")
  endif()
endforeach()

if(NOT EXISTS "${GOLDEN}")
  message(FATAL_ERROR "golden trace ${GOLDEN} is missing: create it with "
                      "scripts/regenerate-golden.sh (see docs/compare.md)")
endif()

string(REPLACE "|" ";" OVERRIDES "${OVERRIDES}")

# A stale output from an earlier run must never be compared.
file(REMOVE "${OUTPUT}")
set(sim_args "${SCENARIO}" -o "${OUTPUT}")
foreach(override IN LISTS OVERRIDES)
  list(APPEND sim_args --set "${override}")
endforeach()
list(APPEND sim_args --quiet)
execute_process(COMMAND "${SIM}" ${sim_args} RESULT_VARIABLE sim_result)
if(NOT sim_result EQUAL 0)
  message(FATAL_ERROR "aic-sim ${sim_args} exited with ${sim_result}")
endif()

execute_process(COMMAND "${COMPARE}" "${GOLDEN}" "${OUTPUT}" --tolerances "${TOLERANCES}"
                RESULT_VARIABLE compare_result)
if(NOT compare_result EQUAL 0)
  message(FATAL_ERROR "aic-compare: ${OUTPUT} differs from the golden trace ${GOLDEN} "
                      "(exit ${compare_result}, report above)")
endif()
