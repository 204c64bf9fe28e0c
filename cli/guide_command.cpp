#include "cli/guide_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "case/case_spec.hpp"
#include "core/guidance_simulation.hpp"
#include "core/ipopt_solver.hpp"

namespace cavopt {

namespace {
// `guide` flies the nominal mission; its flags are case parameters of a
// guidance case, so they share the case table's ranges with study files.
struct GuideArgs {
  std::string nodes = "50", cycle = "10", step = "1", speed_window = "0";
  std::string mesh = "fixed", segments = "1";
  int threads = SolveThreadsFor(1);
  std::string mass_offset = "0", ld_offset = "0", density_offset = "0";
  std::string tol = "1e-6", solve_budget = "0", resolve_retries = "0";
  std::string resolve_max_iterations =
      std::to_string(GuidanceSimulation::Options{}.resolve_max_iterations);
  std::string terminal_gamma_window = Default("terminal_gamma_window_deg");
  std::string terminal_phase = Default("terminal_phase_s");
  std::string terminal_cycle = Default("terminal_cycle_s");
  std::string terminal_speed_window = Default("terminal_speed_window_mps");
  std::string aero_estimate = Default("aero_estimate_time_constant_s");
  std::string resolve_mu_strategy = GuidanceSimulation::Options{}.resolve_mu_strategy;
  std::string resolve_mu_init = Default("resolve_mu_init");
  std::string q_min_relief = Default("resolve_q_min_relief");
  std::string resolve_monotone_iterations =
      std::to_string(GuidanceSimulation::Options{}.resolve_monotone_iterations);
  std::string resolve_fallback_iterations =
      std::to_string(GuidanceSimulation::Options{}.resolve_fallback_iterations);

  // A real key's default as the flag shows it.
  static std::string Default(const char* key) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", std::get<double>(FindCaseParameter(key)->default_value));
    return text;
  }
};

bool BuildSpec(const GuideArgs& a, CaseSpec* spec, std::string* why) {
  CaseSpec s;
  const std::pair<const char*, const std::string*> values[] = {
      {"nodes", &a.nodes},
      {"mesh", &a.mesh},
      {"segments", &a.segments},
      {"guidance_cycle_s", &a.cycle},
      {"guidance_step_s", &a.step},
      {"speed_window_mps", &a.speed_window},
      {"mass_offset", &a.mass_offset},
      {"ld_offset", &a.ld_offset},
      {"density_offset", &a.density_offset},
      {"tolerance", &a.tol},
      {"guidance_solve_budget_s", &a.solve_budget},
      {"resolve_retries", &a.resolve_retries},
      {"resolve_max_iterations", &a.resolve_max_iterations},
      {"terminal_gamma_window_deg", &a.terminal_gamma_window},
      {"terminal_phase_s", &a.terminal_phase},
      {"terminal_cycle_s", &a.terminal_cycle},
      {"terminal_speed_window_mps", &a.terminal_speed_window},
      {"aero_estimate_time_constant_s", &a.aero_estimate},
      {"resolve_mu_strategy", &a.resolve_mu_strategy},
      {"resolve_mu_init", &a.resolve_mu_init},
      {"resolve_q_min_relief", &a.q_min_relief},
      {"resolve_monotone_iterations", &a.resolve_monotone_iterations},
      {"resolve_fallback_iterations", &a.resolve_fallback_iterations}};
  if (!s.Set("mode", std::string("guidance"), why)) return false;
  for (const auto& [key, text] : values) {
    ParamValue v;
    if (!ParseParamValue(*FindCaseParameter(key), *text, &v, why) || !s.Set(key, v, why))
      return false;
  }
  // The flags always give a mesh size and never a linear solver: a
  // segmented or adaptive flight uses ours, as in a study file.
  KeysGiven given;
  given.mesh_size = true;
  ApplyMeshDependentDefaults(given, &s);
  if (!s.IsValid(why)) return false;
  *spec = std::move(s);
  return true;
}

int Run(const GuideArgs& a) {
  CaseSpec spec;
  std::string why;
  if (!BuildSpec(a, &spec, &why)) {
    std::cerr << "cavopt guide: " << why << "\n";
    return 2;
  }
  GuidanceSimulation::Options o = spec.GuidanceOptions();
  o.solver.ipopt.threads = a.threads;
  const GuidanceResult r = SimulateGuidance(o, spec.Parameters());
  if (!r.failure.empty()) std::cerr << "cavopt guide: " << r.failure << "\n";
  std::cout << r.Report(o.cycle_s);
  for (const GuidanceCycle& c : r.cycles)
    std::printf("  cycle %3d  t %7.1f s  %-14s it %3d  %.3f s  tf %.1f s\n", c.index, c.t_s,
                ToString(c.status), c.iterations, c.solve_seconds, c.predicted_tf_s);
  return r.impacted ? 0 : 1;
}
}  // namespace

void AddGuideCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<GuideArgs>();
  CLI::App* c = app.add_subcommand("guide", "Fly the nominal mission closed loop, re-solving every cycle");
  // Each flag is the case parameter named in its help (range: `cavopt solve --help`).
  auto opt = [&](const char* flag, std::string* v, const char* key) {
    const ParamInfo* p = FindCaseParameter(key);
    c->add_option(flag, *v, std::string(p->help) + " [" + key + "]")->capture_default_str();
  };
  opt("--nodes", &a->nodes, "nodes");
  opt("--mesh", &a->mesh, "mesh");
  opt("--segments", &a->segments, "segments");
  opt("--cycle", &a->cycle, "guidance_cycle_s");
  opt("--step", &a->step, "guidance_step_s");
  opt("--speed-window", &a->speed_window, "speed_window_mps");
  opt("--mass-offset", &a->mass_offset, "mass_offset");
  opt("--ld-offset", &a->ld_offset, "ld_offset");
  opt("--density-offset", &a->density_offset, "density_offset");
  opt("--tol", &a->tol, "tolerance");
  opt("--solve-budget", &a->solve_budget, "guidance_solve_budget_s");
  opt("--resolve-retries", &a->resolve_retries, "resolve_retries");
  opt("--resolve-max-iterations", &a->resolve_max_iterations, "resolve_max_iterations");
  opt("--terminal-gamma-window", &a->terminal_gamma_window, "terminal_gamma_window_deg");
  opt("--terminal-phase", &a->terminal_phase, "terminal_phase_s");
  opt("--terminal-cycle", &a->terminal_cycle, "terminal_cycle_s");
  opt("--terminal-speed-window", &a->terminal_speed_window, "terminal_speed_window_mps");
  opt("--aero-estimate", &a->aero_estimate, "aero_estimate_time_constant_s");
  opt("--resolve-mu-strategy", &a->resolve_mu_strategy, "resolve_mu_strategy");
  opt("--resolve-mu-init", &a->resolve_mu_init, "resolve_mu_init");
  opt("--q-min-relief", &a->q_min_relief, "resolve_q_min_relief");
  opt("--resolve-monotone-iterations", &a->resolve_monotone_iterations, "resolve_monotone_iterations");
  opt("--resolve-fallback-iterations", &a->resolve_fallback_iterations, "resolve_fallback_iterations");
  c->add_option("--threads", a->threads,
                "Threads of each solve (our factorization, the Hessian); the same flight for any number")
      ->check(CLI::Range(1, 64))->capture_default_str();
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace cavopt
