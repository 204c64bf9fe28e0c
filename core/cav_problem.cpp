#include "core/cav_problem.hpp"

#include <stdexcept>

#include "core/continuation.hpp"
#include "core/mesh_error.hpp"

namespace cavopt {

const CavTranscription& CavProblem::Of(const Transcription& t) {
  const auto* cav = dynamic_cast<const CavTranscription*>(&t);
  if (!cav)
    throw std::invalid_argument(std::string("CAV problem: a ") + ToString(t.Scheme()) +
                                " transcription of another problem");
  return *cav;
}

std::unique_ptr<Transcription> CavProblem::Transcribe(const Mesh& mesh) const {
  return std::make_unique<CavTranscription>(params_, mesh);
}

StartPoint CavProblem::Transfer(const Transcription& from, const StartPoint& solution,
                                const Transcription& to) const {
  return TransferSolution(Of(from), solution, Of(to));
}

std::vector<double> CavProblem::EstimateMeshError(const Transcription& on,
                                                  const Eigen::VectorXd& z,
                                                  std::vector<double>* peaks) const {
  return cavopt::EstimateMeshError(Of(on), z, peaks);
}

SolutionCertificate CavProblem::Certify(const SolutionCertificate::Options& options,
                                        const Transcription& on, const StartPoint& point) const {
  return CertifySolution(options, Of(on), point);
}

}  // namespace cavopt
