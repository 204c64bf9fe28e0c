add_library(cavopt_core
  boundary_geometry.cpp
  cav_parameters.cpp
  lgl.cpp
  mesh.cpp
  segmented_interpolant.cpp
  mesh_error.cpp
  mesh_refinement.cpp
  barycentric_interpolant.cpp
  trajectory.cpp
  nlp_structure.cpp
  transcription.cpp
  cav_transcription.cpp
  costate_estimate.cpp
  solution_certificate.cpp
  cost_sensitivity.cpp
  ipopt_solver.cpp
  kkt_linear_solver.cpp
  rk4_propagator.cpp
  initial_guess.cpp
  continuation.cpp
  limit_path.cpp
  derived_outputs.cpp
  cav_problem.cpp
  case_solve_stages.cpp
  case_solver.cpp
  aero_scale_estimator.cpp
  guidance_simulation.cpp
)
target_include_directories(cavopt_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cavopt_core PRIVATE ${CAVOPT_WARNINGS})
find_package(Threads REQUIRED)  # the re-solve deadline's worker thread
target_link_libraries(cavopt_core PUBLIC Threads::Threads PkgConfig::EIGEN PkgConfig::IPOPT NLopt::nlopt cavopt_kkt)
