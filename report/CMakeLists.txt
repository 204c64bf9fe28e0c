# The HTML report. Its plotting library comes from the npm registry at the
# version package-lock.json pins (installed by scripts/install-deps.sh into
# report/node_modules), copied beside the program (build/share/cavopt,
# P/share/cavopt when installed) and read from there when a report is
# written; the page's own script and style are compiled in.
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
set(CAVOPT_PLOTLY_BUNDLE plotly-basic.min.js)
target_compile_definitions(cavopt_report PRIVATE
  CAVOPT_ASSETS_FROM_BIN="${CAVOPT_ASSETS_FROM_BIN}"
  CAVOPT_PLOTLY_BUNDLE="${CAVOPT_PLOTLY_BUNDLE}"
  CAVOPT_VERSION="${PROJECT_VERSION}")

# The same layout in the build tree: build/cli/cavopt reads build/share/cavopt.
set(CAVOPT_PLOTLY_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/plotly.js-basic-dist-min/${CAVOPT_PLOTLY_BUNDLE})
cmake_path(ABSOLUTE_PATH CAVOPT_ASSETS_FROM_BIN BASE_DIRECTORY ${PROJECT_BINARY_DIR}/cli NORMALIZE
           OUTPUT_VARIABLE CAVOPT_BUILD_ASSETS)
if(EXISTS ${CAVOPT_PLOTLY_SOURCE})
  add_custom_command(
    OUTPUT ${CAVOPT_BUILD_ASSETS}/${CAVOPT_PLOTLY_BUNDLE}
    COMMAND ${CMAKE_COMMAND} -E copy ${CAVOPT_PLOTLY_SOURCE} ${CAVOPT_BUILD_ASSETS}/${CAVOPT_PLOTLY_BUNDLE}
    DEPENDS ${CAVOPT_PLOTLY_SOURCE}
    COMMENT "Copying the report's plotting library beside the program")
  add_custom_target(cavopt_report_assets ALL DEPENDS ${CAVOPT_BUILD_ASSETS}/${CAVOPT_PLOTLY_BUNDLE})
  add_dependencies(cavopt_report cavopt_report_assets)
  install(FILES ${CAVOPT_PLOTLY_SOURCE} DESTINATION ${CMAKE_INSTALL_DATADIR}/cavopt)
else()
  message(WARNING "${CAVOPT_PLOTLY_SOURCE} is missing (run scripts/install-deps.sh, then configure"
                  " again): cavopt report will need --plotting-library")
endif()
target_link_libraries(cavopt_report PUBLIC cavopt_store nlohmann_json::nlohmann_json)
