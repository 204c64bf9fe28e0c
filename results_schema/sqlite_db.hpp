// A thin RAII layer over the SQLite C API: a connection, prepared statements
// and transactions. Errors throw SqliteError naming the database and the SQL.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cavopt {

class SqliteError : public std::runtime_error {
 public:
  explicit SqliteError(const std::string& what, int code = 0)
      : std::runtime_error(what), code_(code) {}
  /// SQLite's primary result code (SQLITE_BUSY, SQLITE_FULL, ...); 0 if none.
  int code() const { return code_; }
  /// The database could not be reached or written (busy, locked, full, an
  /// I/O error, read-only): nothing is wrong with the data or the solve,
  /// and a later attempt may succeed.
  bool IsUnavailable() const;
  /// SQLite's words for the code ("database or disk is full"), without the
  /// statement; what() when there is no code.
  std::string Reason() const;
  /// What the user can do about an unavailable database ("free space on its
  /// disk", ...).
  std::string Remedy() const;

 private:
  int code_ = 0;
};

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql);
  Statement(Statement&&) noexcept = default;
  Statement& operator=(Statement&&) noexcept = default;

  Statement& Bind(int i, double v);
  Statement& Bind(int i, int64_t v);
  Statement& Bind(int i, int v) { return Bind(i, static_cast<int64_t>(v)); }
  Statement& Bind(int i, const std::string& v);
  Statement& Bind(int i, const char* v) { return Bind(i, std::string(v)); }
  Statement& Bind(int i, const std::optional<double>& v);
  Statement& BindNull(int i);
  Statement& BindBlob(int i, const std::vector<double>& v);
  /// 1-based index of a named parameter (":name").
  int ParameterIndex(const char* name) const;

  /// Steps once: true if a row is available, false when done.
  bool Step();
  /// Steps to completion (a statement that returns no rows).
  void Run();
  void Reset();

  int ColumnCount() const;
  std::string ColumnName(int i) const;
  bool IsNull(int i) const;
  double Double(int i) const;
  int64_t Int(int i) const;
  std::string Text(int i) const;
  std::optional<double> OptionalDouble(int i) const;
  std::vector<double> Blob(int i) const;
  int ColumnType(int i) const;  // SQLITE_INTEGER, SQLITE_FLOAT, ...

 private:
  struct Finalizer {
    void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
  };
  void Check(int rc, const char* what) const;
  sqlite3* db_;
  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
};

class Database {
 public:
  /// kImmutable: read-only for a file nobody can write (a read-only mount):
  /// SQLite then reads it without the WAL's shared memory, which it cannot create.
  enum class Mode { kReadWrite, kReadOnly, kImmutable };
  /// Opens (creating it in kReadWrite mode) with foreign keys on, a busy
  /// timeout (waiting for another writer's lock that long, then SQLITE_BUSY)
  /// and, for writers, WAL journaling.
  explicit Database(const std::string& path, Mode mode = Mode::kReadWrite,
                    double busy_timeout_s = kDefaultBusyTimeoutS);
  static constexpr double kDefaultBusyTimeoutS = 30.0;
  /// Copies every committed transaction from the WAL into the database file
  /// itself and empties the WAL: the .db file then holds all on its own.
  /// False if a reader's open transaction kept part of it in the WAL.
  bool Checkpoint();

  void Exec(const std::string& sql);
  Statement Prepare(const std::string& sql) const;
  int64_t LastInsertId() const;
  int UserVersion() const;
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_.get(); }

 private:
  struct Closer {
    void operator()(sqlite3* d) const { sqlite3_close_v2(d); }
  };
  std::string path_;
  int busy_timeout_ms_ = 30000;
  std::unique_ptr<sqlite3, Closer> db_;
};

/// BEGIN IMMEDIATE ... COMMIT; rolled back if destroyed uncommitted (an
/// exception on the way) so no partial write is ever visible.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit();

 private:
  Database& db_;
  bool done_ = false;
};

/// Current UTC time, ISO 8601 with milliseconds.
std::string UtcNow();

}  // namespace cavopt
