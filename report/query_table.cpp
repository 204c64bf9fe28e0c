#include "report/query_table.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cavopt {

namespace {
nlohmann::json Cell(const Statement& s, int i, int digits) {
  switch (s.ColumnType(i)) {
    case SQLITE_NULL:
      return nullptr;
    case SQLITE_INTEGER:
      return s.Int(i);
    case SQLITE_FLOAT:
      return RoundedNumber(s.Double(i), digits);
    default:
      return s.Text(i);
  }
}

Statement Bound(const Database& db, const std::string& sql, const std::vector<int64_t>& bindings) {
  Statement s = db.Prepare(sql);
  for (size_t i = 0; i < bindings.size(); ++i) s.Bind(static_cast<int>(i + 1), bindings[i]);
  return s;
}
}  // namespace

nlohmann::json RoundedNumber(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  // The shortest text that reads back as this double is what the JSON
  // writer prints, so the rounded value costs only its digits.
  return std::strtod(text, nullptr);
}

nlohmann::json QueryTable(const Database& db, const std::string& sql,
                          const std::vector<int64_t>& bindings, int digits) {
  Statement s = Bound(db, sql, bindings);
  nlohmann::json columns = nlohmann::json::array(), rows = nlohmann::json::array();
  for (int i = 0; i < s.ColumnCount(); ++i) columns.push_back(s.ColumnName(i));
  while (s.Step()) {
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < s.ColumnCount(); ++i) row.push_back(Cell(s, i, digits));
    rows.push_back(std::move(row));
  }
  return {{"columns", std::move(columns)}, {"rows", std::move(rows)}};
}

nlohmann::json QueryColumn(const Database& db, const std::string& sql,
                           const std::vector<int64_t>& bindings, int digits) {
  Statement s = Bound(db, sql, bindings);
  nlohmann::json out = nlohmann::json::array();
  while (s.Step()) out.push_back(Cell(s, 0, digits));
  return out;
}

nlohmann::json QuerySeries(const Database& db, const std::string& sql,
                           const std::vector<int64_t>& bindings, int digits) {
  Statement s = Bound(db, sql, bindings);
  nlohmann::json out = nlohmann::json::object();
  for (int i = 0; i < s.ColumnCount(); ++i) out[s.ColumnName(i)] = nlohmann::json::array();
  while (s.Step()) {
    for (int i = 0; i < s.ColumnCount(); ++i) out[s.ColumnName(i)].push_back(Cell(s, i, digits));
  }
  return out;
}

}  // namespace cavopt
