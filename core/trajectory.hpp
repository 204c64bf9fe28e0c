// Trajectories in SI as functions of time: node values are never handed
// around as raw arrays but as objects that can be evaluated anywhere.
#pragma once

#include <Eigen/Core>

#include "core/cav_model.hpp"
#include "core/mesh.hpp"
#include "core/segmented_interpolant.hpp"

namespace cavopt {

/// (r, v, alpha, sigma, u_alpha, u_sigma) at one time, SI, angles in rad.
using NodeVector = Eigen::Matrix<double, kNodeDim, 1>;

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual double FinalTime() const = 0;
  /// The state and control at t; t is clamped to [0, FinalTime()], so the
  /// control is held at its final value past tf (spec §8).
  virtual NodeVector At(double t) const = 0;
};

/// A pseudospectral solution: the values at the mesh's LGL nodes and, on each
/// segment, the polynomial through its nodes (barycentric Lagrange
/// interpolation, spec §6, §8). One segment is the thesis's global polynomial.
class LglTrajectory final : public Trajectory {
 public:
  LglTrajectory() = default;
  /// values: one row per mesh node, SI.
  LglTrajectory(const Mesh& mesh, double tf, Eigen::MatrixXd values);

  double FinalTime() const override { return tf_; }
  NodeVector At(double t) const override;

  int NumNodes() const { return static_cast<int>(values_.rows()); }
  const Eigen::MatrixXd& values() const { return values_; }
  const Mesh& mesh() const { return interp_.mesh(); }
  /// Node positions in global tau = 2 t / tf - 1.
  const Eigen::VectorXd& tau() const { return tau_; }
  /// Node times t_k = (tau_k + 1) tf / 2 (t0 = 0).
  Eigen::VectorXd Times() const;
  NodeVector Node(int k) const { return values_.row(k).transpose(); }

 private:
  double tf_ = 0.0;
  Eigen::MatrixXd values_;
  Eigen::VectorXd tau_;
  SegmentedInterpolant interp_;
};

/// Dense samples joined by straight lines (a propagated trajectory).
class SampledTrajectory final : public Trajectory {
 public:
  SampledTrajectory(Eigen::VectorXd times, Eigen::MatrixXd values);
  double FinalTime() const override { return times_(times_.size() - 1); }
  NodeVector At(double t) const override;
  const Eigen::VectorXd& times() const { return times_; }
  const Eigen::MatrixXd& values() const { return values_; }

 private:
  Eigen::VectorXd times_;
  Eigen::MatrixXd values_;
};

}  // namespace cavopt
