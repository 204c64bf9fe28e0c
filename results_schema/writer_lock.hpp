// One writing program per database file, whatever name reaches it: an
// exclusive flock(2) on the database file itself (its inode), so a symlink
// or a hard link to the same file meets the same lock. `cavopt run` and
// `cavopt solve --db` hold it while they write; a run's worker processes
// write under their parent's lock. The lock dies with the process, so a
// killed run never leaves a stale one.
#pragma once

#include <string>

namespace cavopt {

class WriterLock {
 public:
  /// Takes the lock (creating an empty database file if there is none);
  /// throws std::runtime_error, naming the file, if another program holds it.
  explicit WriterLock(const std::string& db_path);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  // Closed only after every SQLite connection of this process to the file:
  // closing any descriptor of a file drops the process's POSIX locks on it,
  // SQLite's included (the owners declare their connections after the lock).
  int fd_ = -1;
};

}  // namespace cavopt
