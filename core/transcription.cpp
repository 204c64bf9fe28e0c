#include "core/transcription.hpp"

namespace cavopt {

const char* ToString(CollocationScheme s) {
  switch (s) {
    case CollocationScheme::kLgl: return "lgl";
    case CollocationScheme::kTrapezoidal: return "trapezoidal";
  }
  return "?";
}

DecodedSolution::DecodedSolution(const Transcription& t, const Eigen::VectorXd& z)
    : tf_(t.FinalTime(z)), interp_(t.mesh(), t.ValuesAtNodes(z)) {}

Eigen::VectorXd DecodedSolution::At(double t) const {
  const double tau = tf_ > 0 ? 2.0 * t / tf_ - 1.0 : -1.0;
  return interp_(tau);
}

}  // namespace cavopt
