# The case layer: case parameters under their user-facing names, their
# validation, identity hashing and serialization (JSON, CSV fields), and the
# declared result records. Above the numerical core, below the store.
add_library(cavopt_case
  case_spec.cpp
  case_bounds.cpp
  csv_format.cpp
  sha256.cpp
  solution_json.cpp
  result_records.cpp
)
target_include_directories(cavopt_case PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cavopt_case PRIVATE ${CAVOPT_WARNINGS})
target_link_libraries(cavopt_case PUBLIC cavopt_core nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::NETTLE)
