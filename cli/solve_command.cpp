#include "cli/solve_command.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/case_flags.hpp"
#include "core/case_solver.hpp"
#include "core/initial_guess.hpp"
#include "core/ipopt_solver.hpp"
#include "case/solution_json.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/writer_lock.hpp"

namespace cavopt {

namespace {

struct SolveArgs {
  std::unique_ptr<CaseFlags> flags;
  std::string json_file, csv_file, ipopt_log, db_file;
  std::vector<std::string> starts = {"guess"};  // guess variants, each a start
  int print_level = 0;
  int threads = SolveThreadsFor(1);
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
  o.ipopt.threads = a.threads;
  o.ipopt.output_file = a.ipopt_log;
  if (!o.IsValid(&why)) {
    std::cerr << "cavopt solve: invalid options: " << why << "\n";
    return 2;
  }
  for (const std::string& st : a.starts) {
    GuessOptions g;
    if (!ApplyGuessVariant(st, &g)) {
      std::string names;
      for (const std::string& n : GuessVariantNames()) names += (names.empty() ? "" : ", ") + n;
      std::cerr << "cavopt solve: --starts: no start named \"" << st << "\" (" << names << ")\n";
      return 2;
    }
  }
  // Open the store first: a bad --db path fails before minutes of solving.
  // The writer lock first: one writing program per database file, `run` included.
  std::optional<WriterLock> lock;
  std::optional<ResultsWriter> store;
  int64_t job_id = 0;
  try {
    if (!a.db_file.empty()) {
      lock.emplace(a.db_file);
      store.emplace(a.db_file);
      job_id = store->AddJob(spec);
    }
  } catch (const std::exception& e) {
    std::cerr << "cavopt solve: " << e.what() << "\n";
    return 2;
  }
  // Each start in turn (multi-start, issue 13); the best converged one is
  // the answer, and with --db each is an attempt and the best is kept.
  CaseResult r;
  bool have = false;
  for (const std::string& st : a.starts) {
    CaseSolver::Options os = o;
    ApplyGuessVariant(st, &os.guess);
    if (a.starts.size() > 1 && !a.ipopt_log.empty()) os.ipopt.output_file = a.ipopt_log + "." + st;
    if (!os.ipopt.output_file.empty()) std::ofstream(os.ipopt.output_file, std::ios::trunc);  // each call appends
    int attempt = 0;
    try {
      if (store) {
        AttemptStart as;
        as.start = st;
        attempt = store->BeginAttempt(job_id, as, os.ipopt.output_file);
      }
    } catch (const std::exception& e) {
      std::cerr << "cavopt solve: " << e.what() << "\n";
      return 2;
    }
    CaseResult one = SolveCase(os, p, spec.Nodes());
    if (a.starts.size() > 1 && !a.quiet)
      std::printf("start %-15s %-18s J = %.10g (%d iterations, %.2f s)\n", st.c_str(),
                  ToString(one.summary.status), one.metrics.cost_J, one.TotalIterations(),
                  one.total_seconds);
    try {
      if (store) {
        const bool stored = store->RecordResult(job_id, spec, one, std::nullopt, attempt);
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
    const bool better = one.Converged() && (!r.Converged() || one.metrics.cost_J < r.metrics.cost_J);
    if (!have || better) r = std::move(one);
    have = true;
  }
  if (store) store->Checkpoint();
  if (!a.quiet) std::cout << r.Report();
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
    WriteCsv(f, MakeNodeTable(p, *r.trajectory, r.certificate ? &*r.certificate : nullptr));
    if (!f) {
      std::cerr << "cavopt solve: cannot write " << a.csv_file << "\n";
      return 2;
    }
  }
  // An adaptive mesh that ends above its tolerance is not the answer asked
  // for, however converged its last solve (issue 33, item 11).
  return r.Converged() && r.mesh_tolerance_met ? 0 : 1;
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
  c->add_option("--ipopt-log", args->ipopt_log, "Write Ipopt's full output here (<file>.<start> for several starts)");
  c->add_option("--starts", args->starts,
                "Solve from each of these guess starts and keep the best converged one: guess,"
                " bank_low, bank_high, reversal_early, reversal_late, low_late")
      ->delimiter(',')->capture_default_str();
  c->add_option("--print-level", args->print_level, "Ipopt print_level (0-12)")
      ->check(CLI::Range(0, 12))->capture_default_str();
  c->add_option("--threads", args->threads,
                "Threads of the solve (our factorization, the Hessian); the same answer for any number")
      ->check(CLI::Range(1, 64))->capture_default_str();
  c->add_flag("--quiet", args->quiet, "Print nothing but errors");
  c->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace cavopt
