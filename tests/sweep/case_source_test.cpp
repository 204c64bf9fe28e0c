// A case source that adds a case while the run goes on (issue 31): the run
// registers, plans, solves and polishes it like the study's own, and a run
// killed while it solves resumes with it, neither lost nor doubled.
#include "sweep/case_source.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "results_schema/results_reader.hpp"
#include "sweep/sweep_runner.hpp"
#include "tests/results_schema/store_test_support.hpp"
#include "tests/sweep/run_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::RealWorkers;
using testing::TempDir;

// Three cases at N = 30, one polishing pass.
StudyDefinition ThreeCases() {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(ParseStudyText(R"(
[study]
name = "added"
polish_passes = 1
[base]
nodes = 30
[[sweep]]
kind = "grid"
q_min_kpa = [11.97, 17.0, 23.94]
)", "added.toml", &s, &errors));
  return s;
}

// Adaptive sampling along q_min: once every case of the study is solved, one
// more a third of the way across the interval where J changes most (so it
// depends on the first round's results, and lies nearest the interval's
// lower end). A case the run has already is not asked for again.
class RefiningSource : public CaseSource {
 public:
  explicit RefiningSource(const StudyDefinition& study) : file_(study) {}
  const StudyDefinition& Study() const override { return file_.Study(); }
  std::vector<StudyCase> Initial() const override { return file_.Initial(); }

  std::vector<CaseSpec> More(const CaseSourceView& view) override {
    ++asked;
    std::set<std::string> initial;
    for (const StudyCase& c : Initial()) initial.insert(c.spec.Hash());
    std::vector<std::pair<double, double>> q_and_j;
    for (const CaseSourceView::Case& c : view.Cases()) {
      if (!initial.count(c.spec.Hash())) continue;
      if (!c.solved) return {};
      Statement q = view.Results().db().Prepare("SELECT cost_J FROM solution WHERE job_id = ?");
      q.Bind(1, c.job_id);
      EXPECT_TRUE(q.Step());
      q_and_j.emplace_back(c.spec.Real("q_min_kpa"), q.Double(0));
    }
    std::sort(q_and_j.begin(), q_and_j.end());
    size_t widest = 0;
    for (size_t i = 1; i + 1 < q_and_j.size(); ++i)
      if (std::abs(q_and_j[i + 1].second - q_and_j[i].second) >
          std::abs(q_and_j[widest + 1].second - q_and_j[widest].second))
        widest = i;
    const double lo = q_and_j[widest].first, hi = q_and_j[widest + 1].first;
    CaseSpec spec = Study().base;
    std::string why;
    EXPECT_TRUE(spec.Set("q_min_kpa", lo + (hi - lo) / 3, &why)) << why;
    added = spec;
    if (view.Has(spec)) {
      ++had_it;
      return {};
    }
    return {spec};
  }

  int asked = 0, had_it = 0;
  CaseSpec added;

 private:
  StudyCaseSource file_;
};

// The study's jobs, each once, by link position.
std::vector<int64_t> LinkedJobs(const ResultsReader& r) {
  std::vector<int64_t> ids;
  Statement q = r.db().Prepare(
      "SELECT job_id FROM study_job JOIN study USING (study_id) WHERE name = 'added' ORDER BY position");
  while (q.Step()) ids.push_back(q.Int(0));
  return ids;
}

// Per case: its J to the bit and the case its planned start was seeded from.
std::map<std::string, std::string> Outcomes(const ResultsReader& r) {
  std::map<std::string, std::string> out;
  Statement q = r.db().Prepare(
      "SELECT j.case_hash, printf('%.17g', s.cost_J), coalesce(sj.case_hash, 'cold') FROM job j"
      " JOIN solution s USING (job_id) LEFT JOIN job sj ON sj.job_id = j.planned_seed_job_id");
  while (q.Step()) out[q.Text(0)] = q.Text(1) + " from " + q.Text(2);
  return out;
}

// The stored case nearest the added one in q_min among the study's own.
int64_t NearestInitial(const ResultsReader& r, const std::vector<int64_t>& ids, double q) {
  int64_t best = 0;
  double best_d = 1e300;
  for (size_t i = 0; i + 1 < ids.size(); ++i) {
    const double d = std::abs(r.Job(ids[i]).spec.Real("q_min_kpa") - q);
    if (d < best_d) best = ids[i], best_d = d;
  }
  return best;
}

TEST(CaseSource, ACaseAddedAfterTheFirstRoundIsSeededFromItsNearestSolvedNeighbour) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  const StudyDefinition study = ThreeCases();
  RefiningSource source(study);
  const SweepRunner::Summary s = RunSweep(RealWorkers(), source, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
  EXPECT_EQ(s.cases, 4);
  EXPECT_EQ(s.solved, 4);
  EXPECT_EQ(source.had_it, 1);  // asked again once its case was in: nothing more

  const ResultsReader r(db);
  const std::vector<int64_t> ids = LinkedJobs(r);
  ASSERT_EQ(ids.size(), 4u);
  const int64_t x = ids.back();
  EXPECT_EQ(r.Job(x).case_hash, source.added.Hash());
  const auto sol = r.Solution(x);
  ASSERT_TRUE(sol && sol->converged);
  // Its planned start: warm from the nearest solved case, that case's
  // planned start's solution named exactly (README: dependants are seeded
  // from the planned start, whichever of the seed's starts ended first),
  // after every first solve of the study's cases.
  const std::string planned = " FROM attempt WHERE job_id = " + std::to_string(x) +
                              " AND round = 1 AND start = 'planned'";
  ASSERT_EQ(Count(r.db(), "SELECT count(*)" + planned), 1);
  const int64_t seed = Count(r.db(), "SELECT seed_job_id" + planned);
  EXPECT_EQ(seed, NearestInitial(r, ids, source.added.Real("q_min_kpa")));
  EXPECT_EQ(Count(r.db(), "SELECT planned_seed_job_id FROM job WHERE job_id = " + std::to_string(x)), seed);
  EXPECT_EQ(Count(r.db(), "SELECT seed_attempt" + planned),
            Count(r.db(), "SELECT attempt FROM attempt WHERE converged AND round = 1 AND start = 'planned'"
                          " AND job_id = " + std::to_string(seed)));
  EXPECT_EQ(Count(r.db(), "SELECT outcome = 'converged'" + planned), 1);
  // Polished like the others: round 2 starts it from a neighbour, and starts
  // a neighbour from it; its verdict is written.
  const std::string xs = std::to_string(x);
  EXPECT_GE(Count(r.db(), "SELECT count(*) FROM attempt WHERE round = 2 AND job_id = " + xs), 1);
  EXPECT_GE(Count(r.db(), "SELECT count(*) FROM attempt WHERE round = 2 AND seed_job_id = " + xs), 1);
  EXPECT_EQ(Count(r.db(), "SELECT optimum_check IN ('fixed_point', 'pass_limit') FROM job"
                          " WHERE job_id = " + xs), 1);
}

// Polls the database until `sql` gives 1; false after 60 s.
TEST(CaseSource, AKilledRunResumesWithTheAddedCaseNeitherLostNorDoubled) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  const StudyDefinition study = ThreeCases();
  // The study's cases are jobs 1-3 of the fresh database; a worker of any
  // later job (the added one) waits a second first, so the kill finds it solving.
  const std::string slow = dir.File("slow_worker.sh");
  std::ofstream(slow) << "#!/bin/sh\n[ \"$5\" -gt 3 ] && sleep 1\nexec " << CAVOPT_BINARY << " \"$@\"\n";
  std::filesystem::permissions(slow, std::filesystem::perms::owner_all);
  // Killed while the added case solves; 0.3 s on, its worker has started
  // (not between fork and exec, holding the run's lock).
  const testing::KilledRun k = testing::RunAndKillWhen(
      db, "SELECT count(*) = 1 FROM job j JOIN study_job USING (job_id) WHERE position = 3 AND j.status = 'running'",
      60, 300000, [&] {
        RefiningSource source(study);
        SweepRunner::Options o;
        o.worker_binary = slow;
        RunSweep(o, source, db);
      });
  ASSERT_TRUE(k.reached) << "the added case never started";
  ASSERT_TRUE(k.killed);
  int64_t planned_seed = 0;
  {
    const ResultsReader r(db);
    ASSERT_EQ(LinkedJobs(r).size(), 4u);
    EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE status = 'done'"), 3);
    planned_seed = Count(r.db(), "SELECT planned_seed_job_id FROM job WHERE job_id = 4");
    EXPECT_GT(planned_seed, 0);
  }

  RefiningSource again(study);
  const SweepRunner::Summary s = RunSweep(RealWorkers(), again, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
  EXPECT_EQ(s.cases, 4);
  EXPECT_EQ(s.solved, 1);  // the added case; the study's three were solved before
  EXPECT_EQ(again.had_it, again.asked);  // its case was in the run from the start
  const ResultsReader r(db);
  const std::vector<int64_t> ids = LinkedJobs(r);
  ASSERT_EQ(ids.size(), 4u);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job"), 4);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE status = 'done'"), 4);
  EXPECT_EQ(Count(r.db(), "SELECT planned_seed_job_id FROM job WHERE job_id = 4"), planned_seed);
  // The start in flight at the kill: closed as interrupted, made once more.
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM attempt WHERE job_id = 4 AND round = 1"
                          " AND start = 'planned' AND outcome = 'interrupted'"), 1);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM attempt WHERE job_id = 4 AND round = 1"
                          " AND start = 'planned' AND outcome = 'converged'"), 1);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM (SELECT job_id FROM attempt WHERE outcome NOT IN"
                          " ('running', 'interrupted') GROUP BY job_id, round, start, seed_job_id,"
                          " seed_attempt HAVING count(*) > 1)"), 0);

  // Against an uninterrupted run: every case the same J to the bit, planned
  // from the same case.
  const std::string clean = dir.File("clean.db");
  RefiningSource whole(study);
  ASSERT_EQ(RunSweep(RealWorkers(), whole, clean).outcome, SweepRunner::Outcome::kFinished);
  EXPECT_EQ(Outcomes(r), Outcomes(ResultsReader(clean)));
}

}  // namespace
}  // namespace cavopt
