// Shared by the store tests: a small solved case (M = 25, verified with a
// coarse RK4 step) computed once per test program, and temporary files.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "core/case_solver.hpp"
#include "case/case_spec.hpp"
#include "results_schema/sqlite_db.hpp"

namespace cavopt::testing {

struct SolvedCase {
  CaseSpec spec;
  CaseResult result;
};

/// M = 25 nominal case, verified at h = 0.05 s with 5 s samples; solved once.
inline const SolvedCase& SmallSolvedCase() {
  static const SolvedCase c = [] {
    SolvedCase s;
    std::string why;
    s.spec.Set("nodes", int64_t{25}, &why);
    s.spec.Set("verify", true, &why);
    s.spec.Set("verify_step_s", 0.05, &why);
    CaseSolver::Options o = s.spec.SolverOptions();
    o.verification.sample_interval = 5.0;
    s.result = SolveCase(o, s.spec.Parameters(), s.spec.Nodes());
    return s;
  }();
  return c;
}

/// A fresh directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("cavopt-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

/// Bitwise equality, so -0.0 vs 0.0 or a last-bit change would fail.
inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The integer a one-value query returns.
inline int64_t Count(const Database& db, const std::string& sql) {
  Statement s = db.Prepare(sql);
  s.Step();
  return s.Int(0);
}

}  // namespace cavopt::testing
