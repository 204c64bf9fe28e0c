#include "results_schema/writer_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace cavopt {

WriterLock::WriterLock(const std::string& db_path) {
  fd_ = open(db_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot open " + db_path + " for writing: " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    close(fd_);
    fd_ = -1;
    std::error_code ec;
    const std::string real = std::filesystem::canonical(db_path, ec).string();
    throw std::runtime_error(
        e == EWOULDBLOCK
            ? db_path + " is being written by another cavopt (run or solve --db)" +
                  (ec || real == db_path ? std::string() : ", as " + real) +
                  "; one writer per database file"
            : "cannot lock " + db_path + ": " + std::strerror(e));
  }
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace cavopt
