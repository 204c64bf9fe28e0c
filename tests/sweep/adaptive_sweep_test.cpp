// An adaptive sweep over the CAV's cases (issue 38): the run inserts the
// points the sampler asks for as cases of the study, and stores the curve
// and its breakpoints; killed mid-sweep and resumed with another number of
// workers (1, 2, 4), it inserts the same points and solves nothing twice.
#include <gtest/gtest.h>

#include <cmath>

#include "results_schema/results_reader.hpp"
#include "results_schema/search_records.hpp"
#include "sweep/design_case_source.hpp"
#include "sweep/sweep_runner.hpp"
#include "tests/results_schema/store_test_support.hpp"
#include "tests/sweep/run_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::RealWorkers;
using testing::TempDir;

// Q_max over [2100, 2350] at N = 30 (k3 = 0.1), where the heat-load limit
// starts to hold (the unconstrained optimum's heat load is 2258 MJ/m^2):
// three start points and up to six inserted. (On this transcription J
// jumps between optima from case to case, so some brackets are jumps.)
StudyDefinition QmaxCurve() {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(ParseStudyText(R"(
[study]
name = "curve"
[base]
nodes = 30
k3 = 0.1
[[sweep]]
kind = "adaptive"
name = "qmax"
parameter = { heat_load_max_mj_m2 = { min = 2100, max = 2350 } }
start_points = 3
tolerance = 0.01
resolution = 40
bounds = ["heat_load_max_mj_m2"]
max_evaluations = 9
)", "curve.toml", &s, &errors)) << (errors.empty() ? "" : errors[0].ToString());
  return s;
}

// The sweep's points, values and breakpoints, to the bit.
std::string CurveRows(const ResultsReader& r) {
  std::string out;
  Statement q = r.db().Prepare(
      "SELECT state, coalesce(result, ''), evaluations,"
      " (SELECT group_concat(variables || ':' || evaluation || ':' || printf('%.17g', coalesce(objective, -1)), ' ')"
      "  FROM (SELECT * FROM design_search_step p WHERE p.name = d.name ORDER BY step)),"
      " (SELECT group_concat(kind || printf(':%.17g:%.17g:', lo, hi) || resolved, ' ')"
      "  FROM (SELECT * FROM design_breakpoint b WHERE b.name = d.name ORDER BY position))"
      " FROM design_search d");
  while (q.Step())
    for (int i = 0; i < 5; ++i) out += q.Text(i) + "|";
  return out;
}

TEST(AdaptiveSweep, InsertedPointsAreCasesOfTheStudyAndTheCurveIsStored) {
  TempDir dir;
  const std::string db = dir.File("c.db");
  SweepRunner::Options o = RealWorkers();
  o.workers = 1;
  ASSERT_EQ(RunSweep(o, QmaxCurve(), db).outcome, SweepRunner::Outcome::kFinished);
  const ResultsReader r(db);
  const std::vector<SearchRecord> searches = ReadSearchRecords(r.db());
  ASSERT_EQ(searches.size(), 1u);
  const SearchRecord& x = searches[0];
  EXPECT_EQ(x.kind, "adaptive");
  EXPECT_EQ(x.state, "finished") << x.reason;
  EXPECT_GT(x.evaluations, 3);  // points were inserted
  EXPECT_LE(x.evaluations, 9);
  // The points by value, from the interval's ends; each a case of the
  // study, its J its first solve's (as the sampler read it), its case
  // polished after the sweep to at most that J.
  ASSERT_EQ(static_cast<int>(x.steps.size()), x.evaluations);
  EXPECT_EQ(x.steps.front().variables.at(0), 2100.0);
  EXPECT_EQ(x.steps.back().variables.at(0), 2350.0);
  int polished = 0;
  for (size_t i = 0; i < x.steps.size(); ++i) {
    const SearchStepRecord& p = x.steps[i];
    if (i) {
      EXPECT_GT(p.variables[0], x.steps[i - 1].variables[0]);
    }
    ASSERT_TRUE(p.job_id.has_value());
    EXPECT_EQ(r.Job(*p.job_id).spec.Real("heat_load_max_mj_m2"), p.variables[0]);
    EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM study_job WHERE job_id = " + std::to_string(*p.job_id)), 1);
    const std::string job = std::to_string(*p.job_id);
    EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE optimum_check IN ('fixed_point', 'pass_limit')"
                            " AND job_id = " + job), 1);
    if (p.result != "solved") continue;
    const std::optional<SolutionRecord> s = r.Solution(*p.job_id);
    ASSERT_TRUE(s && s->converged);
    Statement first = r.db().Prepare("SELECT min(cost_J) FROM attempt WHERE converged = 1 AND coalesce(round, 0) <= 1"
                                     " AND job_id = " + job);
    ASSERT_TRUE(first.Step());
    EXPECT_EQ(*p.objective, first.Double(0));
    EXPECT_LE(s->metrics.cost_J, *p.objective);
    polished += s->metrics.cost_J < *p.objective;
    // The answer keeps its limit and reaches its target.
    EXPECT_LE(s->metrics.heat_load_mj_m2, p.variables[0] * (1 + 1e-6));
    EXPECT_LE(s->max_violation, 1e-5);
    ASSERT_EQ(p.gradient.size(), 1u);
    EXPECT_TRUE(std::isfinite(p.gradient[0]));
  }
  // Polishing lowers most of them (7 of 8 here): the replays must not read
  // the solutions, or a resumed sweep would insert other points.
  EXPECT_GE(polished, 1);
  // Every breakpoint is bracketed by two of the curve's points, adjacent,
  // and says which bounds changed.
  ASSERT_FALSE(x.breakpoints.empty());
  int limit_changes = 0;
  for (const BreakpointRecord& b : x.breakpoints) {
    limit_changes += b.kind == "active_set";
    EXPECT_EQ(b.parameter, "heat_load_max_mj_m2");
    EXPECT_LT(b.lo, b.hi);
    EXPECT_EQ(b.width, b.hi - b.lo);
    EXPECT_EQ(b.resolved, b.width <= 40.0 * (1 + 1e-9));
    ASSERT_TRUE(b.lo_job_id && b.hi_job_id);
    size_t at = 0;
    while (at + 1 < x.steps.size() && x.steps[at].variables[0] != b.lo) ++at;
    ASSERT_LT(at + 1, x.steps.size());
    EXPECT_EQ(x.steps[at + 1].variables[0], b.hi);  // neighbours on the curve
    EXPECT_EQ(r.Job(*b.lo_job_id).spec.Real("heat_load_max_mj_m2"), b.lo);
    EXPECT_EQ(r.Job(*b.hi_job_id).spec.Real("heat_load_max_mj_m2"), b.hi);
    if (b.kind == "active_set") {
      EXPECT_EQ(b.bounds_added.size() + b.bounds_removed.size(), 1u);
    }
  }
  EXPECT_GE(limit_changes, 1);  // the heat-load limit starts or stops holding somewhere
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM adaptive_breakpoint"), static_cast<int64_t>(x.breakpoints.size()));
}

// Run with 1 worker; run with 2, killed mid-sweep, and resumed with 4: the
// same points, values and breakpoints, to the bit.
TEST(AdaptiveSweep, AKilledSweepResumesToTheSamePointsWithAnyWorkersSolvingNothingTwice) {
  TempDir dir;
  const StudyDefinition study = QmaxCurve();
  const std::string clean = dir.File("clean.db");
  SweepRunner::Options one = RealWorkers();
  one.workers = 1;
  ASSERT_EQ(RunSweep(one, study, clean).outcome, SweepRunner::Outcome::kFinished);

  const std::string db = dir.File("killed.db");
  SweepRunner::Options two = RealWorkers();
  two.workers = 2;
  // Killed once the start points are stored and inserted ones are solving.
  const testing::KilledRun k = testing::RunAndKillWhen(
      db, "SELECT count(*) = 1 FROM design_search WHERE evaluations >= 3 AND state = 'running'", 120, 300000,
      [&] { RunSweep(two, study, db); });
  ASSERT_TRUE(k.reached) << "the sweep never got going";
  ASSERT_TRUE(k.killed);

  SweepRunner::Options four = RealWorkers();
  four.workers = 4;  // more than the machine's cores: the points must not care
  ASSERT_EQ(RunSweep(four, study, db).outcome, SweepRunner::Outcome::kFinished);
  const ResultsReader a(clean), b(db);
  EXPECT_EQ(CurveRows(a), CurveRows(b));
  EXPECT_NE(CurveRows(b).find("finished|"), std::string::npos);
  EXPECT_EQ(Count(a.db(), "SELECT count(*) FROM job"), Count(b.db(), "SELECT count(*) FROM job"));
  // No start was made twice to its end (one interrupted by the kill is made again).
  EXPECT_EQ(testing::StartsMadeTwice(b.db()), 0);
}

// Killed while polishing, after the sweep has ended: the resumed run
// replays the points as the sweep first read them, not as polishing has
// lowered them since, and inserts nothing more.
TEST(AdaptiveSweep, AKilledPolishingResumesToTheSamePoints) {
  TempDir dir;
  const StudyDefinition study = QmaxCurve();
  const std::string clean = dir.File("clean.db");
  ASSERT_EQ(RunSweep(RealWorkers(), study, clean).outcome, SweepRunner::Outcome::kFinished);
  const std::string db = dir.File("killed.db");
  // Killed once polishing has lowered two cases' J.
  const testing::KilledRun k = testing::RunAndKillWhen(
      db, "SELECT count(*) > 1 FROM attempt WHERE round >= 2 AND kept = 1", 180, 100000,
      [&] { RunSweep(RealWorkers(), study, db); });
  ASSERT_TRUE(k.reached) << "polishing never began";
  ASSERT_TRUE(k.killed);
  ASSERT_EQ(RunSweep(RealWorkers(), study, db).outcome, SweepRunner::Outcome::kFinished);
  const ResultsReader a(clean), b(db);
  EXPECT_EQ(CurveRows(a), CurveRows(b));
  EXPECT_EQ(Count(a.db(), "SELECT count(*) FROM job"), Count(b.db(), "SELECT count(*) FROM job"));
  EXPECT_EQ(testing::StartsMadeTwice(b.db()), 0);
}

}  // namespace
}  // namespace cavopt
