# The HTML report. Its plotting library comes from the npm registry at the
# version package-lock.json pins (installed by scripts/install-deps.sh into
# report/node_modules, read when a report is written); the page's own
# script and style are compiled in.
set(CAVOPT_REPORT_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js
                         ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css)
set(CAVOPT_REPORT_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp)
add_custom_command(
  OUTPUT ${CAVOPT_REPORT_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${CAVOPT_REPORT_ASSETS_CPP}
          -DJS=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js
          -DCSS=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${CAVOPT_REPORT_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the report's script and style")

add_library(cavopt_report
  query_table.cpp
  log_excerpt.cpp
  trajectory_series.cpp
  study_section.cpp
  report_data.cpp
  html_report.cpp
  ${CAVOPT_REPORT_ASSETS_CPP}
)
target_include_directories(cavopt_report PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cavopt_report PRIVATE ${CAVOPT_WARNINGS})
target_compile_definitions(cavopt_report PRIVATE
  CAVOPT_PLOTTING_LIBRARY="${CMAKE_CURRENT_SOURCE_DIR}/node_modules/plotly.js-basic-dist-min/plotly-basic.min.js"
  CAVOPT_VERSION="${PROJECT_VERSION}")
target_link_libraries(cavopt_report PUBLIC cavopt_store nlohmann_json::nlohmann_json)
