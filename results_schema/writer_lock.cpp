#include "results_schema/writer_lock.hpp"

#include "results_schema/sqlite_db.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace cavopt {

namespace {
// The database's canonical path; for a file not made yet, its folder's.
std::string CanonicalPath(const std::string& db_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(db_path, ec)) return fs::canonical(db_path).string();
  const fs::path p = fs::absolute(db_path);
  return (fs::canonical(p.parent_path()) / p.filename()).string();
}
}  // namespace

WriterLock::WriterLock(const std::string& db_path) {
  const std::string real = CanonicalPath(db_path);
  struct stat st {};
  if (stat(real.c_str(), &st) == 0 && st.st_nlink > 1)
    throw std::runtime_error(db_path + " has " + std::to_string(st.st_nlink) +
                             " names (hard links); a results database must have one name,"
                             " since SQLite keeps its WAL beside the name");
  const std::string lock = real + ".lock";
  fd_ = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    // A folder this user cannot write, or a full disk: the store is
    // unavailable (exit 3 and what to do), not the input wrong.
    const int e = errno;
    const std::string what = "cannot create the writer lock " + lock + ": " + std::strerror(e);
    if (e == EROFS || e == EACCES || e == EPERM) throw SqliteError(what, SQLITE_READONLY);
    if (e == ENOSPC || e == EDQUOT) throw SqliteError(what, SQLITE_FULL);
    throw std::runtime_error(what);
  }
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    close(fd_);
    fd_ = -1;
    throw std::runtime_error(
        e == EWOULDBLOCK
            ? db_path + " is being written by another cavopt (run or solve --db)" +
                  (real == db_path ? std::string() : ", as " + real) +
                  "; one writer per database file"
            : "cannot lock " + lock + ": " + std::strerror(e));
  }
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace cavopt
