// Rows of the declared result records (case/result_records.hpp) written to
// and read from their tables: the column lists come from the field tables,
// so the writer and the reader cannot disagree about order or names.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "case/result_records.hpp"
#include "results_schema/sqlite_db.hpp"

namespace cavopt {

void BindField(Statement& s, int index, const FieldValue& value);
FieldValue ColumnField(const Statement& s, int column);

/// "INSERT INTO table (job_id[, index_column], f1, f2, ...) VALUES (?, ...)".
template <class R>
std::string InsertSql(const std::string& table, const FieldTable<R>& fields,
                      const char* index_column = nullptr) {
  std::string sql = "INSERT INTO " + table + " (job_id";
  std::string marks = "?";
  if (index_column) {
    sql += std::string(", ") + index_column;
    marks += ", ?";
  }
  for (const Field<R>& f : fields) {
    sql += ", " + f.name;
    marks += ", ?";
  }
  return sql + ") VALUES (" + marks + ")";
}

/// One row of `table` for the job.
template <class R>
void InsertRecord(Database& db, const std::string& table, int64_t job_id,
                  const FieldTable<R>& fields, const R& record) {
  Statement s = db.Prepare(InsertSql(table, fields));
  s.Bind(1, job_id);
  for (size_t i = 0; i < fields.size(); ++i) BindField(s, static_cast<int>(i) + 2, fields[i].get(record));
  s.Run();
}

/// Rows of `table` for the job, numbered by `index_column` from 0 (none:
/// the records carry their own key).
template <class R>
void InsertRecords(Database& db, const std::string& table, const char* index_column,
                   int64_t job_id, const FieldTable<R>& fields, const std::vector<R>& records) {
  Statement s = db.Prepare(InsertSql(table, fields, index_column));
  const int first = index_column ? 3 : 2;
  for (size_t r = 0; r < records.size(); ++r) {
    s.Bind(1, job_id);
    if (index_column) s.Bind(2, static_cast<int64_t>(r));
    for (size_t i = 0; i < fields.size(); ++i)
      BindField(s, static_cast<int>(i) + first, fields[i].get(records[r]));
    s.Run();
  }
}

template <class R>
std::string SelectSql(const std::string& table, const FieldTable<R>& fields) {
  std::string sql = "SELECT ";
  for (size_t i = 0; i < fields.size(); ++i) sql += (i ? ", " : "") + fields[i].name;
  return sql + " FROM " + table + " WHERE job_id = ?";
}

/// The job's row of `table`, if any.
template <class R>
std::optional<R> ReadRecord(const Database& db, const std::string& table, int64_t job_id,
                            const FieldTable<R>& fields) {
  Statement s = db.Prepare(SelectSql(table, fields));
  s.Bind(1, job_id);
  if (!s.Step()) return std::nullopt;
  R r;
  for (size_t i = 0; i < fields.size(); ++i) fields[i].set(&r, ColumnField(s, static_cast<int>(i)));
  return r;
}

/// The job's rows of `table`, in `order_by` order.
template <class R>
std::vector<R> ReadRecords(const Database& db, const std::string& table, int64_t job_id,
                           const FieldTable<R>& fields, const std::string& order_by) {
  Statement s = db.Prepare(SelectSql(table, fields) + " ORDER BY " + order_by);
  s.Bind(1, job_id);
  std::vector<R> rows;
  while (s.Step()) {
    R r;
    for (size_t i = 0; i < fields.size(); ++i) fields[i].set(&r, ColumnField(s, static_cast<int>(i)));
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace cavopt
