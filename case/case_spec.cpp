#include "case/case_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "case/csv_format.hpp"
#include "case/sha256.hpp"
#include "core/boundary_geometry.hpp"
#include "core/kkt_linear_solver.hpp"

namespace cavopt {

namespace {

// The keys that shape only a guided flight, not its initial plan (PlanHash).
constexpr const char* kFlightKeys[] = {"speed_window_mps", "mass_offset",     "ld_offset",
                                       "density_offset",   "resolve_retries", "guidance_solve_budget_s",
                                       "guidance_cycle_s", "guidance_step_s",  "resolve_max_iterations",
                                       "terminal_gamma_window_deg", "terminal_phase_s",
                                       "resolve_mu_strategy", "resolve_mu_init",
                                       "resolve_monotone_iterations", "resolve_fallback_iterations",
                                       "resolve_q_min_relief", "terminal_cycle_s",
                                       "terminal_speed_window_mps", "aero_estimate_time_constant_s"};
constexpr double kRad = M_PI / 180.0;

// Every unit a key is given in (ParamUnit): the one place a factor is written.
constexpr ParamUnit kCount{}, kKpa{"_kpa", "kPa", 1e3}, kMjM2{"_mj_m2", "MJ/m²", 1e6},
    kKg{"_kg", "kg"}, kM2{"_m2", "m²"}, kPerRad{"", "1/rad"}, kKgM3{"_kg_m3", "kg/m³"},
    kMetre{"_m", "m"}, kG0{"_g", "g"}, kDeg{"_deg", "deg", kRad}, kDegS{"_deg_s", "deg/s", kRad},
    kMps{"_mps", "m/s"}, kSecond{"_s", "s"}, kKm{"_km", "km", 1e3};

// The case's own parameters: weights, limits, the model, the end conditions.
std::vector<ParamInfo> CaseRows() {
  using K = ParamKind;
  using R = ParamRole;
  using C = CaseParameter;
  const ModelConstants m;
  const CavParameters p;
  return {
      {.name = "nodes", .kind = K::kInteger, .default_value = int64_t{100}, .min = 4, .max = 400,
       .role = R::kMesh, .distance_weight = 0.25, .in_csv = true, .help = "LGL nodes M = N + 1"},
      {.name = "k1", .kind = K::kReal, .default_value = p.k1, .max = 1e6, .role = R::kWeight,
       .model = C::kK1, .trend = +1, .in_csv = true, .help = "weight of the alpha-deviation term (spec §5)"},
      {.name = "k2", .kind = K::kReal, .default_value = p.k2, .max = 1e6, .role = R::kWeight,
       .model = C::kK2, .trend = +1, .in_csv = true, .help = "weight of the u_alpha term"},
      {.name = "k3", .kind = K::kReal, .default_value = p.k3, .max = 1e6, .role = R::kWeight,
       .model = C::kK3, .trend = +1, .in_csv = true, .help = "weight of the u_sigma term"},
      {.name = "q_min_kpa", .kind = K::kReal, .default_value = p.q_min / kKpa.si_per_unit, .max = 1e3,
       .unit = kKpa, .role = R::kBound, .model = C::kQMin, .trend = +1, .in_csv = true,
       .help = "minimum dynamic pressure [kPa]"},
      {.name = "heat_load_max_mj_m2", .kind = K::kOptionalReal, .default_value = std::monostate{},
       .max = 1e5, .min_exclusive = true, .unit = kMjM2, .role = R::kBound, .model = C::kHeatLoadMax,
       .trend = -1, .in_csv = true, .help = "heat-load limit Q_max [MJ/m^2]; none = unbounded"},
      {.name = "ld_max", .kind = K::kOptionalReal, .default_value = std::monostate{}, .min = 0.1, .max = 10,
       .role = R::kVehicle, .model = C::kLdMax, .trend = -1, .in_csv = true,
       .help = "(L/D)max by the spec §10 rule (sets cd0 and k_polar); none = the vehicle's"},
      {.name = "mass_kg", .kind = K::kReal, .default_value = m.mass, .min = 1, .max = 1e5, .unit = kKg,
       .role = R::kVehicle, .model = C::kMass, .help = "vehicle mass [kg]"},
      {.name = "area_m2", .kind = K::kReal, .default_value = m.area, .min = 1e-3, .max = 100, .unit = kM2,
       .role = R::kVehicle, .model = C::kArea, .help = "reference area S [m^2]"},
      {.name = "cd0", .kind = K::kReal, .default_value = m.cd0, .min = 1e-3, .max = 2, .role = R::kVehicle,
       .model = C::kCd0, .help = "zero-lift drag coefficient"},
      {.name = "k_polar", .kind = K::kReal, .default_value = m.k_polar, .min = 1e-3, .max = 10,
       .role = R::kVehicle, .model = C::kKPolar, .help = "induced-drag factor K"},
      {.name = "cl_alpha", .kind = K::kReal, .default_value = m.cl_alpha, .min = 1e-2, .max = 20,
       .unit = kPerRad, .role = R::kVehicle, .model = C::kClAlpha, .help = "lift-curve slope [1/rad]"},
      {.name = "rho0_kg_m3", .kind = K::kReal, .default_value = m.rho0, .min = 1e-3, .max = 10,
       .unit = kKgM3, .role = R::kVehicle, .model = C::kRho0, .help = "sea-level density [kg/m^3]"},
      {.name = "scale_height_m", .kind = K::kReal, .default_value = m.scale_height, .min = 1e3, .max = 5e4,
       .unit = kMetre, .role = R::kVehicle, .model = C::kScaleHeight, .help = "density scale height [m]"},
      {.name = "accel_max_g", .kind = K::kReal, .default_value = p.accel_max_g, .max = 1e3,
       .min_exclusive = true, .unit = kG0, .role = R::kBound, .model = C::kAccelMax, .trend = -1,
       .help = "load limit [g0]"},
      {.name = "alpha_max_deg", .kind = K::kReal, .default_value = p.alpha_max / kDeg.si_per_unit,
       .max = 90, .min_exclusive = true, .unit = kDeg, .role = R::kBound, .model = C::kAlphaMax,
       .trend = -1, .help = "alpha upper bound [deg]"},
      {.name = "u_alpha_max_deg_s", .kind = K::kReal, .default_value = p.u_alpha_max / kDegS.si_per_unit,
       .max = 1e3, .min_exclusive = true, .unit = kDegS, .role = R::kBound, .model = C::kUAlphaMax,
       .trend = -1, .help = "|u_alpha| bound [deg/s]"},
      {.name = "u_sigma_max_deg_s", .kind = K::kReal, .default_value = p.u_sigma_max / kDegS.si_per_unit,
       .max = 1e3, .min_exclusive = true, .unit = kDegS, .role = R::kBound, .model = C::kUSigmaMax,
       .trend = -1, .help = "|u_sigma| bound [deg/s]"},
      {.name = "speed_f_mps", .kind = K::kReal, .default_value = p.speed_f, .min = 10, .max = 10706.85,
       .unit = kMps, .role = R::kTerminal, .model = C::kSpeedF, .help = "terminal speed [m/s]"},
      {.name = "gamma_f_deg", .kind = K::kReal, .default_value = p.gamma_f / kDeg.si_per_unit, .min = -90,
       .max = 90, .unit = kDeg, .role = R::kTerminal, .model = C::kGammaF,
       .help = "terminal flight-path angle [deg]"},
      // At least 1 s: tf's canonical unit is ~800 s, and below that the bound
      // sits inside Ipopt's bound tolerances (1e-6 s was accepted, then
      // "infeasible": issue 33, item 12).
      {.name = "tf_max_s", .kind = K::kReal, .default_value = p.tf_max, .min = 1, .max = 1e5,
       .unit = kSecond, .role = R::kBound, .model = C::kTfMax, .trend = -1, .help = "upper bound of tf [s]"},
      {.name = "branch", .kind = K::kText, .default_value = std::string("negative"),
       .choices = {"negative", "positive"}, .role = R::kBranch, .in_csv = true,
       .help = "mirror optimum branch (spec §11); the thesis flies negative"},
  };
}

// How a case is solved: Ipopt's settings, the mesh, verification.
std::vector<ParamInfo> SolverRows() {
  using K = ParamKind;
  using R = ParamRole;
  const IpoptSolver::Options o;
  const MeshRefinement::Options mr;
  return {
      // Tolerances of at least 1e-14 (a few ulps of the scaled NLP's O(1)
      // values): 1e-300 was accepted and could only end "acceptable".
      {.name = "tolerance", .kind = K::kReal, .default_value = o.tolerance, .min = 1e-14, .max = 1,
       .help = "Ipopt tol"},
      {.name = "constraint_tolerance", .kind = K::kReal, .default_value = o.constraint_tolerance,
       .min = 1e-14, .max = 1, .help = "Ipopt constr_viol_tol (scaled NLP)"},
      // max_iterations 0 was accepted and ends every solve unconverged.
      {.name = "max_iterations", .kind = K::kInteger, .default_value = int64_t{o.max_iterations},
       .min = 1, .max = 1e6, .help = "Ipopt max_iter"},
      {.name = "hessian", .kind = K::kText, .default_value = std::string("exact"),
       .choices = {"exact", "limited-memory"}, .help = "exact Hessian or Ipopt's L-BFGS"},
      {.name = "mu_strategy", .kind = K::kText, .default_value = o.mu_strategy,
       .choices = {"adaptive", "monotone"}, .help = "Ipopt mu_strategy"},
      {.name = "linear_solver", .kind = K::kText, .default_value = o.linear_solver,
       .choices = {"mumps", kKktLinearSolver},
       .help = "Ipopt's linear solver: mumps, or cavopt (our kkt/ LDL^T as Ipopt's MA57); "
               "not given, cavopt on a segmented or adaptive mesh, else mumps"},
      {.name = "verify", .kind = K::kBoolean, .default_value = false,
       .help = "RK4 verification to impact (spec §8)"},
      {.name = "verify_step_s", .kind = K::kReal, .default_value = 0.001, .max = 1, .min_exclusive = true,
       .unit = kSecond, .help = "RK4 step h [s] (at most the 1 s sample interval)"},
      // Schema v3: closed-loop guidance (spec §10, Chapter 6).
      {.name = "mode", .kind = K::kText, .default_value = std::string("optimize"),
       .choices = {"optimize", "guidance"}, .role = R::kJobKind,
       .help = "optimize: one solve; guidance: fly closed loop, re-solving every cycle", .added_later = true},
      {.name = "guidance_cycle_s", .kind = K::kReal, .default_value = 10.0, .max = 1000,
       .min_exclusive = true, .unit = kSecond, .role = R::kGuidance, .help = "guidance cycle [s]",
       .added_later = true},
      {.name = "guidance_step_s", .kind = K::kReal, .default_value = 1.0, .max = 100, .min_exclusive = true,
       .unit = kSecond, .role = R::kGuidance, .help = "environment RK4 step [s]", .added_later = true},
      {.name = "speed_window_mps", .kind = K::kReal, .default_value = 0.0, .max = 1000, .unit = kMps,
       .role = R::kGuidance, .help = "re-solves accept V(tf) in V_f -/+ this [m/s] (thesis: 500)",
       .added_later = true, .only_mode = "guidance"},
      {.name = "mass_offset", .kind = K::kReal, .default_value = 0.0, .min = -0.5, .max = 0.5,
       .role = R::kGuidance, .help = "true mass = (1 + this) x nominal (environment only)",
       .added_later = true, .only_mode = "guidance"},
      {.name = "ld_offset", .kind = K::kReal, .default_value = 0.0, .min = -0.5, .max = 0.5,
       .role = R::kGuidance, .help = "true lift = (1 + this) x nominal, i.e. L/D (environment only)",
       .added_later = true, .only_mode = "guidance"},
      {.name = "density_offset", .kind = K::kReal, .default_value = 0.0, .min = -0.5, .max = 0.5,
       .role = R::kGuidance, .help = "true sea-level density = (1 + this) x nominal (environment only)",
       .added_later = true, .only_mode = "guidance"},
      {.name = "resolve_retries", .kind = K::kInteger, .default_value = int64_t{0}, .max = 1000,
       .role = R::kGuidance,
       .help = "0: a failed re-solve ends the closed loop (thesis); N: retry next cycle, N times in a row",
       .added_later = true, .only_mode = "guidance"},
      // Schema v4.
      {.name = "guidance_solve_budget_s", .kind = K::kReal, .default_value = 0.0, .max = 1000,
       .unit = kSecond, .role = R::kGuidance,
       .help = "wall-clock deadline of one re-solve [s] (abandoned past it); 0: one guidance cycle",
       .added_later = true, .only_mode = "guidance"},
      // Schema v5: the segmented mesh (issue 12).
      {.name = "mesh", .kind = K::kText, .default_value = std::string("fixed"),
       .choices = {"fixed", "adaptive"}, .role = R::kMesh,
       .help = "fixed: `segments` equal LGL segments; adaptive: refined from there to mesh_tolerance",
       .added_later = true},
      {.name = "segments", .kind = K::kInteger, .default_value = int64_t{1}, .min = 1,
       .max = MeshOptions::kMaxSegments, .unit = kCount, .role = R::kMesh,
       .help = "LGL segments sharing the `nodes` (the starting mesh when adaptive); 1 = the thesis's",
       .added_later = true},
      {.name = "mesh_tolerance", .kind = K::kReal, .default_value = mr.tolerance, .min = 1e-12, .max = 0.1,
       .role = R::kMesh, .help = "largest estimated relative error per segment (adaptive mesh)",
       .added_later = true},
      {.name = "mesh_max_passes", .kind = K::kInteger, .default_value = int64_t{mr.max_passes}, .max = 100,
       .role = R::kMesh, .help = "refinement passes after the first solve (adaptive mesh)",
       .added_later = true},
      {.name = "mesh_min_degree", .kind = K::kInteger, .default_value = int64_t{mr.min_degree}, .min = 2,
       .max = 60, .role = R::kMesh, .help = "degree of the segments a split makes (adaptive mesh)",
       .added_later = true},
      {.name = "mesh_max_degree", .kind = K::kInteger, .default_value = int64_t{mr.max_degree}, .min = 2,
       .max = 60, .role = R::kMesh, .help = "highest degree before a segment is split (adaptive mesh)",
       .added_later = true},
  };
}

// How a guided flight's re-solves are made (added with schemas v12-v14),
// after the solver's rows in the canonical order.
std::vector<ParamInfo> GuidanceRows() {
  using K = ParamKind;
  using R = ParamRole;
  return {
      // Schema v12: the re-solves' budget in work (issue 35). Flights stored
      // before it had no cap: they read as 0, and keep their hashes.
      {.name = "resolve_max_iterations", .kind = K::kInteger,
       .default_value = int64_t{GuidanceSimulation::Options{}.resolve_max_iterations}, .max = 100000,
       .unit = kCount, .role = R::kGuidance,
       .help = "Ipopt iterations of one re-solve (deterministic: the same flight on any machine); 0: no cap",
       .added_later = true, .only_mode = "guidance", .stored_before = int64_t{0}},
      // Schema v13: the terminal phase of the re-solves (issue 35).
      {.name = "terminal_gamma_window_deg", .kind = K::kReal,
       .default_value = GuidanceSimulation::Options{}.terminal_gamma_window_rad / kDeg.si_per_unit,
       .max = 10, .unit = kDeg, .role = R::kGuidance,
       .help = "re-solves in the terminal phase accept gamma(tf) in gamma_f -/+ this [deg]; 0: exact",
       .added_later = true, .only_mode = "guidance", .stored_before = 0.0},
      {.name = "terminal_phase_s", .kind = K::kReal,
       .default_value = GuidanceSimulation::Options{}.terminal_phase_s, .max = 1e4, .unit = kSecond,
       .role = R::kGuidance, .help = "the terminal phase: re-solves with less than this of the plan left [s]",
       .added_later = true, .only_mode = "guidance"},
      // Schema v14: the re-solves' barrier strategy (issue 32) and q_min
      // relief (issue 35). Flights stored before it kept Ipopt's adaptive
      // strategy, whose first barrier parameter was the warm starts' 1e-5,
      // and had no relief.
      {.name = "resolve_mu_strategy", .kind = K::kText,
       .default_value = GuidanceSimulation::Options{}.resolve_mu_strategy,
       .choices = {"adaptive", "monotone"}, .role = R::kGuidance,
       .help = "Ipopt mu_strategy of the re-solves (monotone: from resolve_mu_init)",
       .added_later = true, .only_mode = "guidance", .stored_before = std::string("adaptive")},
      {.name = "resolve_mu_init", .kind = K::kReal,
       .default_value = GuidanceSimulation::Options{}.resolve_mu_init, .min = 1e-12, .max = 1.0,
       .role = R::kGuidance, .help = "the re-solves' first barrier parameter (canonical units)",
       .added_later = true, .only_mode = "guidance", .stored_before = 1e-5},
      {.name = "resolve_monotone_iterations", .kind = K::kInteger,
       .default_value = int64_t{GuidanceSimulation::Options{}.resolve_monotone_iterations},
       .max = 100000, .unit = kCount, .role = R::kGuidance,
       .help = "a monotone re-solve unconverged after this many iterations goes on adaptive, q_min "
               "relieved; 0: no fallback",
       .added_later = true, .only_mode = "guidance", .stored_before = int64_t{0}},
      {.name = "resolve_fallback_iterations", .kind = K::kInteger,
       .default_value = int64_t{GuidanceSimulation::Options{}.resolve_fallback_iterations},
       .max = 100000, .unit = kCount, .role = R::kGuidance,
       .help = "the most iterations of a re-solve's adaptive fallback; 0: no fallback",
       .added_later = true, .only_mode = "guidance", .stored_before = int64_t{0}},
      {.name = "resolve_q_min_relief", .kind = K::kReal,
       .default_value = GuidanceSimulation::Options{}.q_min_relief, .max = 0.5, .role = R::kGuidance,
       .help = "the adaptive fallback of a re-solve has q_min x (1 - this); 0: q_min",
       .added_later = true, .only_mode = "guidance", .stored_before = 0.0},
      // Schema v16: the terminal phase's cadence and speed window (issue
      // 35). Flights stored before it re-solved every guidance cycle to the
      // end and kept the exact V_f.
      {.name = "terminal_cycle_s", .kind = K::kReal,
       .default_value = GuidanceSimulation::Options{}.terminal_cycle_s, .max = 1000, .unit = kSecond,
       .role = R::kGuidance, .help = "the guidance cycle in the terminal phase [s]; 0: guidance_cycle_s",
       .added_later = true, .only_mode = "guidance", .stored_before = 0.0},
      {.name = "terminal_speed_window_mps", .kind = K::kReal,
       .default_value = GuidanceSimulation::Options{}.terminal_speed_window_mps, .max = 1000,
       .unit = kMps, .role = R::kGuidance,
       .help = "re-solves in the terminal phase accept V(tf) in V_f -/+ at least this [m/s]; 0: exact",
       .added_later = true, .only_mode = "guidance", .stored_before = 0.0},
      // Schema v17: the re-solves plan with the sensed lift and drag (issue
      // 35). Flights stored before it planned with the nominal model.
      {.name = "aero_estimate_time_constant_s", .kind = K::kReal,
       .default_value = GuidanceSimulation::Options{}.aero_estimate_time_constant_s, .max = 1e4,
       .unit = kSecond, .role = R::kGuidance,
       .help = "re-solves plan with the sensed/modelled lift and drag, filtered with this time constant [s]; 0: the nominal model",
       .added_later = true, .only_mode = "guidance", .stored_before = 0.0},
  };
}

// Schema v18 (issue 36): whether a start from the guess that fails at its
// heat-load limit goes down the limit path (core/limit_path.hpp). A
// frontier turns it off: the path finds the boundary of one start by
// stepping (125-220 s an infeasible case on the adaptive mesh), where a
// frontier wants a quick verdict at each limit it bisects.
std::vector<ParamInfo> LaterSolverRows() {
  using K = ParamKind;
  using R = ParamRole;
  return {
      {.name = "limit_path", .kind = K::kBoolean, .default_value = LimitPath::Options{}.enabled,
       .role = R::kSolver,
       .help = "a start from the guess that fails at its heat-load limit is solved without it and the "
               "limit tightened step by step; false: any start failed at its limit is judged by the "
               "lowest-heat-load problem (infeasible when its heat load lies above the limit)",
       .added_later = true},
  };
}

// Schema v19 (issue 37): the entry state and the target, in the
// conventions of core/boundary_geometry.hpp. At the spec's values a case
// keeps the spec's vectors to the bit (ApplyEnds). The ranges only keep out
// nonsense; the target's place is checked against the Earth in IsValid.
std::vector<ParamInfo> EndRows() {
  using K = ParamKind;
  using R = ParamRole;
  using C = CaseParameter;
  const EntryState e = EntryOf(CavParameters::Nominal());
  return {
      {.name = "entry_altitude_km", .kind = K::kReal, .default_value = e.altitude / kKm.si_per_unit,
       .min = 10, .max = 300, .unit = kKm, .role = R::kTerminal, .model = C::kEntryAltitude,
       .help = "entry altitude above Re [km]", .added_later = true},
      {.name = "entry_speed_mps", .kind = K::kReal, .default_value = e.speed, .min = 100,
       .max = 10706.85, .unit = kMps, .role = R::kTerminal, .model = C::kEntrySpeed,
       .help = "entry speed, Earth-relative [m/s]", .added_later = true},
      {.name = "entry_gamma_deg", .kind = K::kReal, .default_value = e.flight_path_angle / kRad,
       .min = -80, .max = 80, .unit = kDeg, .role = R::kTerminal, .model = C::kEntryGamma,
       .help = "entry flight-path angle, up positive [deg]", .added_later = true},
      {.name = "entry_heading_deg", .kind = K::kReal, .default_value = e.heading / kRad, .min = 0,
       .max = 360, .unit = kDeg, .role = R::kTerminal, .model = C::kEntryHeading,
       .help = "entry heading, clockwise from north [deg]; 90 = due east (the thesis's)",
       .added_later = true},
      {.name = "target_downrange_km", .kind = K::kOptionalReal, .default_value = std::monostate{},
       .min = -1e5, .max = 1e5, .unit = kKm, .role = R::kTerminal, .model = C::kTargetDownrange,
       .help = "target downrange from the entry along its heading, great-circle [km]; none = the "
               "spec's (2799.7 km)",
       .added_later = true},
      {.name = "target_crossrange_km", .kind = K::kOptionalReal, .default_value = std::monostate{},
       .min = -1e5, .max = 1e5, .unit = kKm, .role = R::kTerminal, .model = C::kTargetCrossrange,
       .help = "target crossrange, great-circle [km], left of the heading positive (north for the "
               "thesis's entry); none = 0",
       .added_later = true},
  };
}

std::vector<ParamInfo> MakeTable() {
  std::vector<ParamInfo> table = CaseRows();
  for (ParamInfo& row : SolverRows()) table.push_back(std::move(row));
  for (ParamInfo& row : GuidanceRows()) table.push_back(std::move(row));
  for (ParamInfo& row : LaterSolverRows()) table.push_back(std::move(row));
  for (ParamInfo& row : EndRows()) table.push_back(std::move(row));
  return table;
}

// The target within half the Earth's circumference along the heading,
// within a quarter across it, and not on the entry's ground point.
bool TargetIsOnTheGlobe(const TargetPoint& t, const CavParameters& p, std::string* why) {
  const double km = kKm.si_per_unit, half = M_PI * p.model.re, quarter = half / 2, near = 10 * km;
  const double distance = TargetDistance(t, p.model.re);
  std::ostringstream s;
  s.precision(6);
  if (std::abs(t.downrange) > half * (1 + 1e-12))
    s << "target_downrange_km: " << t.downrange / km << " km is beyond half the Earth's circumference ("
      << half / km << " km)";
  else if (std::abs(t.crossrange) > quarter * (1 + 1e-12))
    s << "target_crossrange_km: " << t.crossrange / km
      << " km is beyond a quarter of the Earth's circumference (" << quarter / km
      << " km, the pole of the entry's great circle)";
  else if (distance < near)
    s << "target_downrange_km, target_crossrange_km: the target lies " << distance / km
      << " km from the entry's ground point; it must lie at least " << near / km << " km away";
  else
    return true;
  if (why) *why = s.str();
  return false;
}

bool IsEndParameter(CaseParameter p) {
  return p >= CaseParameter::kEntryAltitude && p <= CaseParameter::kTargetCrossrange;
}

std::string KindName(ParamKind k) {
  switch (k) {
    case ParamKind::kReal: return "a number";
    case ParamKind::kOptionalReal: return "a number or \"none\"";
    case ParamKind::kInteger: return "an integer";
    case ParamKind::kBoolean: return "true or false";
    case ParamKind::kText: return "a string";
  }
  return "?";
}

// The model parameter `p` of `params`, in SI.
void SetModelParameter(CaseParameter p, double si, CavParameters* params) {
  using C = CaseParameter;
  ModelConstants& m = params->model;
  switch (p) {
    case C::kK1: params->k1 = si; return;
    case C::kK2: params->k2 = si; return;
    case C::kK3: params->k3 = si; return;
    case C::kQMin: params->q_min = si; return;
    case C::kHeatLoadMax: params->heat_load_max = si; return;
    case C::kLdMax: params->SetLdMax(si); return;
    case C::kMass: m.mass = si; return;
    case C::kArea: m.area = si; return;
    case C::kCd0: m.cd0 = si; return;
    case C::kKPolar: m.k_polar = si; return;
    case C::kClAlpha: m.cl_alpha = si; return;
    case C::kRho0: m.rho0 = si; return;
    case C::kScaleHeight: m.scale_height = si; return;
    case C::kAccelMax: params->accel_max_g = si; return;
    case C::kAlphaMax: params->alpha_max = si; return;
    case C::kUAlphaMax: params->u_alpha_max = si; return;
    case C::kUSigmaMax: params->u_sigma_max = si; return;
    case C::kSpeedF: params->speed_f = si; return;
    case C::kGammaF: params->gamma_f = si; return;
    case C::kTfMax: params->tf_max = si; return;
    case C::kEntryAltitude:
    case C::kEntrySpeed:
    case C::kEntryGamma:
    case C::kEntryHeading:
    case C::kTargetDownrange:
    case C::kTargetCrossrange: return;  // together, in ApplyEnds
    case C::kCount: break;
  }
  throw std::invalid_argument("no model parameter " + std::to_string(int(p)));
}

size_t IndexOf(std::string_view name) {
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i].name == name) return i;
  throw std::invalid_argument("no case parameter named '" + std::string(name) + "'");
}
}  // namespace

const std::vector<ParamInfo>& CaseParameterTable() {
  static const std::vector<ParamInfo> table = MakeTable();  // constant data
  return table;
}

const ParamInfo* FindCaseParameter(std::string_view name) {
  for (const ParamInfo& p : CaseParameterTable())
    if (p.name == name) return &p;
  return nullptr;
}

std::string FormatParamValue(const ParamValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "none";
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const int64_t* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", *d);
    return buf;
  }
  return std::get<std::string>(v);
}

bool CheckParamValue(const ParamInfo& info, ParamValue* value, std::string* why) {
  auto fail = [&](const std::string& what) {
    if (why) *why = std::string(info.name) + ": " + what;
    return false;
  };
  if (info.kind == ParamKind::kReal || info.kind == ParamKind::kOptionalReal) {
    if (const int64_t* i = std::get_if<int64_t>(value)) *value = static_cast<double>(*i);
  }
  if (info.kind == ParamKind::kOptionalReal && std::holds_alternative<std::monostate>(*value))
    return true;
  const bool kind_ok =
      ((info.kind == ParamKind::kReal || info.kind == ParamKind::kOptionalReal) &&
       std::holds_alternative<double>(*value)) ||
      (info.kind == ParamKind::kInteger && std::holds_alternative<int64_t>(*value)) ||
      (info.kind == ParamKind::kBoolean && std::holds_alternative<bool>(*value)) ||
      (info.kind == ParamKind::kText && std::holds_alternative<std::string>(*value));
  if (!kind_ok) return fail("must be " + KindName(info.kind));
  if (info.kind == ParamKind::kText) {
    if (info.choices.empty()) return true;
    std::string list;
    for (std::string_view c : info.choices) {
      if (std::get<std::string>(*value) == c) return true;
      list.append(list.empty() ? "" : ", ").append(c);
    }
    return fail("must be one of " + list + " (is \"" + std::get<std::string>(*value) + "\")");
  }
  if (info.kind == ParamKind::kBoolean) return true;
  const double x = info.kind == ParamKind::kInteger ? double(std::get<int64_t>(*value))
                                                    : std::get<double>(*value);
  const bool low_ok = info.min_exclusive ? x > info.min : x >= info.min;
  if (!std::isfinite(x) || !low_ok || x > info.max) {
    std::ostringstream s;
    s << "must lie in " << (info.min_exclusive ? "(" : "[") << info.min << ", " << info.max
      << "] (is " << FormatParamValue(*value) << ")";
    return fail(s.str());
  }
  return true;
}

bool ParseParamValue(const ParamInfo& info, const std::string& text, ParamValue* value,
                     std::string* why) {
  try {
    size_t used = 0;
    switch (info.kind) {
      case ParamKind::kOptionalReal:
        if (text == "none") {
          *value = std::monostate{};
          return true;
        }
        [[fallthrough]];
      case ParamKind::kReal:
        // Decimal only: stod would also take "0x10", "inf" and "nan".
        if (text.find_first_not_of("0123456789+-.eE") != std::string::npos)
          throw std::invalid_argument(text);
        *value = std::stod(text, &used);
        break;
      case ParamKind::kInteger:
        if (text.find_first_not_of("0123456789+-") != std::string::npos)
          throw std::invalid_argument(text);
        *value = static_cast<int64_t>(std::stoll(text, &used));
        break;
      case ParamKind::kBoolean:
        if (text != "true" && text != "false") throw std::invalid_argument(text);
        *value = text == "true";
        used = text.size();
        break;
      case ParamKind::kText:
        *value = text;
        used = text.size();
        break;
    }
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    if (why) *why = std::string(info.name) + ": must be " + KindName(info.kind) + " (is \"" + text + "\")";
    return false;
  }
  return CheckParamValue(info, value, why);
}

const ParamInfo& CaseParameterOf(CaseParameter p) {
  for (const ParamInfo& info : CaseParameterTable())
    if (info.model == p) return info;
  throw std::invalid_argument(std::string("no case parameter sets ") + ToString(p));
}

std::string ParamLabel(const ParamInfo& info) {
  std::string_view base = info.name;
  if (!info.unit.suffix.empty() && base.size() > info.unit.suffix.size() && base.ends_with(info.unit.suffix))
    base.remove_suffix(info.unit.suffix.size());
  std::string label(base);
  std::replace(label.begin(), label.end(), '_', ' ');
  if (!info.unit.text.empty()) label.append(" [").append(info.unit.text).append("]");
  return label;
}

std::string KeyOfModelField(std::string_view field) {
  // alpha_f (the terminal alpha) is checked against alpha_max: the user's key.
  if (field == "alpha_f") return "alpha_max_deg";
  for (const ParamInfo& info : CaseParameterTable())
    if (info.model && field == ToString(*info.model)) return std::string(info.name);
  return std::string(field);
}

StudyKeyUnit StudyKeyOf(CaseParameter p) {
  const ParamInfo& info = CaseParameterOf(p);
  return {info.name.data(), info.unit.si_per_unit};
}

CaseSpec::CaseSpec() {
  for (const ParamInfo& p : CaseParameterTable()) values_.push_back(p.default_value);
}

bool CaseSpec::Set(std::string_view name, ParamValue value, std::string* why) {
  const ParamInfo* info = FindCaseParameter(name);
  if (!info) {
    if (why) *why = std::string(name) + ": unknown parameter";
    return false;
  }
  if (!CheckParamValue(*info, &value, why)) return false;
  values_[IndexOf(name)] = std::move(value);
  return true;
}

const ParamValue& CaseSpec::Get(std::string_view name) const { return values_[IndexOf(name)]; }

bool CaseSpec::IsSet(std::string_view name) const {
  return !std::holds_alternative<std::monostate>(Get(name));
}

double CaseSpec::Real(std::string_view name) const {
  const ParamValue& v = Get(name);
  if (const int64_t* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

// The entry and the target (core/boundary_geometry.hpp): at the spec's
// values the spec's vectors stay as written, so the thesis's cases are
// solved on the very same numbers; else r0, v0 from the entry keys and rf
// placed in the entry's frame (an unset target key: the spec target's value).
void CaseSpec::ApplyEnds(CavParameters* p) const {
  const auto& t = CaseParameterTable();
  bool moved = false;
  for (size_t i = 0; i < t.size(); ++i)
    moved = moved || (t[i].model && IsEndParameter(*t[i].model) && values_[i] != t[i].default_value);
  if (!moved) return;
  const auto si = [&](const char* key) { return Real(key) * FindCaseParameter(key)->unit.si_per_unit; };
  const EntryState e{si("entry_altitude_km"), si("entry_speed_mps"), si("entry_gamma_deg"),
                     si("entry_heading_deg")};
  SetEntryAndTarget(e, Target(), p);
}

TargetPoint CaseSpec::Target() const {
  const TargetPoint spec = TargetOf(CavParameters::Nominal());
  const auto km = [&](const char* key, double fallback) {
    return IsSet(key) ? Real(key) * kKm.si_per_unit : fallback;
  };
  return {km("target_downrange_km", spec.downrange), km("target_crossrange_km", spec.crossrange)};
}

int CaseSpec::Nodes() const { return static_cast<int>(std::get<int64_t>(Get("nodes"))); }

CavParameters CaseSpec::Parameters() const {
  CavParameters p = CavParameters::Nominal();
  const auto& t = CaseParameterTable();
  // (L/D)max last: it sets cd0 and k_polar (spec §10).
  for (const bool ld_max : {false, true})
    for (size_t i = 0; i < t.size(); ++i)
      if (t[i].model && (*t[i].model == CaseParameter::kLdMax) == ld_max && IsSet(t[i].name))
        SetModelParameter(*t[i].model, Real(t[i].name) * t[i].unit.si_per_unit, &p);
  ApplyEnds(&p);
  p.branch = std::get<std::string>(Get("branch")) == "positive" ? BankBranch::kPositive
                                                                 : BankBranch::kNegative;
  return p;
}

CaseSolver::Options CaseSpec::SolverOptions() const {
  CaseSolver::Options o;
  o.ipopt.tolerance = Real("tolerance");
  o.ipopt.constraint_tolerance = Real("constraint_tolerance");
  o.ipopt.max_iterations = static_cast<int>(std::get<int64_t>(Get("max_iterations")));
  o.ipopt.exact_hessian = std::get<std::string>(Get("hessian")) == "exact";
  o.ipopt.mu_strategy = std::get<std::string>(Get("mu_strategy"));
  o.ipopt.linear_solver = std::get<std::string>(Get("linear_solver"));
  o.verify = std::get<bool>(Get("verify"));
  o.verification.step = Real("verify_step_s");
  o.limit_path.enabled = std::get<bool>(Get("limit_path"));
  o.mesh.kind = Text("mesh") == "adaptive" ? MeshOptions::Kind::kAdaptive : MeshOptions::Kind::kFixed;
  o.mesh.segments = static_cast<int>(std::get<int64_t>(Get("segments")));
  o.mesh.refinement.tolerance = Real("mesh_tolerance");
  o.mesh.refinement.max_passes = static_cast<int>(std::get<int64_t>(Get("mesh_max_passes")));
  o.mesh.refinement.min_degree = static_cast<int>(std::get<int64_t>(Get("mesh_min_degree")));
  o.mesh.refinement.max_degree = static_cast<int>(std::get<int64_t>(Get("mesh_max_degree")));
  // A moved target may lie beyond reach: a failed solve there is told
  // apart from an unreachable target by the closest approach (issue 37).
  o.reach.enabled = IsSet("target_downrange_km") || IsSet("target_crossrange_km");
  // Without the limit path a failure at the heat-load limit is judged by the
  // lowest-heat-load problem instead (issue 36's frontier).
  o.heat.enabled = !o.limit_path.enabled;
  return o;
}

const std::string& CaseSpec::Text(std::string_view name) const {
  return std::get<std::string>(Get(name));
}

GuidanceSimulation::Options CaseSpec::GuidanceOptions() const {
  GuidanceSimulation::Options g;
  g.nodes = Nodes();
  g.cycle_s = Real("guidance_cycle_s");
  g.step_s = Real("guidance_step_s");
  g.speed_window_mps = Real("speed_window_mps");
  g.dispersion.mass_scale = 1.0 + Real("mass_offset");
  g.dispersion.lift_scale = 1.0 + Real("ld_offset");
  g.dispersion.density_scale = 1.0 + Real("density_offset");
  g.resolve_retries = static_cast<int>(std::get<int64_t>(Get("resolve_retries")));
  g.max_solve_seconds = Real("guidance_solve_budget_s");
  g.resolve_max_iterations = static_cast<int>(std::get<int64_t>(Get("resolve_max_iterations")));
  g.terminal_gamma_window_rad = Real("terminal_gamma_window_deg") * kDeg.si_per_unit;
  g.terminal_phase_s = Real("terminal_phase_s");
  g.terminal_cycle_s = Real("terminal_cycle_s");
  g.terminal_speed_window_mps = Real("terminal_speed_window_mps");
  g.aero_estimate_time_constant_s = Real("aero_estimate_time_constant_s");
  g.resolve_mu_strategy = Text("resolve_mu_strategy");
  g.resolve_mu_init = Real("resolve_mu_init");
  g.q_min_relief = Real("resolve_q_min_relief");
  g.resolve_monotone_iterations = static_cast<int>(std::get<int64_t>(Get("resolve_monotone_iterations")));
  g.resolve_fallback_iterations = static_cast<int>(std::get<int64_t>(Get("resolve_fallback_iterations")));
  g.solver = SolverOptions();
  return g;
}

bool CaseSpec::IsValid(std::string* why) const {
  const CaseSpec defaults;
  if (IsSet("ld_max") &&
      (Real("cd0") != defaults.Real("cd0") || Real("k_polar") != defaults.Real("k_polar"))) {
    if (why) *why = "ld_max: sets cd0 and k_polar by the spec §10 rule; do not also set them";
    return false;
  }
  const CavParameters params = Parameters();
  if (!TargetIsOnTheGlobe(Target(), params, why)) return false;
  if (params.q_min >= params.EntryDynamicPressure()) {
    const ParamInfo& q = CaseParameterOf(CaseParameter::kQMin);
    std::ostringstream s;
    s << q.name << ": must be below the entry dynamic pressure "
      << params.EntryDynamicPressure() / q.unit.si_per_unit << " " << q.unit.text << " (is "
      << Real(q.name) << ")";
    if (why) *why = s.str();
    return false;
  }
  std::string inner;
  if (!params.IsValid(&inner)) {
    // Name the user-facing key, not the internal field.
    if (const size_t colon = inner.find(':'); colon != std::string::npos)
      inner = KeyOfModelField(inner.substr(0, colon)) + inner.substr(colon);
    if (why) *why = inner;
    return false;
  }
  // A parameter of one job kind only may not leave its default in another.
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i)
    if (!t[i].only_mode.empty() && values_[i] != t[i].default_value &&
        Text("mode") != t[i].only_mode) {
      if (why) *why = std::string(t[i].name) + ": only for mode = \"" + std::string(t[i].only_mode) + "\"";
      return false;
    }
  if (Real("guidance_step_s") > Real("guidance_cycle_s")) {
    if (why) *why = "guidance_step_s: must not exceed guidance_cycle_s";
    return false;
  }
  const int64_t segments = std::get<int64_t>(Get("segments"));
  if (segments > Nodes() - 1) {
    if (why)
      *why = "segments: " + std::to_string(segments) + " segments need at least " +
             std::to_string(segments + 1) + " nodes (nodes is " + std::to_string(Nodes()) + ")";
    return false;
  }
  if (std::get<int64_t>(Get("mesh_min_degree")) > std::get<int64_t>(Get("mesh_max_degree"))) {
    if (why) *why = "mesh_min_degree: must not exceed mesh_max_degree";
    return false;
  }
  const CaseSolver::Options solver = SolverOptions();
  if (!solver.IsValid(&inner)) {
    // The verification's fields under the user's key.
    if (inner.rfind("sample_interval:", 0) == 0 || inner.rfind("step:", 0) == 0) {
      std::ostringstream m;
      m << "verify_step_s: must lie in (0, " << solver.verification.sample_interval
        << "] s, the interval of the stored RK4 samples (is " << Real("verify_step_s") << ")";
      inner = m.str();
    }
    if (why) *why = inner;
    return false;
  }
  return true;
}

namespace {
// What `spec`'s job kind stored before `info` existed meant by it
// (ParamInfo::stored_before): the identity text leaves the key out there.
const ParamValue& ValueBefore(const ParamInfo& info, const CaseSpec& spec) {
  if (info.stored_before && (info.only_mode.empty() || info.only_mode == spec.Text("mode")))
    return *info.stored_before;
  return info.default_value;
}
}  // namespace

std::string CaseSpec::CanonicalText() const {
  std::string s;
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i) {
    const ParamValue& v = values_[i];
    if (t[i].added_later && v == ValueBefore(t[i], *this)) continue;
    s += std::string(t[i].name) + "=";
    if (const double* d = std::get_if<double>(&v))
      s += ExactDouble(*d);
    else
      s += FormatParamValue(v);
    s += "\n";
  }
  return s;
}

std::string CaseSpec::Hash() const { return Sha256Hex(CanonicalText()); }

std::string CaseSpec::PlanHash() const {
  CaseSpec plan = *this;
  std::string why;
  // The flight keys as a case stored before them had them: plans keep their
  // identity when a flight key is added.
  for (const char* k : kFlightKeys) plan.Set(k, ValueBefore(*FindCaseParameter(k), plan), &why);
  return plan.Hash();
}

std::string CaseSpec::ProblemHash() const {
  const CaseSpec defaults;
  CaseSpec problem = *this;
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i].role == ParamRole::kMesh || t[i].role == ParamRole::kSolver)
      problem.values_[i] = defaults.values_[i];
  return problem.Hash();
}

std::string CaseSpec::Label() const {
  const CaseSpec d;
  std::string s;
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i)
    if ((values_[i] != d.values_[i] && t[i].name != "verify" && t[i].name != "verify_step_s") ||
        t[i].name == "nodes")
      s.append(s.empty() ? "" : " ").append(t[i].name).append("=").append(FormatParamValue(values_[i]));
  return s;
}

nlohmann::json CaseSpec::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i) {
    const std::string key(t[i].name);
    std::visit(
        [&](const auto& x) {
          using X = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<X, std::monostate>)
            j[key] = nullptr;
          else
            j[key] = x;
        },
        values_[i]);
  }
  return j;
}

bool CaseSpec::FromJson(const nlohmann::json& j, CaseSpec* spec, std::string* why) {
  CaseSpec s;
  for (const auto& [key, v] : j.items()) {
    ParamValue value;
    if (v.is_null()) value = std::monostate{};
    else if (v.is_boolean()) value = v.get<bool>();
    else if (v.is_number_integer()) value = v.get<int64_t>();
    else if (v.is_number()) value = v.get<double>();
    else if (v.is_string()) value = v.get<std::string>();
    else {
      if (why) *why = key + ": unsupported JSON value";
      return false;
    }
    if (!s.Set(key, value, why)) return false;
  }
  // A key the stored case does not name: what the program did before it.
  for (const ParamInfo& info : CaseParameterTable())
    if (info.stored_before && !j.contains(std::string(info.name)) &&
        !s.Set(info.name, ValueBefore(info, s), why))
      return false;
  *spec = std::move(s);
  return true;
}

void KeysGiven::Note(std::string_view key) {
  mesh_size = mesh_size || key == "nodes" || key == "segments";
  linear_solver = linear_solver || key == "linear_solver";
}

void ApplyMeshDependentDefaults(const KeysGiven& given, CaseSpec* spec) {
  std::string why;
  const bool adaptive = spec->Text("mesh") == "adaptive";
  if (adaptive && !given.mesh_size) {
    spec->Set("nodes", int64_t{kAdaptiveStartNodes}, &why);
    spec->Set("segments", int64_t{kAdaptiveStartSegments}, &why);
  }
  if (!given.linear_solver && (adaptive || std::get<int64_t>(spec->Get("segments")) > 1))
    spec->Set("linear_solver", std::string(kKktLinearSolver), &why);
}

}  // namespace cavopt
