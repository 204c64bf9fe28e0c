#include "core/guidance_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>

#include "core/aero_scale_estimator.hpp"
#include "core/cav_transcription.hpp"
#include "core/continuation.hpp"
#include "core/deadline_runner.hpp"
#include "core/rk4_propagator.hpp"

namespace cavopt {

namespace {

// The rest of a plan from `offset` seconds on, as a trajectory of its own
// (t = 0 at the offset): the warm start of the next re-solve. The state is
// moved onto the true state at t = 0 by a correction that fades linearly to
// nothing at the plan's end. Without it the seed jumps between node 0 (fixed
// to the true state) and node 1, and the LGL differentiation matrix
// (|D_00| = N(N+1)/4 = 612 at M = 50) turns a 1 m/s miss into a scaled
// defect of 0.08 there. (The seed's other defects, 0.1-0.2 near the end,
// come from resampling the plan off its own nodes and remain.)
class RemainingPlan final : public Trajectory {
 public:
  RemainingPlan(const LglTrajectory& plan, double offset, const NodeVector& correction)
      : plan_(plan), offset_(offset), correction_(correction) {}
  double FinalTime() const override { return std::max(plan_.FinalTime() - offset_, 1.0); }
  NodeVector At(double t) const override {
    const double fade = std::clamp(1.0 - t / FinalTime(), 0.0, 1.0);
    return plan_.At(t + offset_) + fade * correction_;
  }

 private:
  const LglTrajectory& plan_;
  double offset_;
  NodeVector correction_;
};

// The plan's control law in true time (the plan started at t0).
ControlLaw PlanControl(const CavParameters& params, const LglTrajectory& plan, double t0) {
  ControlLaw law = InterpolatedControl(plan, params.alpha_min, params.alpha_max);
  return [law = std::move(law), t0](double t, const State<double>& x) { return law(t - t0, x); };
}

// Appends a propagation's samples to the flown record (its first sample
// repeats the previous last one).
void Append(const PropagationResult& p, std::vector<double>* ts, std::vector<NodeVector>* vs) {
  const SampledTrajectory& s = *p.samples;
  for (Eigen::Index i = ts->empty() ? 0 : 1; i < s.times().size(); ++i) {
    ts->push_back(s.times()(i));
    vs->push_back(s.values().row(i).transpose());
  }
}

// Feeds the filter the accelerations sensed along a leg, one sample a step
// (its first sample is the previous leg's last).
void Sense(const CavParameters& nominal, const Dispersion& d, const PropagationResult& leg,
           AeroScaleFilter* filter) {
  const SampledTrajectory& s = *leg.samples;
  for (Eigen::Index i = 1; i < s.times().size(); ++i) {
    State<double> x{};
    for (int k = 0; k < kStateDim; ++k) x[k] = s.values()(i, k);
    filter->Update(x, SensedAeroAcceleration(x, nominal.model, d), nominal.model,
                   s.times()(i) - s.times()(i - 1));
  }
}

}  // namespace

CavParameters ResolveParameters(const CavParameters& nominal, const State<double>& x,
                                double speed_window_mps, double gamma_window_rad) {
  CavParameters p = nominal;
  p.r0 = Eigen::Vector3d(x[kX], x[kY], x[kZ]);
  p.v0 = Eigen::Vector3d(x[kVx], x[kVy], x[kVz]);
  p.alpha0 = std::clamp(x[kAlpha], p.alpha_min, p.alpha_max);
  p.sigma0 = x[kSigma];
  p.speed_f_window = speed_window_mps;
  p.gamma_f_window = gamma_window_rad;
  p.relax_initial_path = true;
  return p;
}

StartPoint ResolveStart(const CavParameters& next, const Mesh& mesh, const LglTrajectory& plan,
                        double t_into_plan, const StartPoint& multipliers) {
  const CavTranscription to(next, mesh);
  StartPoint start = multipliers;
  NodeVector correction = NodeVector::Zero();
  const NodeVector predicted = plan.At(t_into_plan);
  const double truth[kStateDim] = {next.r0.x(),
                                   next.r0.y(),
                                   next.r0.z(),
                                   next.v0.x(),
                                   next.v0.y(),
                                   next.v0.z(),
                                   next.alpha0.value_or(predicted(kAlpha)),
                                   next.sigma0.value_or(predicted(kSigma))};
  for (int i = 0; i < kStateDim; ++i) correction(i) = truth[i] - predicted(i);
  start.x = to.Sample(RemainingPlan(plan, t_into_plan, correction));
  return start;
}

bool GuidanceSimulation::Options::IsValid(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (nodes < 4) return fail("nodes: must be >= 4");
  if (resolve_retries < 0) return fail("resolve_retries: must be >= 0");
  if (resolve_max_iterations < 0) return fail("resolve_max_iterations: must be >= 0");
  if (!resolve_mu_strategy.empty() && resolve_mu_strategy != "adaptive" &&
      resolve_mu_strategy != "monotone")
    return fail("resolve_mu_strategy: must be empty, \"adaptive\" or \"monotone\"");
  if (!(resolve_mu_init > 0)) return fail("resolve_mu_init: must be > 0");
  if (!(q_min_relief >= 0 && q_min_relief < 1)) return fail("q_min_relief: must lie in [0, 1)");
  if (resolve_monotone_iterations < 0) return fail("resolve_monotone_iterations: must be >= 0");
  if (resolve_fallback_iterations < 0) return fail("resolve_fallback_iterations: must be >= 0");
  if (!(cycle_s > 0)) return fail("cycle_s: must be > 0");
  if (!(step_s > 0 && step_s <= cycle_s)) return fail("step_s: must lie in (0, cycle_s]");
  if (!(speed_window_mps >= 0)) return fail("speed_window_mps: must be >= 0");
  if (!(terminal_gamma_window_rad >= 0 && terminal_gamma_window_rad < M_PI / 2))
    return fail("terminal_gamma_window_rad: must lie in [0, pi/2)");
  if (!(terminal_phase_s >= 0)) return fail("terminal_phase_s: must be >= 0");
  if (!(terminal_cycle_s >= 0 && std::isfinite(terminal_cycle_s)))
    return fail("terminal_cycle_s: must be finite and >= 0");
  if (!(terminal_speed_window_mps >= 0)) return fail("terminal_speed_window_mps: must be >= 0");
  if (!(aero_estimate_time_constant_s >= 0 && std::isfinite(aero_estimate_time_constant_s)))
    return fail("aero_estimate_time_constant_s: must be finite and >= 0");
  if (!(budget_max_hessian_perturbation > 0))
    return fail("budget_max_hessian_perturbation: must be > 0");
  if (!(max_time_s > 0)) return fail("max_time_s: must be > 0");
  if (!(dispersion.mass_scale > 0 && dispersion.lift_scale > 0 && dispersion.density_scale > 0))
    return fail("dispersion: scales must be > 0");
  return solver.IsValid(why);
}

int GuidanceResult::CyclesWith(SolveStatus status) const {
  const auto ended_so = [status](const GuidanceCycle& c) { return c.status == status; };
  return static_cast<int>(std::count_if(cycles.begin(), cycles.end(), ended_so));
}

FlownPathValues FlownPathValues::Unknown() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan, nan, nan, nan};
}

int GuidanceResult::ConvergedCycles() const { return CyclesWith(SolveStatus::kConverged); }

double GuidanceResult::MedianSolveSeconds() const {
  if (cycles.empty()) return 0.0;
  std::vector<double> t;
  for (const auto& c : cycles) t.push_back(c.solve_seconds);
  std::sort(t.begin(), t.end());
  const size_t n = t.size();
  return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

double GuidanceResult::MaxSolveSeconds() const {
  double m = 0.0;
  for (const auto& c : cycles) m = std::max(m, c.solve_seconds);
  return m;
}

double GuidanceResult::RealTimeMargin(double cycle_s) const {
  // An abandoned re-solve did not finish by its deadline: real time was not
  // kept, however short the deadline (its waited time is not its length).
  if (CyclesWith(SolveStatus::kAbandoned) > 0) return 0.0;
  double margin = HUGE_VAL;
  for (const GuidanceCycle& c : cycles)
    if (c.solve_seconds > 0) margin = std::min(margin, (c.cycle_s > 0 ? c.cycle_s : cycle_s) / c.solve_seconds);
  return std::isfinite(margin) ? margin : 0.0;
}

std::string GuidanceResult::Report(double cycle_s) const {
  std::ostringstream s;
  char b[160];
  auto line = [&](const char* name, const char* fmt, auto... v) {
    std::snprintf(b, sizeof b, fmt, v...);
    s << std::left;
    s.width(24);
    s << name << b << "\n";
  };
  line("Initial plan", "%s, tf %.1f s, %.2f s", initial_converged ? "converged" : "FAILED",
       initial_tf_s, initial_solve_seconds);
  line("Re-solves", "%d (%d converged, %d out of budget, %d abandoned at the deadline)",
       int(cycles.size()), ConvergedCycles(), CyclesWith(SolveStatus::kMaxTime),
       CyclesWith(SolveStatus::kAbandoned));
  line("Solve time per cycle", "median %.3f s, max %.3f s", MedianSolveSeconds(), MaxSolveSeconds());
  line("Real-time margin", "%.1f (least of a re-solve's cycle / its time)", RealTimeMargin(cycle_s));
  line("Impact", "%s at %.1f s", impacted ? "yes" : "NO", impact_time_s);
  line("Terminal errors", "e_pos %.1f m, e_speed %.2f m/s", e_pos_m, e_speed_mps);
  line("T_CL, T_OL, dTf", "%.1f s, %.1f s, %.2f s", t_closed_loop_s, t_open_loop_s, dtf_s);
  return s.str();
}

namespace {

using Clock = std::chrono::steady_clock;

// The plan being flown: its trajectory in its own time, when it started (true
// time), and the last converged solve's multipliers. Those seed the next
// re-solve as they are (with the shifted primal of ResolveStart): the grid and
// rows are the same each cycle, and the plan moves by one cycle in ~700 s.
struct FlownPlan {
  LglTrajectory trajectory;
  double t0 = 0.0;
  StartPoint solution;  // of the solve that made the plan (x, then its multipliers)
  Mesh mesh;            // that solve's
};

// What the flight flew: the true trajectory at every step, and its last leg
// (the one that ended it).
struct Flown {
  std::vector<double> ts;
  std::vector<NodeVector> vs;
  PropagationResult leg;
};

// The plan before launch: the mission as specified, from the program's guess
// unless the caller has it already (on the re-solves' mesh, or on any mesh
// when the solver's is adaptive).
CaseResult InitialPlan(const GuidanceSimulation::Options& o, const CavParameters& nominal,
                       const CaseResult* given, const Mesh& resolve_mesh) {
  CaseSolver::Options initial_options = o.solver;
  initial_options.verify = false;
  const bool adaptive = o.solver.mesh.kind == MeshOptions::Kind::kAdaptive;
  if (given && (adaptive || given->mesh == resolve_mesh)) return *given;
  return SolveCase(initial_options, nominal, o.nodes);
}

// A plan's solution (primal and multipliers) moved onto `to` when it was
// solved on a mesh of other degrees. On the same degrees it is kept as it is,
// node for node: a re-solve's nodes sit where the plan's did in its own
// normalized time, as on the fixed mesh every cycle.
StartPoint MovedSolution(const CavParameters& nominal, const StartPoint& solution,
                         const Mesh& from, const Mesh& to) {
  if (from.degrees() == to.degrees() || !solution.HasMultipliers()) return solution;
  const CavTranscription on(nominal, from);
  if (solution.x.size() != on.NumVariables()) return StartPoint{};
  return TransferSolution(on, solution, CavTranscription(nominal, to));
}

// The initial plan's solution, moved onto the re-solves' fixed mesh when it
// was solved on another (a carried mesh starts as the plan's own).
FlownPlan InitialFlownPlan(const CavParameters& nominal, const CaseResult& initial,
                           const Mesh* fixed_mesh) {
  FlownPlan plan{*initial.trajectory, 0.0,
                 StartPoint{initial.summary.x, initial.summary.lambda, initial.summary.z_lo,
                            initial.summary.z_up},
                 initial.mesh};
  if (fixed_mesh && !(initial.mesh == *fixed_mesh)) {
    plan.solution = MovedSolution(nominal, plan.solution, initial.mesh, *fixed_mesh);
    plan.mesh = *fixed_mesh;
  }
  return plan;
}

// The mesh of a re-solve at time t: the fixed one, or the rest of the plan's
// own mesh (issue 35: an adaptive plan's segments follow its skips and its
// dive, where equal segments of the same nodes converge to another optimum).
Mesh ResolveMesh(const Mesh* fixed_mesh, const FlownPlan& plan, double t) {
  if (fixed_mesh) return *fixed_mesh;
  const double fraction = (t - plan.t0) / plan.trajectory.FinalTime();
  return RemainingMesh(plan.mesh, std::clamp(fraction, 0.0, std::nextafter(1.0, 0.0)));
}

// A re-solve's solver options: the fixed mesh, no verification, and its
// budget. A plan that arrives after its budget is of no use in flight: Ipopt
// gets what is left of it after the seed was built (wall clock), `*spent`.
CaseSolver::Options ResolveOptions(const GuidanceSimulation::Options& o, const Mesh& mesh,
                                   double budget, Clock::time_point t_solve, double* spent) {
  CaseSolver::Options ro = o.solver;
  ro.verify = false;
  ro.mesh.kind = MeshOptions::Kind::kFixed;
  ro.mesh.given = mesh;
  const auto launch = Clock::now();
  *spent = std::chrono::duration<double>(launch - t_solve).count();
  ro.ipopt.max_wall_seconds = std::max(budget - *spent, 1e-3);
  if (o.resolve_max_iterations > 0)
    ro.ipopt.max_iterations = std::min(ro.ipopt.max_iterations, o.resolve_max_iterations);
  if (o.max_solve_seconds > 0)
    ro.ipopt.max_hessian_perturbation =
        std::min(ro.ipopt.max_hessian_perturbation, o.budget_max_hessian_perturbation);
  return ro;
}

// The symbolic analyses of ours a solve made afresh.
int NewAnalyses(const CaseResult& r) {
  int n = 0;
  for (const StageRecord& s : r.stages) n += s.analyses - s.reused_analyses;
  return n;
}

// The re-solve of cycle `cycle` from the true state x at time t, alpha and
// sigma held (spec §10), warm-started from the plan being flown. One that
// converged in time becomes the plan (*replaced is then set). Returns the
// cycle's record.
GuidanceCycle Resolve(const GuidanceSimulation::Options& o, const CavParameters& nominal,
                      const Mesh* fixed_mesh, DeadlineRunner& runner, int cycle, double cycle_s,
                      double t, const State<double>& x, const AeroScales& scales, FlownPlan* plan,
                      bool* replaced) {
  const auto t_solve = Clock::now();
  const Mesh resolve_mesh = ResolveMesh(fixed_mesh, *plan, t);
  const StartPoint multipliers = MovedSolution(nominal, plan->solution, plan->mesh, resolve_mesh);
  const double left = plan->t0 + plan->trajectory.FinalTime() - t;
  const bool terminal = left < o.terminal_phase_s;
  // The mission from the true state, under the model the vehicle is sensed
  // to fly (1 and 1 without the estimator).
  const CavParameters p = WithAeroScales(
      ResolveParameters(nominal, x,
                        terminal ? std::max(o.speed_window_mps, o.terminal_speed_window_mps) : o.speed_window_mps,
                        terminal ? o.terminal_gamma_window_rad : 0.0),
      scales);
  GuidanceCycle c;
  c.index = cycle;
  c.scales = scales;
  c.cycle_s = cycle_s;
  c.t_s = t;
  c.state = x;
  std::string invalid;
  if (!p.IsValid(&invalid)) {
    c.status = SolveStatus::kInvalidInput;
    c.solve_seconds = std::chrono::duration<double>(Clock::now() - t_solve).count();
    return c;
  }
  const double budget = o.max_solve_seconds > 0 ? o.max_solve_seconds : cycle_s;
  const auto deadline =
      t_solve + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget));
  // One Ipopt call on problem q with `strategy` (as Ipopt's mu_strategy; ""
  // = the solver's), at most `iterations`, and a watchdog (0 = none); *spent:
  // from t_solve to its launch.
  auto attempt = [&](const CavParameters& q, const std::string& strategy, int iterations,
                     int watchdog, double* spent) {
    StartPoint start = ResolveStart(q, resolve_mesh, plan->trajectory, t - plan->t0, multipliers);
    if (!o.warm_duals) start.lambda = start.z_lo = start.z_up = Eigen::VectorXd();
    const CaseSeed seed{q, resolve_mesh, std::move(start)};
    CaseSolver::Options ro = ResolveOptions(o, resolve_mesh, budget, t_solve, spent);
    ro.ipopt.max_iterations = std::max(1, iterations);
    ro.watchdog_iterations = watchdog;
    if (!strategy.empty()) ro.ipopt.mu_strategy = strategy;
    if (strategy == "monotone") ro.ipopt.warm_start_mu_init = o.resolve_mu_init;
    // The budget is also a hard deadline: a re-solve still running then is
    // abandoned (the vehicle keeps its plan) however far into an iteration.
    return runner.Run(deadline, [&](std::stop_token stop) {
      ro.ipopt.stop = std::move(stop);
      return SolveCase(ro, q, o.nodes, &seed);
    });
  };
  // The iteration budget covers every call of the cycle.
  const int budget_iterations = o.resolve_max_iterations > 0
                                    ? std::min(o.resolve_max_iterations, o.solver.ipopt.max_iterations)
                                    : o.solver.ipopt.max_iterations;
  int iterations_left = budget_iterations;
  // The monotone barrier first; a re-solve it has not converged after
  // resolve_monotone_iterations (or that it ended otherwise unconverged)
  // goes on from its seed with the adaptive barrier and q_min relieved, for
  // at most resolve_fallback_iterations, inside the budget.
  const bool monotone = o.resolve_mu_strategy == "monotone" && o.resolve_monotone_iterations > 0 &&
                        o.resolve_fallback_iterations > 0;
  double spent = 0.0;
  DeadlineRun<CaseResult> run =
      attempt(p, o.resolve_mu_strategy, iterations_left,
              monotone && o.resolve_monotone_iterations < iterations_left ? o.resolve_monotone_iterations : 0,
              &spent);
  iterations_left -= run.value.TotalIterations();
  c.new_analyses = NewAnalyses(run.value);
  const SolveStatus first = run.value.summary.status;
  if (monotone && run.in_time && !run.value.Converged() && iterations_left > 0 &&
      first != SolveStatus::kMaxTime && first != SolveStatus::kAbandoned) {
    CavParameters fallback = p;
    fallback.q_min *= 1.0 - o.q_min_relief;
    c.q_min_relieved = o.q_min_relief > 0;
    c.adaptive_fallback = true;
    run = attempt(fallback, "adaptive", std::min(iterations_left, o.resolve_fallback_iterations), 0,
                  &spent);
    iterations_left -= run.value.TotalIterations();
    c.new_analyses += NewAnalyses(run.value);
  }
  c.iterations = budget_iterations - iterations_left;
  const CaseResult& r = run.value;
  c.nodes = resolve_mesh.NumNodes();
  c.status = run.in_time ? r.summary.status : SolveStatus::kAbandoned;
  // What the vehicle waited: the seed, then the solve or the deadline (not
  // the abandoned solve's run to its next iteration's end).
  c.solve_seconds = spent + run.waited_seconds;
  if (run.in_time && r.Converged() && r.trajectory) {
    plan->trajectory = *r.trajectory;
    plan->solution = StartPoint{r.summary.x, r.summary.lambda, r.summary.z_lo, r.summary.z_up};
    plan->mesh = r.mesh;
    plan->t0 = t;
    c.predicted_tf_s = t + plan->trajectory.FinalTime();
    *replaced = true;
  }
  return c;
}

// The length of the cycle that starts with `left` of the plan to fly:
// terminal_cycle_s in the terminal phase (at least a step, at most a cycle).
double CycleLength(const GuidanceSimulation::Options& o, double left) {
  return o.terminal_cycle_s > 0 && left < o.terminal_phase_s
             ? std::clamp(o.terminal_cycle_s, o.step_s, o.cycle_s)
             : o.cycle_s;
}

// Flies the plan from its first node, one cycle at a time, re-solving at the
// end of each while the loop is closed; open loop to impact once it is not
// (a re-solve failed more than o.resolve_retries times in a row, or less than
// a cycle is left). Each cycle is recorded in g->cycles.
Flown FlyCycles(const GuidanceSimulation::Options& o, const CavParameters& nominal,
                const Mesh* fixed_mesh, bool closed, FlownPlan* plan, GuidanceResult* g) {
  const auto left_at = [plan](double t) { return plan->t0 + plan->trajectory.FinalTime() - t; };
  const auto too_little_left = [&](double left) {
    return left < (o.min_remaining_s < 0 ? CycleLength(o, left) : o.min_remaining_s);
  };
  PropagationOptions env;
  env.step = o.step_s;
  env.sample_interval = o.step_s;
  env.dispersion = o.dispersion;

  State<double> x{};
  const NodeVector n0 = plan->trajectory.Node(0);
  for (int i = 0; i < kStateDim; ++i) x[i] = n0(i);
  double t = 0.0;
  int failures_in_a_row = 0;
  Flown flown;
  DeadlineRunner runner;  // the re-solves' thread
  const bool estimate = o.aero_estimate_time_constant_s > 0;
  AeroScaleFilter filter(estimate ? o.aero_estimate_time_constant_s : 1.0);
  for (int cycle = 1;; ++cycle) {
    if (!closed || too_little_left(left_at(t))) {
      env.max_time = o.max_time_s;  // open loop to impact
      flown.leg =
          PropagateToImpact(nominal, x, t, PlanControl(nominal, plan->trajectory, plan->t0), env);
      Append(flown.leg, &flown.ts, &flown.vs);
      break;
    }
    env.max_time = t + CycleLength(o, left_at(t));
    flown.leg =
        PropagateToImpact(nominal, x, t, PlanControl(nominal, plan->trajectory, plan->t0), env);
    Append(flown.leg, &flown.ts, &flown.vs);
    if (flown.leg.impacted) break;
    if (estimate) Sense(nominal, o.dispersion, flown.leg, &filter);
    t = flown.leg.impact_time;  // the end of the cycle
    x = flown.leg.final_state;
    // Less than a cycle left: no more re-solves, the plan is flown to impact.
    if (too_little_left(left_at(t))) {
      closed = false;
      continue;
    }
    bool replaced = false;
    const GuidanceCycle c = Resolve(o, nominal, fixed_mesh, runner, cycle, CycleLength(o, left_at(t)),
                                    t, x, filter.estimate(), plan, &replaced);
    if (replaced) g->t_closed_loop_s = t;
    else closed = ++failures_in_a_row <= o.resolve_retries;
    if (c.status == SolveStatus::kConverged) failures_in_a_row = 0;
    g->cycles.push_back(c);
  }
  return flown;
}

// Where and when the flight ended, against the target and the last plan.
void RecordImpact(const CavParameters& nominal, const PropagationResult& leg,
                  const FlownPlan& plan, GuidanceResult* g) {
  g->impacted = leg.impacted;
  g->impact_time_s = leg.impact_time;
  g->impact_state = leg.final_state;
  const Eigen::Vector3d r(leg.final_state[kX], leg.final_state[kY], leg.final_state[kZ]);
  const Eigen::Vector3d v(leg.final_state[kVx], leg.final_state[kVy], leg.final_state[kVz]);
  g->e_pos_m = (r - nominal.rf).norm();
  g->e_speed_mps = std::abs(v.norm() - nominal.speed_f);
  const TrackFrame frame(nominal.r0, nominal.v0, nominal.model.re);
  g->downtrack_miss_km = (frame.DowntrackM(r) - frame.DowntrackM(nominal.rf)) / 1e3;
  g->crosstrack_miss_km = (frame.SignedCrosstrackM(r) - frame.SignedCrosstrackM(nominal.rf)) / 1e3;
  g->predicted_tf_s = plan.t0 + plan.trajectory.FinalTime();
  g->dtf_s = g->impact_time_s - g->predicted_tf_s;
  g->t_open_loop_s = g->impact_time_s - g->t_closed_loop_s;
}

GuidanceResult FlyUnguarded(const GuidanceSimulation::Options& o, const CavParameters& nominal,
                            const CaseResult* initial_plan) {
  GuidanceResult g;
  std::string why;
  if (!o.IsValid(&why) || !nominal.IsValid(&why)) {
    g.failure = "invalid flight: " + why;
    return g;
  }

  // Re-solves run on a fixed mesh, o.nodes on solver.mesh.segments; or,
  // when the plan is adaptive, on the rest of the mesh of the plan they
  // replace (RemainingMesh), which sheds a segment once the flight has
  // passed half of it. No refinement loop per cycle: it would not fit the
  // cycle.
  const Mesh resolve_mesh = StartingMesh(o.solver.mesh, o.nodes);
  const bool carried = o.solver.mesh.kind == MeshOptions::Kind::kAdaptive;
  const Mesh* fixed_mesh = carried ? nullptr : &resolve_mesh;
  g.initial = InitialPlan(o, nominal, initial_plan, resolve_mesh);
  const CaseResult& initial = *g.initial;
  g.initial_converged = initial.Converged();
  g.initial_solve_seconds = initial.total_seconds;
  if (!initial.trajectory) {
    g.failure = "the initial plan has no trajectory: " + std::string(ToString(initial.summary.status)) +
                " (" + initial.summary.message + ")";
    return g;
  }
  g.initial_tf_s = initial.trajectory->FinalTime();

  FlownPlan plan = InitialFlownPlan(nominal, initial, fixed_mesh);
  // The re-solves keep their analyses' zero-diagonal pairs while these hold
  // (kkt::PairReuse): with the pairs each matrix would choose, every
  // re-solve analyzed its unchanged pattern afresh.
  GuidanceSimulation::Options flight = o;
  flight.solver.ipopt.kkt_analysis_cache =
      std::make_shared<kkt::AnalysisCache>(kkt::kAnalysisCacheSize, kkt::PairReuse::kWhileTheyHold);
  Flown flown = FlyCycles(flight, nominal, fixed_mesh, initial.Converged(), &plan, &g);

  RecordImpact(nominal, flown.leg, plan, &g);
  const std::vector<NodeVector>& vs = flown.vs;
  Eigen::MatrixXd m(static_cast<Eigen::Index>(vs.size()), kNodeDim);
  for (size_t i = 0; i < vs.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = vs[i].transpose();
  g.flown.emplace(
      Eigen::Map<Eigen::VectorXd>(flown.ts.data(), static_cast<Eigen::Index>(flown.ts.size())),
      std::move(m));
  g.flown_path = EvaluateFlownPath(nominal, o.dispersion, *g.flown);
  g.last_plan = plan.trajectory;
  g.last_plan_start_s = plan.t0;
  return g;
}

}  // namespace

FlownPathValues EvaluateFlownPath(const CavParameters& params, const Dispersion& d,
                                  const SampledTrajectory& flown) {
  const Eigen::VectorXd& t = flown.times();  // at least two samples (SampledTrajectory)
  FlownPathValues v{HUGE_VAL, 0, 0, 0, 0};
  const ModelConstants& c = params.model;
  double last_rate = 0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    State<double> x{};
    for (int k = 0; k < kStateDim; ++k) x[k] = flown.values()(i, k);
    FlightPoint<double> p = EvaluateFlightPoint(x, c, d.density_scale);
    p.lift *= d.lift_scale;  // spec §10: the true vehicle's lift and mass
    const double rate = HeatRate(p, c);
    v.min_q_pa = std::min(v.min_q_pa, p.q);
    v.max_q_pa = std::max(v.max_q_pa, p.q);
    v.max_accel_mps2 = std::max(v.max_accel_mps2, SensedAcceleration(p, c) / d.mass_scale);
    v.max_heat_rate_w_m2 = std::max(v.max_heat_rate_w_m2, rate);
    if (i > 0) v.heat_load_j_m2 += 0.5 * (rate + last_rate) * (t(i) - t(i - 1));
    last_rate = rate;
  }
  return v;
}

GuidanceResult SimulateGuidance(const GuidanceSimulation::Options& options,
                                const CavParameters& params, const CaseResult* initial_plan) {
  try {
    // The re-solves get the flight's own analysis cache (FlyUnguarded); the
    // initial plan, as any case solve, its own.
    return FlyUnguarded(options, params, initial_plan);
  } catch (const std::exception& e) {  // outcomes are data: the flight says why it ended
    GuidanceResult g;
    g.failure = std::string("the flight failed: ") + e.what();
    return g;
  }
}

}  // namespace cavopt
