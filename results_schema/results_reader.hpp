// The reading side of the results store: jobs, solutions, nodes and NLP
// points back as the core's types, and job selection for exports.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/case_spec.hpp"
#include "core/derived_outputs.hpp"
#include "core/ipopt_solver.hpp"
#include "core/trajectory.hpp"
#include "results_schema/sqlite_db.hpp"

namespace cavopt {

struct JobRecord {
  int64_t job_id = 0;
  std::string case_hash, label, status;
  int attempts = 0;
  std::optional<int64_t> seed_job_id;
  std::optional<std::string> failure_reason;
  std::optional<double> wall_seconds;
  CaseSpec spec;
};

/// A `solution` row.
struct SolutionRecord {
  bool converged = false;
  std::string status, ipopt_status, seed;
  SolutionMetrics metrics;
  int iterations = 0, total_iterations = 0;
  double solve_seconds = 0, total_seconds = 0, objective = 0;
  double max_violation = 0, scaled_violation = 0, dual_infeasibility = 0;
  std::optional<double> e_pos_m, e_speed_mps, impact_time_s;
  std::optional<bool> impacted;
  std::string stages_json;
};

/// A `guidance_run` row: how a closed-loop flight ended (SI; NULL columns
/// read as NaN).
struct FlightRecord {
  bool impacted = false;
  double impact_time_s = 0, e_pos_m = 0, e_speed_mps = 0;
  double downtrack_miss_km = 0, crosstrack_miss_km = 0;
  double t_closed_loop_s = 0, t_open_loop_s = 0, dtf_s = 0;
  int cycles = 0, converged_cycles = 0;
  double median_solve_s = 0, max_solve_s = 0, real_time_margin = 0;
};

/// Which jobs an export or query covers; the criteria are ANDed.
struct JobSelector {
  std::string study;              // study name; empty = any
  std::vector<int64_t> job_ids;   // empty = any
  std::string where;              // SQL condition on `job` columns, e.g. "nodes = 100"
  bool with_solution = true;      // only jobs that have a solution row
};

class ResultsReader {
 public:
  /// Opens an existing database (migrating an older schema forward).
  explicit ResultsReader(const std::string& path);

  std::vector<int64_t> SelectJobs(const JobSelector& selector) const;
  JobRecord Job(int64_t job_id) const;
  std::vector<JobRecord> Jobs(const JobSelector& selector) const;
  std::optional<SolutionRecord> Solution(int64_t job_id) const;
  /// The flight of a guidance job; empty for any other job.
  std::optional<FlightRecord> Flight(int64_t job_id) const;
  NodeTable Nodes(int64_t job_id) const;
  /// The solution rebuilt as its interpolant (from the node table).
  std::optional<LglTrajectory> Trajectory(int64_t job_id) const;
  /// The stored NLP solution, for warm starts.
  std::optional<StartPoint> NlpPoint(int64_t job_id) const;

  Database& db() const { return db_; }

 private:
  mutable Database db_;
};

}  // namespace cavopt
