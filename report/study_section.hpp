// One study's part of the report: its cases as one table (the case
// parameters that vary over the study, the solution's figures, constraint
// margins, the certificate's verdict, the solver's statistics and, for
// guided flights, the miss and the re-solves), and its failed cases with
// their reasons and the end of their Ipopt logs.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "results_schema/sqlite_db.hpp"

namespace cavopt {

struct StudySectionOptions {
  std::string log_folder;  // the folder attempt.ipopt_log is relative to (the database's)
  int max_log_lines = 40;
};

/// The page's label of every case parameter (from the case table: "q min
/// [kPa]") and every column of the case table ("J", "tf [s]"), by name.
nlohmann::json ColumnLabels();
/// The case table's columns the page's figures table shows, in order.
nlohmann::json FigureColumns();

/// The study's parameters that take more than one value over its cases, in
/// the case table's order: [{"key": "q_min_kpa", "kind": "number"}, ...]
/// (kind: number, integer, boolean or text).
nlohmann::json SweptParameters(const Database& db, int64_t study_id);

/// The case table: one row per case of the study, in the study's order.
nlohmann::json CaseTable(const Database& db, int64_t study_id, const nlohmann::json& swept);

/// Every case that failed or did not converge, with its attempts and the
/// end of the last attempt's Ipopt log.
nlohmann::json FailedCases(const Database& db, int64_t study_id, const StudySectionOptions& options);

/// Attempts of the study's cases (iterations, time, cold or warm): the solver statistics.
nlohmann::json AttemptTable(const Database& db, int64_t study_id);

}  // namespace cavopt
