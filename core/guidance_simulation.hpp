// Closed-loop guidance (spec §10, thesis Chapter 6): the NLP re-solved every
// guidance cycle from the true current state, alpha and sigma held as initial
// conditions, warm-started from the previous plan; the true environment
// (possibly dispersed) integrated by RK4 flying the latest plan's
// interpolated control; open loop to impact once a re-solve fails or less
// than a cycle remains, the control held past the plan's tf.
//
//   GuidanceSimulation::Options options;        // N = 50, 10 s cycle, h = 1 s
//   options.dispersion.density_scale = 1.05;    // +5 % sea-level density
//   GuidanceResult r = SimulateGuidance(options, CavParameters::Nominal());
//   std::cout << r.Report();
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/aero_scale_estimator.hpp"
#include "core/case_solver.hpp"

namespace cavopt {

struct GuidanceSimulation {
  struct Options {
    int nodes = 50;                 // M of every solve on solver.mesh.segments; an
                                    // adaptive plan's starting mesh, whose re-solves
                                    // then fly the rest of the plan's mesh
    double cycle_s = 10.0;          // guidance cycle
    double step_s = 1.0;            // RK4 step of the environment
    /// Re-solving stops when the plan has less than this left [s]; < 0 = one cycle.
    double min_remaining_s = -1.0;
    /// Terminal speed window of the re-solves, V_f -/+ this [m/s]; the
    /// thesis proposes 500 so the closed loop can last longer. The initial
    /// plan always uses the mission's exact V_f.
    double speed_window_mps = 0.0;
    /// The terminal phase: re-solves with less than terminal_phase_s of the
    /// plan left accept gamma(tf) in gamma_f -/+ terminal_gamma_window_rad
    /// (0: the exact gamma_f; the initial plan and the re-solves before the
    /// phase always keep it).
    /// Why (issue 35): gamma_f = -89.9 deg is imposed as sin gamma(tf), whose
    /// slope there is cos gamma = 0.0017, so a dispersed vehicle that can
    /// reach only -89.87 deg in its last seconds misses the row by 1e-6 and
    /// Ipopt reports the re-solve infeasible (density +5 %: at 730 s, 17 s
    /// before impact, 942 iterations), ending the loop 27 s out. With a
    /// 0.1 deg window the same re-solve converges in 15-37 iterations.
    /// Only in the terminal phase: a window on every re-solve changes every
    /// plan a little, and on this chaotic problem that reshuffles the misses
    /// (Monte Carlo: 46 of 100 flights better, one lost at 215 km); in the
    /// last 30 s, three cycles, CEP 596 -> 400 m (36 better, 20 worse, 44 the
    /// same). 60 s did worse (density +5 %: 647 m against 357 m).
    double terminal_gamma_window_rad = 0.1 * M_PI / 180.0;
    double terminal_phase_s = 30.0;
    /// The guidance cycle in the terminal phase [s] (0: cycle_s; at least
    /// step_s and at most cycle_s of it are used), and the
    /// speed window its re-solves accept at least, V_f -/+ this [m/s] (0:
    /// as before it). Why (issue 35): with 10 s cycles to the end a flight
    /// flies its last 13-19 s open loop, and a density error of 5 % moves
    /// the impact 430-530 m in them (the guidance study on the adaptive
    /// plan's mesh); re-solving every second there, the exact V_f becomes
    /// unreachable in the dispersed atmosphere a few seconds later, every
    /// re-solve fails and the loop ends as early (density -5 %: 418 m at a
    /// 2 s cycle, 385 m at 1 s); with V_f -/+ 50 m/s in the last 30 s the
    /// re-solves keep the target. Measured on that study: the six exact-V_f
    /// dispersions 1.0-99 m but L/D -1 % (302 m, its loop lost at 580 s,
    /// before the phase) against 81-527 m; their speed errors 1.2-8.1 m/s
    /// against 1.0-26 m/s; with 2 s cycles 5.9-100 m; a 20 m/s window 134 m
    /// at density -5 % (docs/results.md, "Closed-loop guidance").
    double terminal_cycle_s = 1.0;
    double terminal_speed_window_mps = 50.0;
    /// Solver of the initial plan (from the program's guess) and the re-solves.
    CaseSolver::Options solver;
    /// The budget of one re-solve, wall clock from the true state to the new
    /// plan; <= 0 = one cycle, since a later plan is of no use in flight. It
    /// acts twice: Ipopt stops early when an iteration could end past it
    /// (IpoptSolver::Options::max_wall_seconds, what is left after the seed is
    /// built; status max_time), and a re-solve still running at it is
    /// abandoned (DeadlineRunner; status abandoned). Either counts as failed.
    double max_solve_seconds = 0.0;
    /// Under an explicit budget (max_solve_seconds > 0) the re-solves' Hessian
    /// shift is capped here: a re-solve that needs more is failing, and the
    /// climb to Ipopt's 1e20 alone overran a 1 s budget. 289 logged converged
    /// re-solves never went past 1e4.
    double budget_max_hessian_perturbation = 1e4;
    /// Seed the re-solves with the previous solve's multipliers too.
    bool warm_duals = true;
    /// 0 (the thesis, spec §10): the first failed re-solve ends the closed
    /// loop. N > 0: keep flying the last plan and re-solve again next cycle,
    /// up to N failures in a row before going open loop.
    int resolve_retries = 0;
    /// > 0: each re-solve's Ipopt iterations are capped here, a budget in
    /// work that gives the same flight on any machine (issue 35); a re-solve
    /// that reaches it counts as failed (status max_iterations). The wall
    /// clock (max_solve_seconds) stays as a safety, recorded when it fires
    /// (status max_time or abandoned). 0: no cap beyond solver.ipopt's (every
    /// flight before schema v12). 150, measured on the thesis's guidance
    /// study (M = 50, 2 workers on 2 cores): it binds on 6 of 1151 re-solves, all
    /// late (730-890 s) ones that failed or barely converged before (199-412
    /// iterations); the longest re-solve took 5.7 s, 8.5 s with a build
    /// beside the study, inside the 10 s cycle, and two runs (one of them
    /// so loaded) stored the same flights to the bit. 100 would cut two
    /// mid-flight re-solves that converge (122 and 129 iterations, at 130
    /// and 230 s).
    int resolve_max_iterations = 150;
    /// The re-solves' barrier strategy and first barrier parameter (Ipopt's
    /// mu_strategy and mu_init; "" = solver.ipopt's strategy). A re-solve
    /// starts at the plan it replaces, a few metres from its optimum: with
    /// "monotone" from 1e-7 it stays there, where the adaptive strategy
    /// first raises mu and then spends a quality-function search in every
    /// iteration coming back. The thesis's seven guidance flights (M = 50,
    /// MUMPS): every re-solve converged either way; 425-436 iterations a
    /// flight against 553-698, median re-solve 62-66 ms against 81-88 ms,
    /// longest 356-456 ms against 328-2760 ms; misses 9.2 m unperturbed
    /// (2.3 adaptive), the six dispersions 54-433 m against 53-495 m (four
    /// of six better). On 10 segments of 51 nodes with our factorization:
    /// median 11.9-14.3 ms against 19.2-24.3 ms, misses within 10 m of the
    /// adaptive ones. From mu_init 1e-6 two of the seven flights lost their
    /// loops, from 1e-8 one (docs/results.md, "Closed-loop guidance").
    std::string resolve_mu_strategy = "monotone";
    double resolve_mu_init = 1e-7;
    /// A monotone re-solve not converged after resolve_monotone_iterations
    /// (or ended unconverged before) goes on from its seed with the adaptive
    /// strategy and q_min relieved (q_min_relief), for at most
    /// resolve_fallback_iterations, inside resolve_max_iterations, which
    /// covers both calls (either 0 = one call, no fallback). The monotone
    /// barrier is fast next to the optimum and slow far from it: one window
    /// flight's late re-solve spent its 150 iterations in 8.5 s, near the
    /// 10 s cycle, where the wall-clock safety then fired in a loaded run.
    /// A fallback converges within 10 iterations or not at all (Monte
    /// Carlo: 26 of the 28 that converged, given 100), and late in a flight
    /// its iterations are the slow ones (up to 70 ms against 15 ms), so
    /// 75 + 25: at most 100 iterations a re-solve. (50 + 50 lost the loop
    /// of the unperturbed flight on 10 segments at 130 s, a monotone
    /// re-solve that converges in 72.)
    int resolve_monotone_iterations = 75;
    int resolve_fallback_iterations = 25;
    /// The fallback's q_min is q_min x (1 - q_min_relief); 0 = q_min. Why:
    /// the dispersed vehicle often re-plans riding the q_min arc (35.9 km,
    /// 1875 m/s at 660-680 s), where under the nominal model no control
    /// keeps q >= q_min for the next seconds (one such re-solve alone: 1000
    /// iterations without converging; the least q a relieved one flies is
    /// 0.26 % under q_min, and with 0.5 % or more relief it converges in
    /// 14-37 iterations), and under the thesis's rule the failure ends the
    /// loop. The flown trajectory may then pass up to this fraction under
    /// q_min; each such re-solve is recorded (GuidanceCycle::q_min_relieved).
    double q_min_relief = 0.02;
    /// > 0: the re-solves plan with the lift and drag the vehicle is sensed
    /// to fly, the ratios of the sensed to the modelled accelerations over
    /// the steps flown (AeroScaleFilter, this time constant [s]); 0: with
    /// the nominal model, as the thesis does. Why (issue 35): under the
    /// nominal model a vehicle with less lift or less dense air than planned
    /// falls behind every plan, until from 500-610 s no plan reaches the
    /// exact V_f and gamma_f under q_min and the loop is lost (Monte Carlo:
    /// 42 loops lost, the 90th percentile 4.1 km, the worst 14.1 km; L/D -1 %
    /// 302 m). Planning with the sensed scales: no loop lost, the 90th
    /// percentile 2.3 m, the worst 8.5 m; the seven exact-V_f flights
    /// 0.3-2.1 m. Time constants of 3, 10 and 30 s fly the Monte Carlo's
    /// worst flight on the nominal model to 1.9, 2.1 and 2.2 m; 10 s, one
    /// cycle, so the estimate follows a density error that changes along
    /// the flight. A lighter vehicle is taken for denser air (AeroScaleFilter
    /// cannot tell them apart) and flies q under q_min by its mass error.
    double aero_estimate_time_constant_s = 10.0;
    /// The true environment's perturbation (applied to the environment only).
    Dispersion dispersion;
    double max_time_s = 5000.0;     // of the whole flight
    bool IsValid(std::string* why) const;
  };
};

/// One guidance cycle's re-solve.
struct GuidanceCycle {
  int index = 0;
  double t_s = 0.0;                  // when it was made (true time)
  State<double> state{};             // the true state it started from, SI
  SolveStatus status = SolveStatus::kInternalError;
  int iterations = 0;                // an abandoned one's: until it stopped
  double solve_seconds = 0.0;        // wall clock the vehicle waited for it (<= the budget)
  double predicted_tf_s = 0.0;       // impact time the new plan predicts (true time)
  /// The monotone call did not converge and the re-solve went on with the
  /// adaptive barrier (Options::resolve_monotone_iterations), with q_min
  /// relieved when Options::q_min_relief > 0; status is then the second
  /// call's, iterations both calls'.
  bool adaptive_fallback = false;
  bool q_min_relieved = false;
  /// The cycle it had to finish in [s] (its wall-clock budget with no
  /// explicit one): cycle_s, or terminal_cycle_s in the terminal phase. Not
  /// stored: a flight read back has 0 (RealTimeMargin then takes cycle_s).
  double cycle_s = 0.0;
  /// The re-solve's mesh size, and the symbolic analyses of ours it made
  /// afresh (not from the flight's cache). Not stored.
  int nodes = 0;
  int new_analyses = 0;
  /// The sensed-over-modelled scales the re-solve planned with (1 and 1
  /// without the estimator, Options::aero_estimate_time_constant_s).
  AeroScales scales;
};

/// The path constraints of spec §2 over a flown trajectory, SI; Unknown()
/// (NaN) for a flight that was not flown.
struct FlownPathValues {
  double min_q_pa = 0, max_q_pa = 0;
  double max_accel_mps2 = 0;        // sensed, sqrt(L^2 + D^2) / m
  double max_heat_rate_w_m2 = 0;
  double heat_load_j_m2 = 0;        // trapezoid rule over the flown samples
  static FlownPathValues Unknown();
};
/// Those values along `flown` (rows: state then control, as the record
/// keeps them) under `params` and the true environment's `dispersion`.
FlownPathValues EvaluateFlownPath(const CavParameters& params, const Dispersion& dispersion,
                                  const SampledTrajectory& flown);

struct GuidanceResult {
  /// Empty when the flight was flown; otherwise why it could not be (invalid
  /// options or mission, or an initial plan without a trajectory).
  std::string failure;
  std::optional<CaseResult> initial;  // the plan before launch
  bool initial_converged = false;
  double initial_solve_seconds = 0.0;
  double initial_tf_s = 0.0;
  std::vector<GuidanceCycle> cycles;
  bool impacted = false;
  double impact_time_s = 0.0;
  State<double> impact_state{};
  double e_pos_m = 0.0;              // |r(impact) - r_f|
  double e_speed_mps = 0.0;          // | |v(impact)| - V_f |
  double downtrack_miss_km = 0.0;    // impact minus target downtrack (spec §9)
  double crosstrack_miss_km = 0.0;   // the same for the signed crosstrack
  double t_closed_loop_s = 0.0;      // time of the last converged re-solve (T_CL)
  double t_open_loop_s = 0.0;        // impact time - T_CL (T_OL)
  double predicted_tf_s = 0.0;       // the last plan's impact time
  double dtf_s = 0.0;                // actual - predicted final time (dTf)
  std::optional<SampledTrajectory> flown;       // the true trajectory, every step
  /// The path constraints' values along `flown`, in the true environment
  /// (the dispersions included): what the vehicle met, which a relieved
  /// re-solve (Options::q_min_relief) can put below the mission's q_min.
  FlownPathValues flown_path = FlownPathValues::Unknown();
  std::optional<LglTrajectory> last_plan;       // in its own time (0 = plan start)
  double last_plan_start_s = 0.0;

  int ConvergedCycles() const;
  int CyclesWith(SolveStatus status) const;  // re-solves that ended so
  double MedianSolveSeconds() const;
  double MaxSolveSeconds() const;
  /// The least of each re-solve's cycle length over its time (a cycle of
  /// unknown length, GuidanceCycle::cycle_s = 0, taken as `cycle_s`); > 1
  /// means real time is kept; 0 when a re-solve was abandoned at its
  /// deadline (its length is unknown).
  double RealTimeMargin(double cycle_s) const;
  std::string Report(double cycle_s) const;
};

/// The problem a re-solve poses: the nominal mission from the true state x,
/// alpha and sigma held, the V_f and gamma_f windows, node-0 path
/// constraints dropped.
CavParameters ResolveParameters(const CavParameters& nominal, const State<double>& x,
                                double speed_window_mps, double gamma_window_rad = 0.0);
/// Its warm start: the rest of `plan` from `t_into_plan` on, moved onto the
/// true state at its start (a correction fading to zero at its end), sampled
/// on the new grid, with the multipliers of the solve that made the plan.
StartPoint ResolveStart(const CavParameters& next, const Mesh& mesh, const LglTrajectory& plan,
                        double t_into_plan, const StartPoint& multipliers);

/// Flies the nominal mission of `params` closed loop from its entry state.
/// `initial_plan`, if given (on the re-solve mesh, or any mesh when the
/// solver's mesh is adaptive; another is ignored), is
/// the plan before launch, already solved (the same mission's stored plan,
/// see AdoptSolution); otherwise it is solved from the program's guess.
/// Never throws: a flight that could not be flown says why in `failure`.
GuidanceResult SimulateGuidance(const GuidanceSimulation::Options& options,
                                const CavParameters& params,
                                const CaseResult* initial_plan = nullptr);

}  // namespace cavopt
