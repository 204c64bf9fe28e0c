#include <stdexcept>

#include "sweep/job_kind.hpp"

namespace cavopt {

JobKinds::JobKinds() {
  kinds_.push_back(MakeOptimizeJobKind());
  kinds_.push_back(MakeGuidanceJobKind());
}

JobKind& JobKinds::For(const CaseSpec& spec) {
  return *kinds_[Index(spec)];
}

const JobKind& JobKinds::For(const CaseSpec& spec) const { return *kinds_[Index(spec)]; }

size_t JobKinds::Index(const CaseSpec& spec) const {
  const std::string& mode = spec.Text("mode");
  for (size_t i = 0; i < kinds_.size(); ++i)
    if (kinds_[i]->Name() == mode) return i;
  throw std::invalid_argument("no job kind for mode = \"" + mode + "\"");
}

}  // namespace cavopt
