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

// The second barycentric formula as sum_j w_j v_j / sum_j w_j, with the
// factors in a stack buffer and every loop vectorized: an RK4 verification
// at h = 1 ms evaluates the controls ~2.7 million times, and operator()'s
// allocation and second division per node were most of its time.
void BarycentricInterpolant::Evaluate(double t, double* out) const {
  const Eigen::Index m = nodes_.size(), d = values_.cols();
  constexpr Eigen::Index kMaxNodes = 512;
  if (m > kMaxNodes) {
    const Eigen::VectorXd v = (*this)(t);
    for (Eigen::Index c = 0; c < d; ++c) out[c] = v(c);
    return;
  }
  alignas(32) double buffer[kMaxNodes];
  Eigen::Map<Eigen::ArrayXd, Eigen::Aligned32> dx(buffer, m);
  dx = t - nodes_.array();
  Eigen::Index hit;
  if (dx.abs().minCoeff(&hit) == 0.0) {
    for (Eigen::Index c = 0; c < d; ++c) out[c] = values_(hit, c);
    return;
  }
  dx = bary_.array() / dx;  // now the factors w_j
  const double sum = dx.sum();
  for (Eigen::Index c = 0; c < d; ++c) out[c] = values_.col(c).dot(dx.matrix()) / sum;
}

}  // namespace cavopt
