// A design search as the store holds it (schema v18, 018_design_search.sql;
// v20 adds adaptive sweeps): the search, its steps, a frontier's brackets
// and an adaptive sweep's breakpoints, as plain rows. The sweep
// writes a search's replay whole after each of its steps (ResultsWriter::
// WriteSearch); `cavopt status`, the export and the report read it back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "results_schema/sqlite_db.hpp"

namespace cavopt {

struct SearchStepRecord {
  int step = 0;        // 1-based
  int evaluation = 0;  // 0: a difference point
  std::optional<int> frontier_position;
  std::optional<int64_t> job_id;
  std::string result;  // solved, infeasible, failed
  bool feasible = false;
  std::optional<double> objective;
  std::vector<double> variables, constraint_values, gradient;
  std::vector<std::string> active;  // an adaptive sweep's watched bounds that hold (schema v20)
};

struct FrontierPointRecord {
  int position = 0;
  std::string swept_parameter;  // "" = one point at the base
  std::optional<double> swept_value;
  std::string searched_parameter;
  std::string state;
  std::optional<double> feasible_value, other_value, width;
  std::optional<int64_t> feasible_job_id, other_job_id;
  std::string other_result;
  int evaluations = 0;
};

/// An adaptive sweep's breakpoint (schema v20, design_breakpoint).
struct BreakpointRecord {
  int position = 0;
  std::string parameter, kind;  // kind: active_set or feasibility
  double lo = 0, hi = 0, width = 0;
  std::optional<int64_t> lo_job_id, hi_job_id;
  bool resolved = false;
  std::vector<std::string> bounds_added, bounds_removed;  // active_set
  std::string solved_end, other_result;                   // feasibility: "lo" or "hi"
};

struct SearchRecord {
  int64_t study_id = 0;
  std::string name, kind, definition, algorithm;  // algorithm "" for a frontier
  std::vector<std::string> variables, constraints;
  std::string state, result, reason;
  int evaluations = 0, solves = 0;
  std::optional<int64_t> best_job_id;
  std::optional<double> best_objective;
  std::vector<double> best_variables;
  std::vector<SearchStepRecord> steps;
  std::vector<FrontierPointRecord> frontier;
  std::vector<BreakpointRecord> breakpoints;  // an adaptive sweep's
};

/// Replaces the stored rows of (record.study_id, record.name), in one transaction.
void WriteSearchRecord(Database& db, const SearchRecord& record);
/// The searches stored (of one study, or all), by study and name; none
/// in a database older than schema v18.
std::vector<SearchRecord> ReadSearchRecords(Database& db, std::optional<int64_t> study_id = std::nullopt);

}  // namespace cavopt
