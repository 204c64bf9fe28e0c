#include "sweep/worker_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cavopt {

std::string SelfExecutable() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

WorkerProcess::WorkerProcess(const std::vector<std::string>& argv, const std::string& output_file) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid_ == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed run leaves no orphan solving
    if (getppid() != parent) _exit(126);
    const int fd = open(output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid_, pid_);  // also from the parent: no race with the first signal
}

WorkerProcess::WorkerProcess(WorkerProcess&& o) noexcept
    : pid_(o.pid_), done_(o.done_), status_(o.status_) {
  o.pid_ = -1;
  o.done_ = true;
}

WorkerProcess::~WorkerProcess() {
  if (pid_ > 0 && !done_) {
    Kill();
    waitpid(pid_, &status_, 0);
  }
}

bool WorkerProcess::Poll() {
  if (done_) return true;
  const pid_t r = waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) done_ = true;
  return done_;
}

void WorkerProcess::Kill() {
  if (pid_ > 0 && !done_) kill(-pid_, SIGKILL);
}

bool WorkerProcess::Exited() const { return WIFEXITED(status_); }
int WorkerProcess::ExitCode() const { return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1; }

std::string WorkerProcess::Describe() const {
  if (WIFEXITED(status_)) return "exit " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) {
    const int s = WTERMSIG(status_);
    return "signal " + std::to_string(s) + " (" + strsignal(s) + ")";
  }
  return "status " + std::to_string(status_);
}

std::string LastLineOf(const std::string& path) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace cavopt
