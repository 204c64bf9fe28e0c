#include "cli/report_command.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include "report/html_report.hpp"

namespace cavopt {

namespace {
struct ReportArgs {
  std::string db, output;
  ReportOptions options;
};

int Run(const ReportArgs& a) {
  std::string why;
  if (!a.options.IsValid(&why)) {
    std::cerr << "cavopt report: " << why << "\n";
    return 2;
  }
  try {
    ReportSummary summary;
    WriteReport(a.options, a.db, a.output, &summary);
    std::cerr << "wrote " << a.output << ": " << summary.ToString();
  } catch (const std::exception& e) {
    std::cerr << "cavopt report: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
}  // namespace

void AddReportCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* c = app.add_subcommand(
      "report", "Write a results database as one self-contained HTML page (opens with no network)");
  c->add_option("--db", a->db, "Results database")->required();
  c->add_option("-o,--output", a->output, "The HTML file to write")->required();
  c->add_option("--study", a->options.study, "Only this study (by name); default: every study");
  c->add_option("--title", a->options.title, "Page title; default: cavopt report: <database>");
  c->add_option("--plotting-library", a->options.plotting_library,
                "plotly.js basic bundle to inline (npm's, from report/package-lock.json)")
      ->capture_default_str();
  c->add_option("--log-lines", a->options.max_log_lines,
                "Lines of each failed case's Ipopt log to show")->capture_default_str();
  c->add_option("--flight-points", a->options.max_flight_points,
                "Samples per flown trajectory at most")->capture_default_str();
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace cavopt
