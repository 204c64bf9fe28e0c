// What a worker process does (`cavopt worker`): read its job (and its seed's
// stored NLP solution) from the database, solve, and store the result in one
// transaction.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace cavopt {

struct WorkerJob {
  std::string db_path;
  int64_t job_id = 0;
  std::optional<int64_t> seed_job_id;  // none: the program's own guess
  std::string ipopt_log;               // Ipopt's full output goes here
  std::optional<int> attempt;          // the attempt row to close with the result
  /// From the attempt row (schema v6): which of the seed job's solutions to
  /// start from (none: its current one), and for a start without a seed,
  /// which guess (core/initial_guess.hpp GuessVariantNames).
  std::optional<int> seed_attempt;
  std::string start;
  /// An imported start's solution (attempt.seed_import: imported_point's uid).
  std::string seed_import;
  /// Relative perturbation of the seed's primal point (study seed_perturbation).
  double seed_perturbation = 0.0;
  /// A seed over the case's heat-load limit is tightened to it along the
  /// limit path (study seed_limit_path; core/limit_path.hpp).
  bool seed_limit_path = false;
  /// A seeded start refines from the seed's own mesh (an adaptive case's),
  /// as a polishing start does (CaseSource::StartsOnSeedMesh).
  bool start_on_seed_mesh = false;
  /// A polishing start's watchdog (study watchdog_factor): its budget is this
  /// many times the iterations of the job's first attempt (0 = none), and at
  /// least the floor.
  double watchdog_factor = 0.0;
  int watchdog_floor_iterations = 100;
  /// How long to wait for another program's write lock before giving up.
  double busy_timeout_s = 30.0;
  /// Threads of each solve (IpoptSolver::Options::threads): a speed
  /// setting, no result depends on it.
  int threads = 1;
};

/// Exit codes of a worker process.
enum WorkerExit : int {
  kWorkerConverged = 0,
  kWorkerNotConverged = 1,  // the solve ran; its result is stored, status failed
  kWorkerError = 2,         // nothing stored: the message is the last line of its output
  /// Nothing stored because the database could not be written (busy past
  /// the timeout, disk full, I/O error): not the job's fault, not a try.
  kWorkerStoreUnavailable = 3,
};

/// Runs the job; never throws (errors are reported on stderr).
int RunWorkerJob(const WorkerJob& job);

}  // namespace cavopt
