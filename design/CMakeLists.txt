# Design searches over case parameters (issue 36): NLopt's algorithms, a
# feasibility bisection and an adaptive curve sampler (issue 38), replayed
# against stored evaluations. Below the
# sweep, knows nothing of the vehicle, the case table or the store.
add_library(cavopt_design
  search_problem.cpp
  optimize_search.cpp
  frontier_search.cpp
  adaptive_sampler.cpp
)
target_include_directories(cavopt_design PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cavopt_design PRIVATE ${CAVOPT_WARNINGS})
target_link_libraries(cavopt_design PUBLIC NLopt::nlopt)
