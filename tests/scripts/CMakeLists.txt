# Tests of the sweep and figure scripts (scripts/aic-sweep, scripts/aic-plot), run with the
# system Python and Debian's h5py, numpy, matplotlib and yaml. Label: scripts; the one that
# starts a local Slurm cluster also: slurm.
set(AIC_PYTHON /usr/bin/python3)
set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set(common_env
    "AIC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "AIC_TEST_SCRATCH=${scratch}"
    "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")

function(aic_script_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "COMMAND;LABELS" ${ARGN})
  add_test(NAME ${name} COMMAND ${ARG_COMMAND} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set(env ${common_env})
  if(TARGET aic-sim)
    list(APPEND env "AIC_SIM=$<TARGET_FILE:aic-sim>")
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}" LABELS "scripts;${ARG_LABELS}"
                                          TIMEOUT ${ARG_TIMEOUT} SKIP_RETURN_CODE 77)
endfunction()

aic_script_test(scripts.sweep_definition_is_strict_and_expands_values_ranges_and_samples
  COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_definition TIMEOUT 60)
aic_script_test(scripts.aic_tools_modules_import_each_other_without_a_cycle
  COMMAND ${AIC_PYTHON} -m unittest -v test_import_layers TIMEOUT 60)
# Writes its traces of a 3-D task itself (tests/scripts/common.py: write_trace), in aic-sim's
# layout: no aic-sim needed.
aic_script_test(scripts.plot_trace_draws_a_3d_task_as_projections_and_a_3d_view
  COMMAND ${AIC_PYTHON} -m unittest -v test_plot.SpatialTraceFigures TIMEOUT 180)

if(TARGET aic-sim)
  aic_script_test(scripts.sweep_2x2_gives_four_rows_and_resume_reruns_nothing
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_local.LocalGridAndResume TIMEOUT 180)
  aic_script_test(scripts.sweep_records_diverged_point_and_completes_the_others
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_local.DivergingPoint TIMEOUT 120)
  aic_script_test(scripts.sweep_records_singular_point_counts_it_apart_and_keeps_it
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_local.SingularPoint TIMEOUT 120)
  aic_script_test(scripts.sweep_takes_schema_keys_the_base_leaves_out_and_refuses_others
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_local.KeysTheBaseLeavesOut TIMEOUT 120)
  aic_script_test(scripts.sweep_records_rejected_point_through_aic_batch
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_local.RejectedPoint TIMEOUT 120)
  aic_script_test(scripts.sweep_ctrl_c_leaves_complete_table_and_resumes
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_local.Interrupt TIMEOUT 180)
  aic_script_test(scripts.sweep_file_size_limit_fails_one_point_and_resume_completes_it
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_faults.FileSizeLimit TIMEOUT 180)
  # Mounts a small tmpfs: needs root (CI runs as root); skipped (77) where it cannot.
  aic_script_test(scripts.sweep_full_disk_stops_keeps_results_whole_and_resumes
    COMMAND ${AIC_PYTHON} test_sweep_faults.py FullDisk -v TIMEOUT 180)
  aic_script_test(scripts.sweep_killed_with_sigkill_resumes_to_the_same_table
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_faults.KilledSweep TIMEOUT 300)
  aic_script_test(scripts.temporary_files_are_named_pid_tid_host_and_dead_ones_are_removed
    COMMAND ${AIC_PYTHON} -m unittest -v test_sweep_faults.AbandonedTemporaries TIMEOUT 60)
  aic_script_test(scripts.sweep_slurm_array_table_equals_local_table
    COMMAND ${AIC_PYTHON} test_sweep_slurm.py -v TIMEOUT 300 LABELS slurm)
  # One local cluster per machine: never two of these at once within a ctest run.
  set_tests_properties(scripts.sweep_slurm_array_table_equals_local_table
    PROPERTIES RESOURCE_LOCK aic_local_slurm)
  aic_script_test(scripts.plot_trace_writes_the_paper_figures
    COMMAND ${AIC_PYTHON} -m unittest -v test_plot.TraceFigures TIMEOUT 180)
  aic_script_test(scripts.plot_trace_draws_windows_limits_insets_titles_and_divergence
    COMMAND ${AIC_PYTHON} -m unittest -v test_plot.TraceFigureContents TIMEOUT 120)
  aic_script_test(scripts.plot_trace_marks_a_singular_run_and_draws_a_physical_arm
    COMMAND ${AIC_PYTHON} -m unittest -v test_plot.SingularAndPhysicalTraceFigures TIMEOUT 120)
  aic_script_test(scripts.plot_compare_overlays_traces_with_one_legend_entry_each
    COMMAND ${AIC_PYTHON} -m unittest -v test_plot.CompareFigures TIMEOUT 180)
  aic_script_test(scripts.plot_sweep_table_line_and_heat_map
    COMMAND ${AIC_PYTHON} -m unittest -v test_plot.SweepTablePlots TIMEOUT 120)
  aic_script_test(scripts.schema_json_holds_every_reference_key_and_plot_sweep_reads_it
    COMMAND ${AIC_PYTHON} -m unittest -v test_schema_json TIMEOUT 60)
  aic_script_test(scripts.xarray_opens_every_trace_group_indexed_by_time_and_the_summary
    COMMAND ${AIC_PYTHON} -m unittest -v test_xarray TIMEOUT 120)
  aic_script_test(scripts.contact_in_the_tables_is_penetration_as_in_the_summary
    COMMAND ${AIC_PYTHON} -m unittest -v test_contact TIMEOUT 120)
  aic_script_test(scripts.baselines_hold_their_estimates_and_table_metrics_are_right
    COMMAND ${AIC_PYTHON} -m unittest -v test_baselines.FrozenEstimates
            test_baselines.TableMetrics TIMEOUT 120)
  aic_script_test(scripts.run_baselines_writes_the_table_and_overlays
    COMMAND ${AIC_PYTHON} -m unittest -v test_baselines.RunBaselines TIMEOUT 300)
  aic_script_test(scripts.payload_monte_carlo_writes_its_figure_outside_the_source_tree
    COMMAND ${AIC_PYTHON} -m unittest -v test_payload_monte_carlo TIMEOUT 300)
  aic_script_test(scripts.robust_table_rows_match_their_traces
    COMMAND ${AIC_PYTHON} -m unittest -v test_robust_table TIMEOUT 300)
  aic_script_test(scripts.mujoco_table_rows_match_their_traces
    COMMAND ${AIC_PYTHON} -m unittest -v test_mujoco_table TIMEOUT 300)
  aic_script_test(scripts.free_space_drift_rows_match_their_traces_and_the_remedy_holds_x_fe
    COMMAND ${AIC_PYTHON} -m unittest -v test_free_space_drift TIMEOUT 300)
  aic_script_test(scripts.boundaries_table_rows_are_the_brackets_of_their_searches
    COMMAND ${AIC_PYTHON} -m unittest -v test_boundaries_table TIMEOUT 600)
  aic_script_test(scripts.digital_table_rows_match_their_traces_with_a_verdict_each
    COMMAND ${AIC_PYTHON} -m unittest -v test_digital_table TIMEOUT 300)
  aic_script_test(scripts.discretization_table_rows_match_their_traces
    COMMAND ${AIC_PYTHON} -m unittest -v test_discretization_table TIMEOUT 300)
  aic_script_test(scripts.sweep_verdicts_replicate_statistics_and_bisection
    COMMAND ${AIC_PYTHON} -m unittest -v test_verdict_sweep TIMEOUT 120)
  # Runs the sweeps of configs/sweeps/ as dry runs: they parse and every key exists.
  aic_script_test(scripts.shipped_sweep_files_are_valid
    COMMAND ${AIC_PYTHON} -m unittest -v test_shipped_sweeps TIMEOUT 60)
endif()
