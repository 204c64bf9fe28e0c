#include "results_schema/replace_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <filesystem>
#include <random>
#include <stdexcept>

namespace cavopt {

namespace fs = std::filesystem;

namespace {

// The files SQLite and cavopt keep beside a database.
const char* const kCompanions[] = {"", "-wal", "-shm", "-journal", ".lock"};

// Absolute and normalized, without touching the file system's links: what
// names the same place for a file that may not exist yet.
fs::path Lexical(const std::string& p) {
  std::error_code ec;
  fs::path w = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : w;
}

void CheckNotAnInput(const std::string& path, const std::vector<std::string>& inputs) {
  const fs::path target = Lexical(path);
  std::error_code ec;
  for (const std::string& in : inputs)
    for (const char* suffix : kCompanions) {
      const std::string f = in + suffix;
      if (target == Lexical(f) || fs::equivalent(path, f, ec))
        throw std::runtime_error(path + ": refusing to write over " +
                                 (*suffix ? "a file of the input database " + in
                                          : "the input database"));
    }
}

// A new file beside `path`, created exclusively (O_EXCL | O_NOFOLLOW): a
// name that exists, or a symlink planted under it, is never opened.
int CreateUnique(const std::string& path, std::string* name) {
  std::random_device rd;
  std::mt19937_64 gen((static_cast<uint64_t>(rd()) << 32) ^ rd() ^ static_cast<uint64_t>(::getpid()));
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, ".partial-%012llx",
                  static_cast<unsigned long long>(gen() & 0xffffffffffffULL));
    *name = path + suffix;
    const int fd = ::open(name->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) throw std::runtime_error("cannot write " + *name + ": " + std::strerror(errno));
  }
  throw std::runtime_error("cannot write beside " + path + ": no free temporary name");
}

}  // namespace

void CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs) {
  struct stat st;
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode))
      throw std::runtime_error(path + ": is a symbolic link; refusing to write through it");
    if (!S_ISREG(st.st_mode))
      throw std::runtime_error(path + ": exists and is not a regular file; refusing to replace it");
  }
  CheckNotAnInput(path, inputs);
}

void ReplaceFile(const std::string& path, const std::function<void(std::ostream&)>& write,
                 const std::vector<std::string>& inputs) {
  CheckOutputPath(path, inputs);
  std::string tmp;
  const int fd = CreateUnique(path, &tmp);
  try {
    {
      __gnu_cxx::stdio_filebuf<char> buf(fd, std::ios::out | std::ios::binary);  // owns fd
      std::ostream f(&buf);
      write(f);
      f.flush();
      if (!f) throw std::runtime_error("cannot write " + tmp);
      if (buf.close() == nullptr) throw std::runtime_error("cannot write " + tmp);
    }
    // Checked again just before: the target may have changed while writing.
    CheckOutputPath(path, inputs);
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace cavopt
