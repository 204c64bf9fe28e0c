// The CAV problem of the spec with given parameters, as a TranscribedProblem:
// its LGL transcription on any mesh (cav_transcription.hpp), continuation
// (continuation.hpp), the Patterson-Hager-Rao error estimate (mesh_error.hpp)
// and the certificate (solution_certificate.hpp).
#pragma once

#include "core/cav_parameters.hpp"
#include "core/cav_transcription.hpp"
#include "core/transcribed_problem.hpp"

namespace cavopt {

class CavProblem final : public TranscribedProblem {
 public:
  explicit CavProblem(const CavParameters& params) : params_(params) {}
  const CavParameters& params() const { return params_; }

  std::unique_ptr<Transcription> Transcribe(const Mesh& mesh) const override;
  StartPoint Transfer(const Transcription& from, const StartPoint& solution,
                      const Transcription& to) const override;
  std::vector<double> EstimateMeshError(const Transcription& on, const Eigen::VectorXd& z,
                                        std::vector<double>* peaks) const override;
  SolutionCertificate Certify(const SolutionCertificate::Options& options,
                              const Transcription& on, const StartPoint& point) const override;

  /// `t` as the CAV transcription it must be (std::invalid_argument if it is
  /// another problem's).
  static const CavTranscription& Of(const Transcription& t);

 private:
  CavParameters params_;
};

}  // namespace cavopt
