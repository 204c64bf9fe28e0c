#include "cli/solve_command.hpp"

#include <fstream>
#include <iostream>
#include <memory>

#include "core/case_solver.hpp"
#include "core/solution_report.hpp"

namespace cavopt {

namespace {

struct SolveArgs {
  int nodes = 100;
  double k1 = 1.0, k2 = 1.0, k3 = 0.1;
  double q_min_kpa = 11.97;
  double heat_load_max_mj_m2 = 0.0;  // 0 = no limit
  double ld_max = 0.0;               // 0 = the vehicle's own (2.411)
  std::string branch = "negative";
  bool verify = false;
  double verify_step = 0.001;
  std::string json_file, csv_file, ipopt_log;
  double tol = 1e-8;
  int max_iter = 3000;
  int print_level = 0;
  std::string linear_solver = "mumps", mu_strategy = "adaptive", hessian = "exact";
  bool quiet = false;
};

int Run(const SolveArgs& a) {
  CavParameters p = CavParameters::Nominal();
  p.k1 = a.k1;
  p.k2 = a.k2;
  p.k3 = a.k3;
  p.q_min = a.q_min_kpa * 1e3;
  if (a.heat_load_max_mj_m2 > 0) p.heat_load_max = a.heat_load_max_mj_m2 * 1e6;
  if (a.ld_max > 0) p.SetLdMax(a.ld_max);
  p.branch = a.branch == "positive" ? BankBranch::kPositive : BankBranch::kNegative;
  std::string why;
  if (!p.IsValid(&why)) {
    std::cerr << "cavopt solve: invalid case: " << why << "\n";
    return 2;
  }
  CaseSolver::Options o;
  o.ipopt.tolerance = a.tol;
  o.ipopt.max_iterations = a.max_iter;
  o.ipopt.print_level = a.print_level;
  o.ipopt.linear_solver = a.linear_solver;
  o.ipopt.mu_strategy = a.mu_strategy;
  o.ipopt.exact_hessian = a.hessian == "exact";
  o.ipopt.output_file = a.ipopt_log;
  o.verify = a.verify;
  o.verification.step = a.verify_step;
  if (!o.IsValid(&why)) {
    std::cerr << "cavopt solve: invalid options: " << why << "\n";
    return 2;
  }
  const CaseResult r = SolveCase(o, p, a.nodes);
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
  CLI::App* c = app.add_subcommand("solve", "Solve one CAV case (spec defaults: the nominal case)");
  c->add_option("--nodes", args->nodes, "Number of LGL nodes M = N + 1")
      ->check(CLI::Range(4, 401))->capture_default_str();
  c->add_option("--k1", args->k1, "Weight of the alpha-deviation term")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--k2", args->k2, "Weight of the u_alpha term")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--k3", args->k3, "Weight of the u_sigma term")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--q-min-kpa", args->q_min_kpa, "Minimum dynamic pressure [kPa]")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--heat-load-max-mj-m2", args->heat_load_max_mj_m2,
                "Heat-load limit Q_max [MJ/m^2]; 0 = none")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--ld-max", args->ld_max, "(L/D)max by the spec §10 rule; 0 = vehicle's 2.411")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--branch", args->branch, "Mirror branch: negative (thesis) or positive")
      ->check(CLI::IsMember({"negative", "positive"}))->capture_default_str();
  c->add_flag("--verify", args->verify, "Propagate with RK4 and report terminal errors");
  c->add_option("--verify-step", args->verify_step, "RK4 step h [s]")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--json", args->json_file, "Write the JSON summary here");
  c->add_option("--csv", args->csv_file, "Write the per-node CSV here");
  c->add_option("--ipopt-log", args->ipopt_log, "Write Ipopt's full output here");
  c->add_option("--tol", args->tol, "Ipopt tol")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--max-iter", args->max_iter, "Ipopt max_iter")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--print-level", args->print_level, "Ipopt print_level (0-12)")->check(CLI::Range(0, 12))->capture_default_str();
  c->add_option("--linear-solver", args->linear_solver, "Ipopt linear_solver")->capture_default_str();
  c->add_option("--mu-strategy", args->mu_strategy, "Ipopt mu_strategy")
      ->check(CLI::IsMember({"adaptive", "monotone"}))->capture_default_str();
  c->add_option("--hessian", args->hessian, "exact or limited-memory")
      ->check(CLI::IsMember({"exact", "limited-memory"}))->capture_default_str();
  c->add_flag("--quiet", args->quiet, "Print nothing but errors");
  c->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace cavopt
