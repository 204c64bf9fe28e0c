#include "sweep/case_source.hpp"

namespace cavopt {

CaseSourceView::CaseSourceView(const ResultsReader& results, std::vector<Case> cases)
    : results_(results), cases_(std::move(cases)) {
  for (const Case& c : cases_) hashes_.insert(c.spec.Hash());
}

bool CaseSourceView::Has(const CaseSpec& spec) const { return hashes_.count(spec.Hash()) > 0; }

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
