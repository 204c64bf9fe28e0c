// A SELECT's result as a column-oriented JSON table, {"columns": [...],
// "rows": [[...], ...]}: the shape the report's page reads. Numbers are kept
// to a given number of significant digits, which is all a plot or a table
// cell shows and keeps the page small.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results_schema/sqlite_db.hpp"

namespace cavopt {

/// A number rounded to `digits` significant digits (exact for integers
/// and for non-finite values, which become null).
nlohmann::json RoundedNumber(double v, int digits);

/// Runs `sql` with `bindings` as ?1, ?2, ... (integers) and returns its rows.
nlohmann::json QueryTable(const Database& db, const std::string& sql,
                          const std::vector<int64_t>& bindings = {}, int digits = 7);

/// One column of a query as an array (the first column), e.g. a series.
nlohmann::json QueryColumn(const Database& db, const std::string& sql,
                           const std::vector<int64_t>& bindings = {}, int digits = 7);

/// The columns of a query as {"name": [values...], ...}: a plot's series.
nlohmann::json QuerySeries(const Database& db, const std::string& sql,
                           const std::vector<int64_t>& bindings = {}, int digits = 6);

}  // namespace cavopt
