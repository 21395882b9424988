# Tests of the Python module aic (python/, docs/python.md), run with the system Python from the
# build folder's package. Label: python.
if(NOT TARGET aic_python OR NOT TARGET aic-sim)
  return()
endif()
set(AIC_PYTHON /usr/bin/python3)
set(env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "AIC_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "AIC_TEST_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch" "AIC_SIM=$<TARGET_FILE:aic-sim>"
    "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")

function(aic_python_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "COMMAND" ${ARGN})
  add_test(NAME ${name} COMMAND ${ARG_COMMAND} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}" LABELS python
                                          TIMEOUT ${ARG_TIMEOUT})
endfunction()

aic_python_test(python.run_equals_aic_sim_bit_for_bit_and_to_xarray_equals_the_file
  COMMAND ${AIC_PYTHON} -m unittest -v test_module.RunEqualsAicSim TIMEOUT 120)
aic_python_test(python.bad_input_is_a_config_error_naming_the_key
  COMMAND ${AIC_PYTHON} -m unittest -v test_module.BadInput TIMEOUT 60)
aic_python_test(python.module_beside_h5py_in_one_process
  COMMAND ${AIC_PYTHON} -m unittest -v test_module.BesideH5py TIMEOUT 60)
aic_python_test(python.runs_without_the_gil_and_stops_on_ctrl_c
  COMMAND ${AIC_PYTHON} -m unittest -v test_module.RunsWithoutTheGil TIMEOUT 60)
aic_python_test(python.controller_in_a_python_loop_reproduces_the_sampled_test1
  COMMAND ${AIC_PYTHON} -m unittest -v test_module.ControllerInOnesOwnLoop TIMEOUT 60)
# The worked example of docs/python.md.
aic_python_test(python.docs_gain_study_example_prints_each_gain_and_draws_its_figure
  COMMAND ${AIC_PYTHON} -m unittest -v test_docs_example TIMEOUT 120)
aic_python_test(python.run_batch_on_the_engine_threads_one_table_tqdm_and_ctrl_c
  COMMAND ${AIC_PYTHON} -m unittest -v test_module.RunBatch TIMEOUT 120)
