// One writing program per database file, whatever name reaches it. The lock
// is an exclusive flock(2) on a sidecar file named after the database's
// canonical path (`<canonical path>.lock`), so a symlink meets the same lock;
// a database with more than one hard link is refused (SQLite keeps its WAL
// beside the *name*, so two names would mean two WALs for one database).
// `cavopt run` and `cavopt solve --db` hold it while they write; a run's
// worker processes write under their parent's lock. The lock dies with the
// process, so a killed run never leaves a stale one.
//
// Why a sidecar and not the database file itself: closing any descriptor of
// a file drops every POSIX lock this process holds on it, SQLite's included,
// so a lock descriptor on the database would break other connections of the
// same process when it is released.
#pragma once

#include <string>

namespace cavopt {

class WriterLock {
 public:
  /// Takes the lock; throws std::runtime_error, naming the file, if another
  /// program holds it or the database has several hard links.
  explicit WriterLock(const std::string& db_path);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace cavopt
