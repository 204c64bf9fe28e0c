# The sparse symmetric indefinite LDL^T of KKT systems (issue 32): below the
# core, knows nothing of the vehicle or of Ipopt's types.
add_library(cavopt_kkt
  sparse_symmetric.cpp
  ruiz_scaling.cpp
  symbolic_analysis.cpp
  analysis_cache.cpp
  blas_update.cpp
  dense_ldlt.cpp
  front_kernels.cpp
  subtree_partition.cpp
  worker_threads.cpp
  ldlt_factorization.cpp
  hsl_ma57_interface.cpp
)
target_include_directories(cavopt_kkt PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cavopt_kkt PRIVATE ${CAVOPT_WARNINGS})
# The system BLAS (Debian's OpenBLAS) for the large products of the fronts.
find_package(BLAS REQUIRED)
target_link_libraries(cavopt_kkt PUBLIC PkgConfig::EIGEN ${BLAS_LIBRARIES})
# The numeric phase's helper threads (worker_threads.hpp).
find_package(Threads REQUIRED)
target_link_libraries(cavopt_kkt PUBLIC Threads::Threads)
