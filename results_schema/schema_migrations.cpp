#include "results_schema/schema_migrations.hpp"

#include <string>

#include "results_schema/schema_sql.hpp"

namespace cavopt {

int LatestSchemaVersion() { return static_cast<int>(std::size(schema_sql::kMigrations)); }

void MigrateSchema(Database& db, int target) {
  const int latest = LatestSchemaVersion();
  if (target < 0) target = latest;
  const int version = db.UserVersion();
  if (version > latest)
    throw SqliteError(db.path() + ": schema version " + std::to_string(version) +
                      " is newer than this cavopt's " + std::to_string(latest) +
                      "; use a newer cavopt");
  if (version >= target) return;  // the common case takes no lock
  if (version == 0) {
    Statement s = db.Prepare("SELECT count(*) FROM sqlite_schema");
    s.Step();
    if (s.Int(0) != 0)
      throw SqliteError(db.path() + ": not a cavopt results database (user_version 0, not empty)");
  }
  // Each step re-reads the version inside its write transaction, so two
  // processes opening a new database at once do not both apply a migration.
  for (;;) {
    Transaction t(db);
    const int v = db.UserVersion() + 1;
    if (v > target) break;
    db.Exec(std::string(schema_sql::kMigrations[v - 1].second));
    db.Exec("PRAGMA user_version = " + std::to_string(v));
    t.Commit();
  }
}

void CheckSchemaCurrent(Database& db) {
  const int latest = LatestSchemaVersion();
  const int version = db.UserVersion();
  if (version == latest) return;
  if (version > latest)
    throw SqliteError(db.path() + ": schema version " + std::to_string(version) +
                      " is newer than this cavopt's " + std::to_string(latest) +
                      "; use a newer cavopt");
  if (version <= 0) {
    Statement s = db.Prepare("SELECT count(*) FROM sqlite_schema");
    s.Step();
    throw SqliteError(db.path() + (s.Int(0) == 0 ? ": an empty database, not a cavopt results database"
                                                  : ": not a cavopt results database (user_version " +
                                                        std::to_string(version) + ")"));
  }
  throw SqliteError(db.path() + ": schema version " + std::to_string(version) +
                    " is older than this cavopt's " + std::to_string(latest) +
                    "; migrate it with `cavopt migrate --db " + db.path() +
                    "` (run and solve --db migrate too)");
}

}  // namespace cavopt
