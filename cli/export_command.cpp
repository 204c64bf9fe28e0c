#include "cli/export_command.hpp"

#include <iostream>
#include <memory>

#include "results_schema/csv_export.hpp"
#include "results_schema/replace_file.hpp"

namespace cavopt {

namespace {
struct ExportArgs {
  std::string db, what = "summary", output = "-";
  std::string study, where;
  std::vector<int64_t> jobs;
  double dt = 1.0;
};

int Run(const ExportArgs& a) {
  ExportOptions o;
  if (!ParseExportWhat(a.what, &o.what)) {
    std::cerr << "cavopt export: --what must be nodes, summary, samples, propagated, guidance,"
                 " cycles, flown, search, frontier, footprint or breakpoints\n";
    return 2;
  }
  o.selector.study = a.study;
  o.selector.job_ids = a.jobs;
  o.selector.where = a.where;
  o.selector.with_solution = true;
  o.dt_s = a.dt;
  std::string why;
  if (!o.IsValid(&why)) {
    std::cerr << "cavopt export: " << why << "\n";
    return 2;
  }
  try {
    const ResultsReader reader(a.db);
    long rows = 0;
    if (a.output == "-") {
      rows = ExportCsv(reader, o, std::cout);
    } else {
      // A failed export leaves an earlier file of that name as it was.
      ReplaceFile(a.output, [&](std::ostream& f) { rows = ExportCsv(reader, o, f); }, {a.db});
      std::cerr << "wrote " << rows << " rows to " << a.output << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "cavopt export: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
}  // namespace

void AddExportCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* c = app.add_subcommand("export", "Write plot-ready CSV from a results database");
  c->add_option("--db", a->db, "Results database")->required();
  c->add_option("--what", a->what,
                "nodes (LGL nodes), summary (one row per case), samples (interpolant at --dt),"
                " propagated (RK4 trajectory), guidance (one row per guided flight), cycles"
                " (its re-solves), flown (its true trajectory), search (each design search's steps),"
                " frontier (each feasibility frontier's brackets), footprint (each footprint's boundary, ray by"
                " ray, in polygon order), breakpoints (each adaptive sweep's active-set changes and feasible"
                " ends, bracketed)")
      ->capture_default_str();
  c->add_option("--study", a->study, "Only the jobs of this study (by name)");
  c->add_option("--job", a->jobs, "Only these job ids (repeatable)");
  c->add_option("--where", a->where, "SQL condition on job columns, e.g. \"nodes = 100 AND k3 > 0.5\"");
  c->add_option("--dt", a->dt, "Step of --what samples [s]")->capture_default_str();
  c->add_option("-o,--output", a->output, "Output file; - for stdout")->capture_default_str();
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace cavopt
