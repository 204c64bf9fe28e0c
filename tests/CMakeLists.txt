find_package(GTest REQUIRED)
include(GoogleTest)

function(cavopt_test name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${CAVOPT_WARNINGS})
  target_link_libraries(${name} PRIVATE cavopt_core GTest::gtest GTest::gtest_main)
  # One BLAS thread per test process: ctest runs two at once on two cores.
  # A test that skips itself (GTEST_SKIP: no root to mount, no gnuplot) shows
  # as skipped in ctest's summary, not as passed.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900 ENVIRONMENT OPENBLAS_NUM_THREADS=1
                                  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

cavopt_test(core_unit_tests
  core/lgl_test.cpp
  core/barycentric_interpolant_test.cpp
  core/jet_test.cpp
  core/boundary_geometry_test.cpp
  core/cav_model_test.cpp
  core/cav_transcription_test.cpp
  core/nlp_structure_test.cpp
  core/trapezoidal_transcription_test.cpp
  core/trapezoidal_staged_solve_test.cpp
  core/derived_outputs_test.cpp
  core/rk4_propagator_test.cpp
  core/aero_scale_estimator_test.cpp
  core/ipopt_solver_test.cpp
  core/deadline_runner_test.cpp
  core/continuation_test.cpp
  core/initial_guess_test.cpp
  core/segmented_mesh_test.cpp
  core/costate_estimate_test.cpp
)
cavopt_test(design_tests design/optimize_search_test.cpp design/frontier_search_test.cpp
            design/adaptive_sampler_test.cpp)
target_link_libraries(design_tests PRIVATE cavopt_design)
cavopt_test(kkt_tests kkt/ldlt_factorization_test.cpp kkt/hsl_ma57_interface_test.cpp
            kkt/threaded_factorization_test.cpp)
# Our factorization as Ipopt's linear solver, beside MUMPS (issue 32).
cavopt_test(kkt_ipopt_tests core/kkt_linear_solver_test.cpp core/kkt_case_solve_test.cpp)
cavopt_test(case_tests case/case_spec_test.cpp case/case_bounds_test.cpp case/sha256_test.cpp case/sensitivity_units_test.cpp)
target_link_libraries(case_tests PRIVATE cavopt_case)
cavopt_test(core_solve_tests core/case_solver_test.cpp core/guidance_simulation_test.cpp
  core/adaptive_mesh_test.cpp core/cost_sensitivity_test.cpp core/limit_path_test.cpp
  core/moved_target_test.cpp core/reach_check_test.cpp
  core/heat_check_test.cpp)
target_link_libraries(core_solve_tests PRIVATE cavopt_case)
cavopt_test(cli_tests cli/solve_command_test.cpp cli/export_command_test.cpp cli/study_commands_test.cpp
  cli/hardening_test.cpp cli/cluster_commands_test.cpp)
target_link_libraries(cli_tests PRIVATE cavopt_store)
target_compile_definitions(cli_tests PRIVATE CAVOPT_BINARY="$<TARGET_FILE:cavopt>"
  CAVOPT_STUDIES="${PROJECT_SOURCE_DIR}/studies"
  CAVOPT_SWEEP_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/sweep/fixtures")
add_dependencies(cli_tests cavopt)
cavopt_test(store_tests
  results_schema/results_writer_test.cpp
  results_schema/csv_export_test.cpp
  results_schema/schema_migrations_test.cpp
  results_schema/record_io_test.cpp
  results_schema/read_only_mount_test.cpp
  results_schema/database_merge_test.cpp
  results_schema/transcription_seam_test.cpp
  results_schema/replace_file_test.cpp
)
target_link_libraries(store_tests PRIVATE cavopt_store)
target_compile_definitions(store_tests PRIVATE
  CAVOPT_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/results_schema/fixtures")
cavopt_test(sweep_tests
  sweep/study_file_test.cpp
  sweep/study_search_test.cpp
  sweep/design_case_source_test.cpp
  sweep/adaptive_sweep_test.cpp
  sweep/footprint_test.cpp
  sweep/seed_planner_test.cpp
  sweep/sweep_runner_test.cpp
  sweep/study_shards_test.cpp
  sweep/guidance_job_test.cpp
  sweep/worker_job_test.cpp
  sweep/worker_process_test.cpp
  sweep/job_kinds_test.cpp
  sweep/store_faults_test.cpp
  sweep/study_limits_test.cpp
  sweep/search_policy_test.cpp
  sweep/crash_independence_test.cpp
  sweep/trend_check_test.cpp
  sweep/case_source_test.cpp
  sweep/first_solve_test.cpp
  sweep/polish_history_test.cpp
  sweep/imported_starts_test.cpp
  sweep/study_upgrade_test.cpp
  sweep/slurm_submit_test.cpp
)
target_link_libraries(sweep_tests PRIVATE cavopt_sweep)
target_compile_definitions(sweep_tests PRIVATE
  CAVOPT_SWEEP_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/sweep/fixtures"
  CAVOPT_BINARY="$<TARGET_FILE:cavopt>")
add_dependencies(sweep_tests cavopt)

# The report scripts (Python with Debian's matplotlib) against a real run.
add_test(NAME scripts.report_scripts
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report_scripts_test.py
                 $<TARGET_FILE:cavopt> ${CMAKE_CURRENT_SOURCE_DIR}/sweep/fixtures/small_n30.toml)
set_tests_properties(scripts.report_scripts PROPERTIES TIMEOUT 300 ENVIRONMENT OPENBLAS_NUM_THREADS=1)
# The footprint checks (issue 37) on footprints whose answers are known.
add_test(NAME scripts.check_footprint
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_footprint_test.py)
# The heat check's approaches of a frontier point, as the design tables read them (issue 36).
add_test(NAME scripts.heat_approaches
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/heat_approaches_test.py)

# The HTML report: its data and page (C++), then the page of a real run in
# headless Chromium (Debian's), driven by playwright-core from report/'s npm lock.
cavopt_test(report_tests report/report_data_test.cpp)
target_link_libraries(report_tests PRIVATE cavopt_report)
add_test(NAME report.page
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/report_page_test.py
                 $<TARGET_FILE:cavopt> ${CMAKE_CURRENT_SOURCE_DIR}/report/fixtures/report_small.toml
                 ${PROJECT_SOURCE_DIR}/report ${CMAKE_CURRENT_BINARY_DIR}/report-page)
set_tests_properties(report.page PROPERTIES TIMEOUT 600 ENVIRONMENT OPENBLAS_NUM_THREADS=1)

# Installed to a temporary prefix, the program runs a study, exports it and
# writes its report from another folder (issue 31).
add_test(NAME cli.install
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_COMMAND})
set_tests_properties(cli.install PROPERTIES TIMEOUT 300)

# The layering of docs/architecture.md, checked on the sources.
add_test(NAME architecture.layering
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/layering_test.sh ${PROJECT_SOURCE_DIR})
# Its parameter-table checks fail on a literal planted in a copy of the sources.
add_test(NAME architecture.layering_plant
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/layering_plant_test.sh ${PROJECT_SOURCE_DIR})
# No function over 120 lines in core/ or sweep/ (issue 31).
add_test(NAME architecture.function_length
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_function_length.py --limit 120 core sweep
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The check fails on a planted 121-line function and passes a 120-line one.
add_test(NAME architecture.function_length_plant
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/function_length_plant_test.sh ${PROJECT_SOURCE_DIR})

# A few hundred mutants of a valid study file through `cavopt validate`.
add_test(NAME sweep.validate_fuzz
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep/validate_fuzz_test.py
                 $<TARGET_FILE:cavopt> 300)
set_tests_properties(sweep.validate_fuzz PROPERTIES TIMEOUT 600)

# A real single-node Slurm cluster (munge, slurmctld, slurmd), started and
# stopped by the tests themselves, for `cavopt submit` (issue 14). Private:
# its configuration and state in one folder, its own ports.
set(CAVOPT_TEST_SLURM_DIR /tmp/cavopt-test-slurm)
add_test(NAME cluster.start COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_cluster.sh start)
add_test(NAME cluster.stop COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_cluster.sh stop)
set_tests_properties(cluster.start PROPERTIES FIXTURES_SETUP slurm
                     ENVIRONMENT CAVOPT_TEST_SLURM_DIR=${CAVOPT_TEST_SLURM_DIR})
set_tests_properties(cluster.stop PROPERTIES FIXTURES_CLEANUP slurm
                     ENVIRONMENT CAVOPT_TEST_SLURM_DIR=${CAVOPT_TEST_SLURM_DIR})
add_test(NAME cluster.submit
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster/submit_test.py
                 $<TARGET_FILE:cavopt> ${CMAKE_CURRENT_SOURCE_DIR}/cluster/twelve_n30.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/cluster-submit)
set_tests_properties(cluster.submit PROPERTIES FIXTURES_REQUIRED slurm RESOURCE_LOCK slurm TIMEOUT 1500
                     SKIP_RETURN_CODE 77
                     ENVIRONMENT "OPENBLAS_NUM_THREADS=1;SLURM_CONF=${CAVOPT_TEST_SLURM_DIR}/slurm.conf")
