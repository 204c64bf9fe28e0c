#include "results_schema/sqlite_db.hpp"

#include <chrono>
#include <cstring>
#include <filesystem>
#include <ctime>

namespace cavopt {

std::string SqliteError::Reason() const {
  return code_ ? sqlite3_errstr(code_) : what();
}

std::string SqliteError::Remedy() const {
  switch (code_ & 0xff) {
    case SQLITE_FULL: return "free space on its disk";
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
      return "make it and its folder writable by this user (SQLite writes its -wal and -shm"
             " files beside it)";
    case SQLITE_BUSY:
    case SQLITE_LOCKED: return "let the program that holds its write lock finish";
    case SQLITE_IOERR: return "check the disk it is on";
    default: return "remove the cause";
  }
}

bool SqliteError::IsUnavailable() const {
  switch (code_ & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
    case SQLITE_FULL:
    case SQLITE_IOERR:
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
    case SQLITE_PROTOCOL:
      return true;
    default:
      return false;
  }
}

Statement::Statement(sqlite3* db, const std::string& sql) : db_(db) {
  sqlite3_stmt* s = nullptr;
  const char* tail = nullptr;
  const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &s, &tail);
  stmt_.reset(s);
  if (rc != SQLITE_OK)
    throw SqliteError(std::string("cannot prepare SQL (") + sqlite3_errmsg(db) + "): " + sql,
                      sqlite3_extended_errcode(db));
  // One statement only: text after it (a `;` and more) would be ignored.
  if (tail && std::string(tail).find_first_not_of(" \t\r\n;") != std::string::npos)
    throw SqliteError("one SQL statement expected, found more after ';': " + sql, SQLITE_MISUSE);
}

void Statement::Check(int rc, const char* what) const {
  if (rc == SQLITE_OK) return;
  throw SqliteError(std::string(what) + " failed (" + sqlite3_errmsg(db_) + ") in: " +
                        sqlite3_sql(stmt_.get()),
                    sqlite3_extended_errcode(db_));
}

Statement& Statement::Bind(int i, double v) {
  Check(sqlite3_bind_double(stmt_.get(), i, v), "bind");
  return *this;
}
Statement& Statement::Bind(int i, int64_t v) {
  Check(sqlite3_bind_int64(stmt_.get(), i, v), "bind");
  return *this;
}
Statement& Statement::Bind(int i, const std::string& v) {
  Check(sqlite3_bind_text(stmt_.get(), i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT),
        "bind");
  return *this;
}
Statement& Statement::Bind(int i, const std::optional<double>& v) {
  return v ? Bind(i, *v) : BindNull(i);
}
Statement& Statement::BindNull(int i) {
  Check(sqlite3_bind_null(stmt_.get(), i), "bind");
  return *this;
}
Statement& Statement::BindBlob(int i, const std::vector<double>& v) {
  // x86-64 and aarch64 are little-endian; the format is documented as such.
  Check(sqlite3_bind_blob(stmt_.get(), i, v.data(), static_cast<int>(v.size() * sizeof(double)),
                          SQLITE_TRANSIENT),
        "bind");
  return *this;
}
int Statement::ParameterIndex(const char* name) const {
  const int i = sqlite3_bind_parameter_index(stmt_.get(), name);
  if (i == 0) throw SqliteError(std::string("no SQL parameter ") + name);
  return i;
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Check(rc, "step");
  return false;
}
void Statement::Run() {
  while (Step()) {
  }
  Reset();
}
void Statement::Reset() {
  sqlite3_reset(stmt_.get());
  sqlite3_clear_bindings(stmt_.get());
}

int Statement::ColumnCount() const { return sqlite3_column_count(stmt_.get()); }
std::string Statement::ColumnName(int i) const { return sqlite3_column_name(stmt_.get(), i); }
int Statement::ColumnType(int i) const { return sqlite3_column_type(stmt_.get(), i); }
bool Statement::IsNull(int i) const { return ColumnType(i) == SQLITE_NULL; }
double Statement::Double(int i) const { return sqlite3_column_double(stmt_.get(), i); }
int64_t Statement::Int(int i) const { return sqlite3_column_int64(stmt_.get(), i); }
std::string Statement::Text(int i) const {
  const unsigned char* t = sqlite3_column_text(stmt_.get(), i);
  return t ? std::string(reinterpret_cast<const char*>(t),
                         static_cast<size_t>(sqlite3_column_bytes(stmt_.get(), i)))
           : std::string();
}
std::optional<double> Statement::OptionalDouble(int i) const {
  if (IsNull(i)) return std::nullopt;
  return Double(i);
}
std::vector<double> Statement::Blob(int i) const {
  const void* p = sqlite3_column_blob(stmt_.get(), i);
  const int bytes = sqlite3_column_bytes(stmt_.get(), i);
  std::vector<double> v(static_cast<size_t>(bytes) / sizeof(double));
  if (p && !v.empty()) std::memcpy(v.data(), p, v.size() * sizeof(double));
  return v;
}

Database::Database(const std::string& path, Mode mode, double busy_timeout_s) : path_(path) {
  // A FIFO or a device would block SQLite's first read forever (issue 33,
  // item 9: merge with a FIFO shard, migrate --db FIFO hung).
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw SqliteError("not a regular file: " + path);
  sqlite3* d = nullptr;
  int flags = mode == Mode::kReadWrite ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE
                                       : SQLITE_OPEN_READONLY;
  std::string name = path;
  if (mode == Mode::kImmutable) {
    flags |= SQLITE_OPEN_URI;
    name = "file:";
    for (const char c : path) {  // a URI path: %-escape what would end it
      if (c == '%' || c == '?' || c == '#') {
        char esc[4];
        std::snprintf(esc, sizeof esc, "%%%02X", static_cast<unsigned char>(c));
        name += esc;
      } else {
        name += c;
      }
    }
    name += "?immutable=1";
  }
  const int rc = sqlite3_open_v2(name.c_str(), &d, flags, nullptr);
  db_.reset(d);
  if (rc != SQLITE_OK)
    throw SqliteError("cannot open database " + path + ": " +
                          (d ? sqlite3_errmsg(d) : sqlite3_errstr(rc)),
                      rc);
  busy_timeout_ms_ = static_cast<int>(busy_timeout_s * 1000);
  sqlite3_busy_timeout(d, busy_timeout_ms_);
  Exec("PRAGMA foreign_keys = ON");
  if (mode == Mode::kReadWrite) {
    // WAL: readers (the sqlite3 shell, an export) never block the run's
    // writer. synchronous = FULL: a committed job survives a power cut too.
    Exec("PRAGMA journal_mode = WAL");
    Exec("PRAGMA synchronous = FULL");
  }
}

void Database::Exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw SqliteError(path_ + ": " + msg + " in: " + sql.substr(0, 200),
                      sqlite3_extended_errcode(db_.get()));
  }
}

bool Database::Checkpoint() {
  // TRUNCATE waits for readers (through the busy handler): a reader that
  // keeps a transaction open (a sqlite3 shell) would hold the run's end for
  // the whole busy timeout. So a short wait, then what can be copied now.
  sqlite3_busy_timeout(db_.get(), 2000);
  int log = 0, done = 0;
  int rc = sqlite3_wal_checkpoint_v2(db_.get(), nullptr, SQLITE_CHECKPOINT_TRUNCATE, &log, &done);
  if (rc == SQLITE_BUSY)
    rc = sqlite3_wal_checkpoint_v2(db_.get(), nullptr, SQLITE_CHECKPOINT_PASSIVE, &log, &done);
  sqlite3_busy_timeout(db_.get(), busy_timeout_ms_);
  if (rc != SQLITE_OK && rc != SQLITE_BUSY)
    throw SqliteError(path_ + ": checkpoint failed (" + sqlite3_errmsg(db_.get()) + ")",
                      sqlite3_extended_errcode(db_.get()));
  return rc == SQLITE_OK && log == done;
}

Statement Database::Prepare(const std::string& sql) const {
  try {
    return Statement(db_.get(), sql);
  } catch (const SqliteError& e) {
    throw SqliteError(path_ + ": " + e.what());
  }
}

int64_t Database::LastInsertId() const { return sqlite3_last_insert_rowid(db_.get()); }

int Database::UserVersion() const {
  Statement s = Prepare("PRAGMA user_version");
  s.Step();
  return static_cast<int>(s.Int(0));
}

Transaction::Transaction(Database& db) : db_(db) { db_.Exec("BEGIN IMMEDIATE"); }
Transaction::~Transaction() {
  if (!done_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}
void Transaction::Commit() {
  db_.Exec("COMMIT");
  done_ = true;
}

std::string UtcNow() {
  using namespace std::chrono;
  const auto now = system_clock::now();
  const std::time_t t = system_clock::to_time_t(now);
  const auto ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, int(ms));
  return buf;
}

}  // namespace cavopt
