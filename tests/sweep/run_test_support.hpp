// What the tests that run real studies share: a run whose workers are the
// built program, and a poll of a running study's database.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include "results_schema/results_reader.hpp"
#include "sweep/sweep_runner.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt::testing {

/// Default options with the built `cavopt` as the workers' program.
inline SweepRunner::Options RealWorkers() {
  SweepRunner::Options o;
  o.worker_binary = CAVOPT_BINARY;
  return o;
}

/// Polls the database of a running `cavopt run` until `sql` gives 1; false
/// after `seconds` (the caller asserts it: a wait that times out fails the test).
[[nodiscard]] inline bool WaitUntil(const std::string& db, const std::string& sql, double seconds = 60) {
  for (int i = 0; i < static_cast<int>(seconds * 20); ++i) {
    usleep(50000);
    if (!std::filesystem::exists(db)) continue;
    try {
      if (Count(ResultsReader(db).db(), sql) == 1) return true;
    } catch (const std::exception&) {  // the schema may still be being created
    }
  }
  return false;
}

}  // namespace cavopt::testing
