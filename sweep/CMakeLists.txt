add_library(cavopt_sweep
  study_file.cpp
  study_search.cpp
  search_block.cpp
  design_case_source.cpp
  seed_planner.cpp
  study_plan.cpp
  study_shards.cpp
  job_kinds.cpp
  optimize_job.cpp
  guidance_job.cpp
  worker_process.cpp
  worker_job.cpp
  start_kind.cpp
  first_solve.cpp
  imported_starts.cpp
  case_source.cpp
  polish_history.cpp
  sweep_runner.cpp
  sweep_cases.cpp
  sweep_rounds.cpp
  trend_check.cpp
  slurm_submit.cpp
)
target_include_directories(cavopt_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cavopt_sweep PRIVATE ${CAVOPT_WARNINGS})
target_link_libraries(cavopt_sweep PUBLIC cavopt_store cavopt_design PRIVATE toml11::toml11)
