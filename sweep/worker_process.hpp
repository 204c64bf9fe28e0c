// One solve in its own process. Ipopt with MUMPS is not reliably
// thread-safe (MUMPS keeps Fortran module state, and Debian's sequential
// MUMPS is built without thread guarantees), and a solver crash — a
// segfault in a linear solver, an abort in a BLAS — must not take the run
// down. So each job runs in a child process (`cavopt worker ...`, a fresh
// exec of this program): a crash is just an exit status, a hung solve is
// killed, and the parent never shares an SQLite connection across fork().
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace cavopt {

/// The path of this program (/proc/self/exe): what runs a worker or a task.
std::string SelfExecutable();

class WorkerProcess {
 public:
  /// Starts `argv[0]` with `argv` in a new process group (so the terminal's
  /// Ctrl-C reaches only the parent, which decides), dying with the parent,
  /// stdout and stderr to `output_file`.
  WorkerProcess(const std::vector<std::string>& argv, const std::string& output_file);
  WorkerProcess(WorkerProcess&&) noexcept;
  WorkerProcess& operator=(WorkerProcess&&) = delete;
  WorkerProcess(const WorkerProcess&) = delete;
  ~WorkerProcess();  // kills a child still running

  pid_t pid() const { return pid_; }
  /// Non-blocking: true once the child has ended (then status() is valid).
  bool Poll();
  void Kill();
  /// "exit 0", "exit 3", "signal 11 (Segmentation fault)".
  std::string Describe() const;
  bool Exited() const;     // ended by exit(), not by a signal
  int ExitCode() const;
  int status() const { return status_; }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  int status_ = 0;
};

/// The last non-empty line of a text file (a worker's error message), or "".
std::string LastLineOf(const std::string& path);

}  // namespace cavopt
