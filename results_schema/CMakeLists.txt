# The schema's SQL files are the source of truth; they are compiled into the
# program so a database can be created or migrated with nothing else at hand.
file(GLOB CAVOPT_MIGRATION_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sql/*.sql)
list(SORT CAVOPT_MIGRATION_FILES)
set(CAVOPT_MIGRATIONS "")
foreach(f ${CAVOPT_MIGRATION_FILES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
  file(READ ${f} sql_text)
  get_filename_component(sql_name ${f} NAME)
  string(APPEND CAVOPT_MIGRATIONS "    {\"${sql_name}\", R\"cavopt_sql(${sql_text})cavopt_sql\"},\n")
endforeach()
configure_file(schema_sql.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/results_schema/schema_sql.hpp @ONLY)

add_library(cavopt_store
  sqlite_db.cpp
  schema_migrations.cpp
  results_writer.cpp
  database_merge.cpp
  results_reader.cpp
  record_io.cpp
  job_state.cpp
  writer_lock.cpp
  csv_export.cpp
  replace_file.cpp
  search_records.cpp
)
target_include_directories(cavopt_store PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_options(cavopt_store PRIVATE ${CAVOPT_WARNINGS})
target_link_libraries(cavopt_store PUBLIC cavopt_case PkgConfig::SQLITE3)
