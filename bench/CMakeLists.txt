find_package(benchmark REQUIRED)
add_executable(cavopt_bench core_bench.cpp study_bench.cpp mesh_bench.cpp
  mumps_counter.cpp report_bench.cpp kkt_bench.cpp footprint_bench.cpp)
target_compile_options(cavopt_bench PRIVATE ${CAVOPT_WARNINGS})
target_include_directories(cavopt_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cavopt_bench PRIVATE cavopt_core cavopt_sweep cavopt_report benchmark::benchmark)
# footprint_bench.cpp runs studies whose workers are the built program.
target_compile_definitions(cavopt_bench PRIVATE CAVOPT_BINARY="$<TARGET_FILE:cavopt>")
add_dependencies(cavopt_bench cavopt)
# mumps_counter.cpp wraps MUMPS's C entry point; the real one is found with
# dlsym(RTLD_NEXT) (in glibc's libc since 2.34; -ldl for older ones).
target_link_libraries(cavopt_bench PRIVATE ${CMAKE_DL_LIBS})
