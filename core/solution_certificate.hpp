// Evidence that a converged NLP solution satisfies the optimality conditions
// of the continuous CAV problem (issue 15): the costates from the defect
// multipliers (costate_estimate.hpp), the path-constraint multipliers, the
// Hamiltonian at every node, and the transversality conditions that apply.
//
//   SolutionCertificate::Options options;
//   SolutionCertificate c = CertifySolution(options, transcription, point);
//   std::cout << c.Report();
//
// Everything is SI: J per metre, per m/s, per rad; H in J per second.
#pragma once

#include <Eigen/Core>
#include <string>

#include "core/cav_transcription.hpp"
#include "core/ipopt_solver.hpp"

namespace cavopt {

struct SolutionCertificate {
  /// The verdict's thresholds. Measured on the nominal case: adaptive meshes
  /// (zero mode) reach spreads of 2e-4 to 9e-4 and transversality residuals
  /// below 1e-3; the thesis's global segment 0.03 (M = 100) and 0.10 (M = 50),
  /// with end-point costates off by 0.2 to 0.8 (the LGL end-point estimates;
  /// Garg et al. 2010), so it fails, as it should.
  struct Options {
    /// Largest (max H - min H) / Hamiltonian scale (see below).
    double max_hamiltonian_spread = 0.01;
    /// Largest relative residual of a transversality condition.
    double max_transversality = 0.01;
    bool IsValid(std::string* why) const;
  };

  Eigen::MatrixXd costate;          // [node][8]: lambda_r (J/m), lambda_v (J/(m/s)), lambda_alpha, lambda_sigma (J/rad)
  /// [node][4] multiplier densities of |r|, V, q and a (J per constraint unit
  /// per second: per m, per m/s, per Pa, per g0). Ipopt's sign: > 0 where the
  /// upper bound holds, < 0 where the lower one does, 0 when inactive.
  Eigen::MatrixXd path_multiplier;
  /// [node] H = g + nu_Q Qdot + lambda' f [J/s], nu_Q the heat-load row's
  /// multiplier (0 unless the limit holds).
  Eigen::VectorXd hamiltonian;
  /// The size of the terms that must cancel in H, max over the nodes of
  /// |g| + |nu_Q Qdot| + sum_i |lambda_i f_i| [J/s]: what the spread is
  /// measured against.
  double hamiltonian_scale = 0.0;
  /// What H must equal along the optimum: 0 with tf free, minus the tf
  /// bound's multiplier when that bound holds [J/s].
  double hamiltonian_target = 0.0;
  /// (max H - min H) / scale, and max |H - target| / scale.
  double hamiltonian_spread = 0.0;
  double hamiltonian_deviation = 0.0;
  /// Relative residuals of the transversality conditions (0 when a condition
  /// does not apply): lambda_sigma(tf) = 0 (sigma(tf) free); lambda_alpha(0)
  /// = 0 and lambda_sigma(0) = 0 when alpha(0), sigma(0) are free; and
  /// lambda_v(tf) = nu_gamma d sin(gamma)/dv + nu_V dV/dv from the terminal
  /// rows' multipliers. Each against the largest |lambda| of its kind.
  double transversality_sigma_f = 0.0;
  double transversality_v_f = 0.0;
  double transversality_initial = 0.0;
  /// Largest jump between the two sides' costate estimates at a breakpoint,
  /// relative to the largest |lambda| of the state (0 on one segment).
  double breakpoint_jump = 0.0;
  bool passed = false;
  /// "pass", or "fail: " and the failed checks with their values and limits.
  std::string verdict;
  Options options;

  double MaxTransversality() const;
  std::string Report() const;
};

/// The certificate of `point` (a solution of `nlp`, with its multipliers).
/// A point without multipliers gets an empty certificate that fails.
SolutionCertificate CertifySolution(const SolutionCertificate::Options& options,
                                    const CavTranscription& nlp, const StartPoint& point);

}  // namespace cavopt
