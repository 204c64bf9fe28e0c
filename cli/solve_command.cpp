#include "cli/solve_command.hpp"

#include <fstream>
#include <iostream>
#include <memory>

#include "cli/case_flags.hpp"
#include "core/case_solver.hpp"
#include "case/solution_json.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/writer_lock.hpp"

namespace cavopt {

namespace {

struct SolveArgs {
  std::unique_ptr<CaseFlags> flags;
  std::string json_file, csv_file, ipopt_log, db_file;
  int print_level = 0;
  bool quiet = false;
};

int Run(const SolveArgs& a) {
  CaseSpec spec;
  std::string why;
  if (!a.flags->ToSpec(&spec, &why)) {
    std::cerr << "cavopt solve: invalid case: " << why << "\n";
    return 2;
  }
  const CavParameters p = spec.Parameters();
  CaseSolver::Options o = spec.SolverOptions();
  o.ipopt.print_level = a.print_level;
  o.ipopt.output_file = a.ipopt_log;
  if (!o.IsValid(&why)) {
    std::cerr << "cavopt solve: invalid options: " << why << "\n";
    return 2;
  }
  // Open the store first: a bad --db path fails before minutes of solving.
  // The writer lock first: one writing program per database file, `run` included.
  std::optional<WriterLock> lock;
  std::optional<ResultsWriter> store;
  int64_t job_id = 0;
  int attempt = 0;
  try {
    if (!a.db_file.empty()) {
      lock.emplace(a.db_file);
      store.emplace(a.db_file);
      job_id = store->AddJob(spec);
      attempt = store->BeginAttempt(job_id, std::nullopt, a.ipopt_log);
    }
  } catch (const std::exception& e) {
    std::cerr << "cavopt solve: " << e.what() << "\n";
    return 2;
  }
  const CaseResult r = SolveCase(o, p, spec.Nodes());
  if (!a.quiet) std::cout << r.Report();
  try {
    if (store) {
      const bool stored = store->RecordResult(job_id, spec, r, std::nullopt, attempt);
      store->Checkpoint();
      if (!a.quiet && stored)
        std::cout << "stored as job " << job_id << " in " << a.db_file << "\n";
      else if (!a.quiet)
        std::cout << "job " << job_id << " in " << a.db_file
                  << " keeps its stored solution (as good or better); attempt " << attempt
                  << " recorded\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "cavopt solve: " << e.what() << "\n";
    return 2;
  }
  if (!a.json_file.empty()) {
    std::ofstream f(a.json_file);
    f << SummaryJson(p, r).dump(2) << "\n";
    if (!f) {
      std::cerr << "cavopt solve: cannot write " << a.json_file << "\n";
      return 2;
    }
  }
  if (!a.csv_file.empty() && r.trajectory) {
    std::ofstream f(a.csv_file);
    WriteCsv(f, MakeNodeTable(p, *r.trajectory));
    if (!f) {
      std::cerr << "cavopt solve: cannot write " << a.csv_file << "\n";
      return 2;
    }
  }
  return r.Converged() ? 0 : 1;
}

}  // namespace

void AddSolveCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* c = app.add_subcommand(
      "solve", "Solve one CAV case; every case parameter has a flag (defaults: the spec's nominal case)");
  args->flags = std::make_unique<CaseFlags>(c);
  c->add_option("--json", args->json_file, "Write the JSON summary here");
  c->add_option("--csv", args->csv_file, "Write the per-node CSV here");
  c->add_option("--db", args->db_file, "Store the case in this results database (SQLite)");
  c->add_option("--ipopt-log", args->ipopt_log, "Write Ipopt's full output here");
  c->add_option("--print-level", args->print_level, "Ipopt print_level (0-12)")
      ->check(CLI::Range(0, 12))->capture_default_str();
  c->add_flag("--quiet", args->quiet, "Print nothing but errors");
  c->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace cavopt
