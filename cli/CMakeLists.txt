add_executable(cavopt main.cpp case_flags.cpp solve_command.cpp export_command.cpp study_commands.cpp guide_command.cpp cluster_commands.cpp
  report_command.cpp blas_kernel.cpp)
target_compile_options(cavopt PRIVATE ${CAVOPT_WARNINGS})
target_link_libraries(cavopt PRIVATE cavopt_core cavopt_case cavopt_store cavopt_sweep cavopt_report CLI11::CLI11)
install(TARGETS cavopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
