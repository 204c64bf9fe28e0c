add_executable(cavopt main.cpp solve_command.cpp)
target_compile_options(cavopt PRIVATE ${CAVOPT_WARNINGS})
target_link_libraries(cavopt PRIVATE cavopt_core CLI11::CLI11)

