// `cavopt report`: one self-contained HTML page of a results database — the
// runs, each study's case table, trade curves, trajectories on demand,
// failures with their Ipopt logs, solver statistics and guided flights —
// with the plotting library and every script and style inlined, so it opens
// in any browser with no network.
//
//   ReportOptions options;
//   ReportSummary summary;
//   WriteReport(options, "thesis.db", "report.html", &summary);
//   std::cout << summary.ToString();
#pragma once

#include <cstddef>
#include <ostream>
#include <string>

#include "report/report_data.hpp"

namespace cavopt {

struct ReportOptions {
  std::string study;             // only this study (by name); empty = every study
  std::string title;             // empty: "cavopt report: <database file name>"
  /// plotly.js (the basic bundle, npm's from report/package-lock.json); the
  /// default is DefaultPlottingLibrary().
  std::string plotting_library = DefaultPlottingLibrary();
  int max_log_lines = 40;        // of each failed case's Ipopt log
  int max_flight_points = 400;   // per flown trajectory
  /// True if usable; otherwise *why names the field.
  bool IsValid(std::string* why) const;
  /// The bundle beside this program: CAVOPT_ASSETS_FROM_BIN
  /// ("../share/cavopt") from the folder of /proc/self/exe, where `cmake
  /// --install` puts it (and a build copies it, beside build/cli), so an
  /// installed cavopt needs no source tree.
  static std::string DefaultPlottingLibrary();
};

struct ReportSummary {
  ReportDataCounts counts;
  size_t bytes = 0;          // of the page
  size_t data_bytes = 0;     // of which the embedded data
  double seconds = 0;        // to read the database and write the page
  std::string ToString() const;
};

/// Writes the page of `db_path` to `out`. Throws std::runtime_error naming
/// the file for an unreadable database or plotting library; *summary may be null.
void WriteReport(const ReportOptions& options, const std::string& db_path, std::ostream& out,
                 ReportSummary* summary);

/// The same into `output_path`, written beside it and renamed, so a failed
/// report leaves an earlier file of that name as it was.
void WriteReport(const ReportOptions& options, const std::string& db_path,
                 const std::string& output_path, ReportSummary* summary);

/// The data document as the text of a JSON script element ("</" escaped).
std::string DataJson(const nlohmann::json& data);

/// The page around a data document (from DataJson): `plotting_js` and the
/// report's own script and style inlined. Exposed for tests.
std::string HtmlPage(const std::string& title, const std::string& data_json,
                     const std::string& plotting_js);

}  // namespace cavopt
