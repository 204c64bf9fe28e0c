#include "core/trajectory.hpp"

#include <algorithm>
#include <stdexcept>

namespace cavopt {

LglTrajectory::LglTrajectory(const Mesh& mesh, double tf, Eigen::MatrixXd values)
    : tf_(tf), values_(std::move(values)), tau_(NodeTaus(mesh)) {
  if (values_.cols() != kNodeDim)
    throw std::invalid_argument("LglTrajectory: values need 10 columns");
  interp_ = SegmentedInterpolant(mesh, values_);
}

NodeVector LglTrajectory::At(double t) const {
  const double tc = std::clamp(t, 0.0, tf_);
  return interp_(2.0 * tc / tf_ - 1.0);
}

Eigen::VectorXd LglTrajectory::Times() const {
  return (tau_.array() + 1.0) * (0.5 * tf_);
}

SampledTrajectory::SampledTrajectory(Eigen::VectorXd times, Eigen::MatrixXd values)
    : times_(std::move(times)), values_(std::move(values)) {
  if (times_.size() < 2 || values_.rows() != times_.size() || values_.cols() != kNodeDim)
    throw std::invalid_argument("SampledTrajectory: need >= 2 samples of 10 values");
}

NodeVector SampledTrajectory::At(double t) const {
  const int n = static_cast<int>(times_.size());
  if (t <= times_(0)) return values_.row(0).transpose();
  if (t >= times_(n - 1)) return values_.row(n - 1).transpose();
  const auto* it = std::upper_bound(times_.data(), times_.data() + n, t);
  const int j = static_cast<int>(it - times_.data());
  const double s = (t - times_(j - 1)) / (times_(j) - times_(j - 1));
  return ((1.0 - s) * values_.row(j - 1) + s * values_.row(j)).transpose();
}

}  // namespace cavopt
