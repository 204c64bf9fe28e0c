// Quantities derived from a trajectory for people and plots (spec §2, §9):
// altitude, speed, gamma, q, heating, load, energy, downtrack/crosstrack, and
// the scalar figures of merit of a solution (cost terms, maxima).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/cav_parameters.hpp"
#include "core/cav_transcription.hpp"
#include "core/solution_certificate.hpp"
#include "core/trajectory.hpp"

namespace cavopt {

/// Downtrack and crosstrack of spec §9 (Appendix E), relative to the entry.
struct TrackFrame {
  Eigen::Vector3d u1, u2, u3;
  double re;
  TrackFrame(const Eigen::Vector3d& r0, const Eigen::Vector3d& v0, double re);
  double DowntrackM(const Eigen::Vector3d& r) const;
  double CrosstrackM(const Eigen::Vector3d& r) const;        // |r3| as in the source
  double SignedCrosstrackM(const Eigen::Vector3d& r) const;  // sign of r3 kept
};

/// The per-node table of the CSV output, SI with unit-named columns.
struct NodeTable {
  std::vector<std::string> columns;  // e.g. "t_s", "alpha_deg"
  Eigen::MatrixXd rows;              // one row per node
  int Column(const std::string& name) const;  // -1 if absent
};
/// The node table's column names, in order. The last 13 are the
/// certificate's (issue 15): the costates lambda_x_per_m ... lambda_sigma_per_rad
/// (J per unit of the state), the path multipliers mu_radius_per_m_s ...
/// mu_accel_per_g_s (J per unit of the constraint per second, Ipopt's sign)
/// and hamiltonian_per_s; NaN without a certificate.
std::vector<std::string> NodeTableColumns();
NodeTable MakeNodeTable(const CavParameters& params, const LglTrajectory& trajectory,
                        const SolutionCertificate* certificate = nullptr);
/// The same columns at arbitrary times (clamped to [0, tf]): state and
/// control by barycentric interpolation, the derived outputs recomputed from
/// them, the heat load interpolated from its node values; the certificate's
/// columns NaN (they exist at the nodes only).
NodeTable MakeSampleTable(const CavParameters& params, const LglTrajectory& trajectory,
                          const Eigen::VectorXd& times);
/// Altitude |r| - Re of a state [m].
double AltitudeM(const State<double>& x, const ModelConstants& model);

/// The columns of a propagated (RK4) trajectory's table, in order: the state
/// in SI, alpha and sigma in degrees, altitude, speed, downtrack, crosstrack.
std::vector<std::string> PropagatedTableColumns();
/// A propagated trajectory (verification, or a guided flight) as that table.
NodeTable MakePropagatedTable(const CavParameters& params, const SampledTrajectory& samples);

/// 0, dt, 2 dt, ... and tf itself as the last time.
Eigen::VectorXd UniformTimes(double tf, double dt);

/// Scalar results of a solution (the JSON summary's physics), SI / degrees.
struct SolutionMetrics {
  double cost_J = 0, term1 = 0, term2 = 0, term3 = 0;
  double total = 0;  // Table 4.6: term1 + term2 + term3 + alpha_max_deg
  double tf_s = 0;
  double alpha_max_deg = 0;
  double heat_load_mj_m2 = 0;
  double max_crosstrack_km = 0;
  double max_q_kpa = 0, min_q_kpa = 0;
  double max_accel_g = 0;
  double max_heat_rate_w_m2 = 0;
  /// Every figure NaN (unknown; NULL in the store).
  static SolutionMetrics Unknown();
};
SolutionMetrics ComputeMetrics(const CavTranscription& transcription, const Eigen::VectorXd& z);

}  // namespace cavopt
