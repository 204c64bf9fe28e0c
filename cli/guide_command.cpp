#include "cli/guide_command.hpp"

#include <fstream>
#include <iostream>
#include <memory>

#include "core/guidance_simulation.hpp"

namespace cavopt {

namespace {
struct GuideArgs {
  GuidanceSimulation::Options options;
  double mass_offset = 0, ld_offset = 0, density_offset = 0;
  double tol = 1e-6;
  std::string json_file;
};

int Run(GuideArgs& a) {
  GuidanceSimulation::Options& o = a.options;
  o.dispersion.mass_scale = 1.0 + a.mass_offset;
  o.dispersion.lift_scale = 1.0 + a.ld_offset;
  o.dispersion.density_scale = 1.0 + a.density_offset;
  o.solver.ipopt.tolerance = a.tol;
  std::string why;
  if (!o.IsValid(&why)) {
    std::cerr << "cavopt guide: " << why << "\n";
    return 2;
  }
  const GuidanceResult r = SimulateGuidance(o, CavParameters::Nominal());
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
  c->add_option("--nodes", a->options.nodes, "LGL nodes of every solve")->capture_default_str();
  c->add_option("--cycle", a->options.cycle_s, "Guidance cycle [s]")->capture_default_str();
  c->add_option("--step", a->options.step_s, "Environment RK4 step [s]")->capture_default_str();
  c->add_option("--speed-window", a->options.speed_window_mps,
                "Re-solves accept V(tf) in V_f -/+ this [m/s] (thesis: 500)")->capture_default_str();
  c->add_option("--mass-offset", a->mass_offset, "True mass = (1 + this) x nominal")->capture_default_str();
  c->add_option("--ld-offset", a->ld_offset, "True lift = (1 + this) x nominal")->capture_default_str();
  c->add_option("--density-offset", a->density_offset, "True rho0 = (1 + this) x nominal")->capture_default_str();
  c->add_option("--tol", a->tol, "Ipopt tol of the solves")->capture_default_str();
  c->add_option("--solve-budget", a->options.max_solve_seconds,
                "Wall-clock deadline of one re-solve [s], abandoned past it; 0: one cycle")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--resolve-retries", a->options.resolve_retries,
                "0: a failed re-solve ends the closed loop (thesis); N: retry next cycle")
      ->capture_default_str();
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace cavopt
