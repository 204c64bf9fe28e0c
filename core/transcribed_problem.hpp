// An optimal control problem apart from any one mesh (issue 31): what the
// staged solve (case_solve_stages.hpp) needs to put it on a mesh, carry a
// solution from one mesh to another, estimate a solution's error per
// segment and certify a converged one. The CAV is one (cav_problem.hpp);
// a problem of another scheme or model implements these four and solves,
// refines and certifies with the same stages.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/ipopt_solver.hpp"
#include "core/solution_certificate.hpp"
#include "core/transcription.hpp"

namespace cavopt {

class TranscribedProblem {
 public:
  virtual ~TranscribedProblem() = default;
  /// The problem transcribed on `mesh`. Throws std::invalid_argument for a
  /// mesh the scheme cannot use.
  virtual std::unique_ptr<Transcription> Transcribe(const Mesh& mesh) const = 0;
  /// A start for `to` from a solution (primal, and duals if it has them) of
  /// `from`; both are this problem's transcriptions, on any meshes.
  virtual StartPoint Transfer(const Transcription& from, const StartPoint& solution,
                              const Transcription& to) const = 0;
  /// The estimated error of each segment of z's solution on `on`; with
  /// `peaks`, where in each segment (local tau) a split belongs.
  virtual std::vector<double> EstimateMeshError(const Transcription& on, const Eigen::VectorXd& z,
                                                std::vector<double>* peaks) const = 0;
  /// The optimality certificate of a KKT point of `on`.
  virtual SolutionCertificate Certify(const SolutionCertificate::Options& options,
                                      const Transcription& on, const StartPoint& point) const = 0;
};

}  // namespace cavopt
