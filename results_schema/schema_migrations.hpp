// The versioned schema (PRAGMA user_version) and its forward migrations,
// results_schema/sql/NNN_*.sql applied in order, each in one transaction.
#pragma once

#include "results_schema/sqlite_db.hpp"

namespace cavopt {

/// The schema version this build writes.
int LatestSchemaVersion();

/// Brings the database to `target` (default: the latest). A new, empty file
/// gets the whole schema. Throws SqliteError if the database is newer than
/// this build or is not a cavopt database.
void MigrateSchema(Database& db, int target = -1);

/// For readers: throws SqliteError unless the database is at this build's
/// version (an older one names `cavopt migrate`, which brings it forward).
void CheckSchemaCurrent(Database& db);

}  // namespace cavopt
