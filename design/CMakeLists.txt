# Design searches over case parameters (issue 36): NLopt's algorithms and a
# feasibility bisection replayed against stored evaluations. Below the
# sweep, knows nothing of the vehicle, the case table or the store.
add_library(cavopt_design
  search_problem.cpp
  optimize_search.cpp
  frontier_search.cpp
)
target_include_directories(cavopt_design PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cavopt_design PRIVATE ${CAVOPT_WARNINGS})
target_link_libraries(cavopt_design PUBLIC NLopt::nlopt)
