// Everything the report's page shows, read from a results database into
// one JSON document: the runs, each study's cases, failures and attempts,
// and the series of every case's trajectory, adaptive mesh refinement and
// guided flight. The
// page (assets/report.js) decides how to show it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "results_schema/results_reader.hpp"

namespace cavopt {

struct ReportDataOptions {
  std::string study;           // only this study (by name); empty = every study
  std::string log_folder;      // where attempt.ipopt_log paths start (the database's folder)
  int max_log_lines = 40;      // of a failed case's Ipopt log
  int max_flight_points = 400; // per flown trajectory
};

/// Counts of what went into the document, for the command's summary.
struct ReportDataCounts {
  int studies = 0, cases = 0, trajectories = 0, flights = 0, failures = 0;
};

/// Throws std::runtime_error when options.study names no study of the database.
nlohmann::json ReportData(const ResultsReader& reader, const ReportDataOptions& options,
                          ReportDataCounts* counts);

}  // namespace cavopt
