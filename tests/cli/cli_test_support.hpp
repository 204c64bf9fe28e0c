// Runs the cavopt binary as a user would, capturing what it prints.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace cavopt::testing {

struct CliRun {
  int rc;           // exit status, -1 if killed by a signal
  std::string out;  // stdout and stderr together
};

inline CliRun RunCavopt(const std::string& args) {
  FILE* f = popen((std::string(CAVOPT_BINARY) + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const int rc = pclose(f);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

}  // namespace cavopt::testing
