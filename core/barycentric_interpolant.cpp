#include "core/barycentric_interpolant.hpp"

#include <cmath>
#include <stdexcept>

namespace cavopt {

BarycentricInterpolant::BarycentricInterpolant(Eigen::VectorXd nodes,
                                               Eigen::MatrixXd values)
    : nodes_(std::move(nodes)), values_(std::move(values)) {
  const int m = static_cast<int>(nodes_.size());
  if (m < 1 || values_.rows() != m)
    throw std::invalid_argument("BarycentricInterpolant: values must have one row per node");
  // Weights in log-magnitude form to avoid overflow for large M; only their
  // ratios matter (the second barycentric formula).
  Eigen::VectorXd logmag(m);
  Eigen::VectorXd sign = Eigen::VectorXd::Ones(m);
  for (int j = 0; j < m; ++j) {
    double s = 0.0;
    for (int k = 0; k < m; ++k) {
      if (k == j) continue;
      const double dx = nodes_(j) - nodes_(k);
      if (dx == 0.0) throw std::invalid_argument("BarycentricInterpolant: repeated node");
      s += std::log(std::abs(dx));
      if (dx < 0) sign(j) = -sign(j);
    }
    logmag(j) = -s;
  }
  const double top = logmag.maxCoeff();
  bary_.resize(m);
  for (int j = 0; j < m; ++j) bary_(j) = sign(j) * std::exp(logmag(j) - top);
}

int BarycentricInterpolant::Factors(double t, Eigen::VectorXd* w) const {
  const int m = static_cast<int>(nodes_.size());
  w->resize(m);
  double sum = 0.0;
  for (int j = 0; j < m; ++j) {
    const double dx = t - nodes_(j);
    if (dx == 0.0) return j;
    (*w)(j) = bary_(j) / dx;
    sum += (*w)(j);
  }
  *w /= sum;
  return -1;
}

Eigen::VectorXd BarycentricInterpolant::operator()(double t) const {
  Eigen::VectorXd w;
  const int hit = Factors(t, &w);
  if (hit >= 0) return values_.row(hit).transpose();
  return values_.transpose() * w;
}

double BarycentricInterpolant::Component(double t, int column) const {
  Eigen::VectorXd w;
  const int hit = Factors(t, &w);
  if (hit >= 0) return values_(hit, column);
  return values_.col(column).dot(w);
}

}  // namespace cavopt
