#include <stdexcept>

#include "sweep/job_kind.hpp"

namespace cavopt {

JobKinds::JobKinds() {
  kinds_.push_back(MakeOptimizeJobKind());
  kinds_.push_back(MakeGuidanceJobKind());
}

JobKind& JobKinds::For(const CaseSpec& spec) {
  const std::string& mode = spec.Text("mode");
  for (const auto& k : kinds_)
    if (k->Name() == mode) return *k;
  throw std::invalid_argument("no job kind for mode = \"" + mode + "\"");
}

const JobKind& JobKinds::For(const CaseSpec& spec) const {
  return const_cast<JobKinds*>(this)->For(spec);
}

}  // namespace cavopt
