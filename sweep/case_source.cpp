#include "sweep/case_source.hpp"

#include <algorithm>

namespace cavopt {

CaseSourceView::CaseSourceView(const ResultsReader& results, std::vector<Case> cases)
    : results_(results), cases_(std::move(cases)) {}

bool CaseSourceView::Has(const CaseSpec& spec) const {
  const std::string hash = spec.Hash();
  return std::any_of(cases_.begin(), cases_.end(), [&](const Case& c) { return c.spec.Hash() == hash; });
}

std::vector<AddedCase> StoredAddedCases(const ResultsReader& reader, int64_t study_id,
                                        int first_position) {
  Statement q = reader.db().Prepare(
      "SELECT sj.job_id, j.planned_seed_job_id FROM study_job sj JOIN job j USING (job_id)"
      " WHERE sj.study_id = ? AND sj.position >= ? ORDER BY sj.position");
  q.Bind(1, study_id).Bind(2, int64_t{first_position});
  std::vector<AddedCase> out;
  while (q.Step())
    out.push_back({q.Int(0), q.IsNull(1) ? std::nullopt : std::optional<int64_t>(q.Int(1))});
  return out;
}

}  // namespace cavopt
