// The one parameter struct of a CAV case: vehicle, environment, boundary
// conditions, path bounds, the study parameters (q_min, Q_max, (L/D)max) and
// the cost weights. Everything is SI (angles in radians). Nothing in the model,
// the transcription or the propagator reads a constant from anywhere else.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>

namespace cavopt {

/// Vehicle and environment constants in one consistent unit system. The model
/// functions are unit-agnostic: fed SI constants they work in SI, fed the
/// canonical constants of spec §7 (see canonical_units.hpp) they work there.
/// S is double everywhere except in the post-optimal sensitivities, which run
/// the model with a Jet here to differentiate J with respect to a constant.
template <class S>
struct BasicModelConstants {
  S mass = 687.0;             // m [kg]                     spec §1
  S area = 0.6;               // S [m^2]
  S cd0 = 0.043;              // C_D0
  S k_polar = 1.0;            // K, C_D = C_D0 + K C_L^2
  S cl_alpha = 1.0;           // C_Lalpha [1/rad]
  S rho0 = 1.225;             // sea-level density [kg/m^3]
  S scale_height = 6914.0;    // H [m]
  S omega = 7.29e-5;          // Earth rotation rate [rad/s], about +z
  S re = 6378145.0;           // Earth radius [m]
  S mu = 3.986e14;            // gravitational parameter [m^3/s^2]
  S kq = 1.9987e8;            // stagnation heating constant [W/m^2]
  S g0 = 9.80665;             // load-limit gravity [m/s^2]

  S CircularSpeed() const { using std::sqrt; return sqrt(mu / re); }  // v_c = sqrt(mu/Re)
  S ClStar() const { using std::sqrt; return sqrt(cd0 / k_polar); }    // C_L* = sqrt(C_D0/K)
  S AlphaHat() const { return ClStar() / cl_alpha; }                  // alpha of max L/D [rad]
  S LdMax() const { return ClStar() / (2.0 * cd0); }                  // C_L*/(2 C_D0)
};
using ModelConstants = BasicModelConstants<double>;

/// Which of the two mirror-image optimum branches (spec §11) a case aims for.
enum class BankBranch { kNegative, kPositive };

struct CavParameters {
  ModelConstants model;

  // Boundary conditions, spec §3.
  Eigen::Vector3d r0{6415145.0, 0.0, 0.0};
  Eigen::Vector3d v0{0.0, 7137.9, 0.0};
  Eigen::Vector3d rf{5773486.0, 2710645.0, 0.0};
  double speed_f = 1219.0;                 // V(tf) [m/s]
  double gamma_f = -89.9 * M_PI / 180.0;   // gamma(tf) [rad]
  double alpha_f = 0.0;                    // alpha(tf) [rad]
  double tf_min = 0.0, tf_max = 5000.0;    // [s]

  // Path bounds, spec §4.
  double position_bound = 9.6227e6;        // |x|,|y|,|z| and |r| upper [m]
  double velocity_bound = 10706.85;        // |vx|,|vy|,|vz| and V upper [m/s]
  double speed_min = 10.0;                 // V lower [m/s]
  double alpha_min = 0.0;                  // [rad]
  double alpha_max = 25.0 * M_PI / 180.0;  // [rad]
  double sigma_bound = 6.0 * M_PI;         // |sigma| [rad]
  double u_alpha_max = 10.0 * M_PI / 180.0;  // [rad/s]
  double u_sigma_max = 30.0 * M_PI / 180.0;  // [rad/s]
  double accel_max_g = 45.0;               // a <= accel_max_g * g0

  // Study parameters, spec §4 and §10.
  double q_min = 11970.0;                  // [Pa]
  std::optional<double> heat_load_max;     // Q_max [J/m^2]; none = unbounded

  // Cost weights, spec §5.
  double k1 = 1.0, k2 = 1.0, k3 = 0.1;

  BankBranch branch = BankBranch::kNegative;

  // Guidance re-solves (spec §10, Chapter 6): the current alpha and sigma
  // held as initial conditions so the commands stay continuous, and the
  // thesis's proposed loosened terminal speed, V(tf) in V_f -/+ window.
  std::optional<double> alpha0, sigma0;    // [rad]; none = free
  double speed_f_window = 0.0;             // [m/s]; 0 = V(tf) = V_f exactly
  /// gamma(tf) in gamma_f -/+ this (clipped to [-90, 90] deg) [rad]; 0 =
  /// gamma(tf) = gamma_f exactly.
  double gamma_f_window = 0.0;
  /// Drop the path constraints at node 0: its state is the true current
  /// state, which the NLP cannot change, and a dispersed vehicle may be just
  /// outside a path bound (q below q_min at a skip's apex) when re-solving.
  bool relax_initial_path = false;
  /// The closest-approach problem (CaseSolver's reach check, issue 37): > 0
  /// frees the final position on the sphere |r| = |rf| and adds
  /// target_miss_weight |r(tf) - rf|^2 (canonical lengths, spec §7) to J.
  /// 0 = rf is a boundary condition (spec §3).
  double target_miss_weight = 0.0;
  /// The lowest-heat-load problem (CaseSolver's heat check, issue 36): > 0
  /// drops the heat-load limit Q <= Q_max and adds heat_load_weight Q to J,
  /// Q in GJ/m^2 (the heat row's unit, node_functions.hpp: kHeatRowJM2).
  /// 0 = Q_max is a constraint (spec §4).
  double heat_load_weight = 0.0;

  /// The nominal case of the spec (Tables 4.1-4.3, k = 1, 1, 0.1).
  static CavParameters Nominal() { return {}; }

  /// (L/D)max study rule, spec §10 (Eqs. 5.4-5.5): keeps C_L* (and alpha-hat)
  /// fixed and sets C_D0 and K so that C_L*/(2 C_D0) = ld_max.
  void SetLdMax(double ld_max);

  /// 0.5 rho(h0) |v0|^2 at the entry point [Pa]; q_min must stay below it.
  double EntryDynamicPressure() const;

  /// False, with the offending field named in *why, if the case is unusable.
  bool IsValid(std::string* why) const;
};

}  // namespace cavopt
