// A design search over the CAV's cases (issue 36): the run adds the points
// NLopt asks for as cases of the study, solves and stores them, and writes
// the search's path; a run killed mid-search resumes to the same answer,
// solving nothing twice.
#include "sweep/design_case_source.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "results_schema/results_reader.hpp"
#include "sweep/sweep_runner.hpp"
#include "tests/results_schema/store_test_support.hpp"
#include "tests/sweep/run_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::RealWorkers;
using testing::TempDir;

constexpr double kJMax = 0.01;

// The smallest Q_max with J <= 0.01 at N = 30 (k3 = 0.1), from 2000 MJ/m^2,
// beside one case of the study's own.
StudyDefinition SmallestQmax(const std::string& algorithm, const std::string& extra_starts = "") {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(ParseStudyText(R"(
[study]
name = "design"
polish_passes = 1
[base]
nodes = 30
k3 = 0.1
[[sweep]]
kind = "list"
cases = [ { heat_load_max_mj_m2 = 2300 } ]
[[search]]
name = "smallest_qmax"
algorithm = ")" + algorithm + R"("
minimize = "heat_load_max_mj_m2"
variables = { heat_load_max_mj_m2 = { min = 1100, max = 2300, start = 2000, tolerance = 2 } }
constraints = ["J <= 0.01"]
max_evaluations = 30
)" + extra_starts, "design.toml", &s, &errors)) << (errors.empty() ? "" : errors[0].ToString());
  return s;
}

// The search's answer and path, to the bit.
std::string SearchRows(const ResultsReader& r) {
  std::string out;
  Statement q = r.db().Prepare(
      "SELECT state, coalesce(result, ''), evaluations, solves, printf('%.17g', best_objective),"
      " (SELECT group_concat(variables || ':' || printf('%.17g', coalesce(objective, -1)), ' ')"
      "  FROM design_search_step p WHERE p.name = d.name ORDER BY step) FROM design_search d");
  while (q.Step())
    for (int i = 0; i < 6; ++i) out += q.Text(i) + "|";
  return out;
}

// Runs a study of one search to its end; that search as stored (an empty
// record, the failure reported, if the run or the store says otherwise).
SearchRecord RunTheSearch(const StudyDefinition& study, const std::string& db) {
  const SweepRunner::Summary s = RunSweep(RealWorkers(), study, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
  const std::vector<SearchRecord> searches = ReadSearchRecords(ResultsReader(db).db());
  EXPECT_EQ(searches.size(), 1u);
  if (searches.size() != 1) return {};
  EXPECT_EQ(searches[0].state, "finished") << searches[0].reason;
  return searches[0];
}

TEST(DesignCaseSource, TheSmallestQmaxWithJUnderABoundIsFoundAndEveryEvaluationIsACase) {
  TempDir dir;
  const std::string db = dir.File("d.db");
  const SearchRecord x = RunTheSearch(SmallestQmax("LD_SLSQP"), db);
  const ResultsReader r(db);
  ASSERT_TRUE(x.best_job_id.has_value());
  // The answer is a converged case within its constraint, its heat load
  // within its limit, and at its variable's value.
  const std::optional<SolutionRecord> best = r.Solution(*x.best_job_id);
  ASSERT_TRUE(best && best->converged);
  const double q_best = r.Job(*x.best_job_id).spec.Real("heat_load_max_mj_m2");
  EXPECT_EQ(q_best, x.best_variables.at(0));
  EXPECT_EQ(q_best, *x.best_objective);
  EXPECT_LE(best->metrics.cost_J, kJMax * (1 + 1e-4));
  EXPECT_LE(best->metrics.heat_load_mj_m2, q_best * (1 + 1e-6));
  EXPECT_LT(q_best, 2000.0);  // it moved down from the start
  // Every step is a case of the study, and no feasible one is below the answer.
  EXPECT_GE(x.evaluations, 2);
  for (const SearchStepRecord& p : x.steps) {
    ASSERT_TRUE(p.job_id.has_value());
    EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM study_job WHERE job_id = " + std::to_string(*p.job_id)), 1);
    if (p.feasible) {
      EXPECT_GE(p.variables[0], q_best);
    }
    // A step's J is the stored case's.
    EXPECT_EQ(p.constraint_values.at(0), r.Solution(*p.job_id)->metrics.cost_J);
    // The search's cases are not polished (the study's own is).
    if (p.variables[0] != 2300.0) {
      EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE optimum_check = 'not_polished' AND job_id = " +
                                  std::to_string(*p.job_id)), 1) << p.variables[0];
    }
  }
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM design_search_path WHERE cost_J IS NULL AND result = 'solved'"), 0);
}

TEST(DesignCaseSource, AKilledSearchResumesToTheSameAnswerSolvingNothingTwice) {
  TempDir dir;
  const StudyDefinition study = SmallestQmax("LD_SLSQP");
  const std::string clean = dir.File("clean.db");
  ASSERT_EQ(RunSweep(RealWorkers(), study, clean).outcome, SweepRunner::Outcome::kFinished);

  const std::string db = dir.File("killed.db");
  // Killed once the search has three evaluations stored and is solving more.
  const testing::KilledRun k = testing::RunAndKillWhen(
      db, "SELECT count(*) = 1 FROM design_search WHERE evaluations >= 3 AND state = 'running'", 120, 200000,
      [&] { RunSweep(RealWorkers(), study, db); });
  ASSERT_TRUE(k.reached) << "the search never got going";
  ASSERT_TRUE(k.killed);

  ASSERT_EQ(RunSweep(RealWorkers(), study, db).outcome, SweepRunner::Outcome::kFinished);
  const ResultsReader a(clean), b(db);
  EXPECT_EQ(SearchRows(a), SearchRows(b));
  EXPECT_NE(SearchRows(b).find("finished|"), std::string::npos);
  EXPECT_EQ(Count(a.db(), "SELECT count(*) FROM job"), Count(b.db(), "SELECT count(*) FROM job"));
  // No start was made twice to its end (one interrupted by the kill is made again).
  EXPECT_EQ(testing::StartsMadeTwice(b.db()), 0);
}

// The lowest J of a job's round-1 starts (what it reported when the
// search went on), none if none converged.
std::optional<double> RoundOneJ(const ResultsReader& r, int64_t job) {
  std::optional<double> j;
  for (const AttemptRecord& a : r.Attempts(job))
    if (a.round == 1 && a.kept && a.cost_J && (!j || *a.cost_J < *j)) j = a.cost_J;
  return j;
}

// An optimize search's evaluation starts warm from its seed's answer, the
// best of the seed's round-1 starts, not from its seed's planned start; and
// its seed is the case of lowest J among those solved before it at a
// heat-load limit as tight or tighter (whose solutions are feasible for it).
TEST(DesignCaseSource, AnEvaluationStartsWarmFromTheBestOfItsSeedsStarts) {
  TempDir dir;
  const std::string db = dir.File("b.db");
  const SearchRecord search =
      RunTheSearch(SmallestQmax("LD_CCSAQ", "extra_starts = [\"guess\", \"bank_low\"]\n"), db);
  const ResultsReader r(db);
  int evaluations = 0, other_than_planned = 0, dominated = 0;
  for (const SearchStepRecord& p : search.steps) {
    const std::vector<AttemptRecord> own = r.Attempts(*p.job_id);
    const auto planned = std::find_if(own.begin(), own.end(), [](const AttemptRecord& a) {
      return a.round == 1 && a.start == "planned";
    });
    ASSERT_NE(planned, own.end());
    if (!planned->seed_job_id) continue;  // started cold
    // The seed's best round-1 start: lowest J among those it kept.
    std::optional<AttemptRecord> best, seed_planned;
    for (const AttemptRecord& a : r.Attempts(*planned->seed_job_id)) {
      if (a.round != 1) continue;
      if (a.start == "planned") seed_planned = a;
      if (a.kept && a.cost_J && (!best || *a.cost_J < *best->cost_J)) best = a;
    }
    ASSERT_TRUE(best.has_value()) << "job " << *p.job_id;
    EXPECT_EQ(planned->seed_attempt, best->attempt) << "job " << *p.job_id;
    ++evaluations;
    // The seed: lowest J at a limit no higher, among the jobs before it.
    std::optional<int64_t> tightest;
    std::optional<double> lowest;
    for (int64_t id = 1; id < *p.job_id; ++id) {
      const std::optional<double> j = RoundOneJ(r, id);
      if (!j || r.Job(id).spec.Real("heat_load_max_mj_m2") > p.variables[0]) continue;
      if (!lowest || *j < *lowest) {
        lowest = j;
        tightest = id;
      }
    }
    if (tightest) {
      EXPECT_EQ(planned->seed_job_id, tightest) << "job " << *p.job_id;
      ++dominated;
    }
    other_than_planned += seed_planned && seed_planned->attempt != best->attempt;
  }
  EXPECT_GE(evaluations, 3);
  EXPECT_GE(dominated, 2);
  // The rule mattered here: some seed's best was one of its cold starts.
  EXPECT_GE(other_than_planned, 1);
}

// A search over guided flights (mode = "guidance"): the guidance cycle that
// misses least, by COBYLA. Every evaluation is a flight of the study that
// reached the ground, whose miss is the step's objective; the flights
// share their mission's plan.
TEST(DesignCaseSource, ASearchOverGuidedFlightsReadsEachFlightsMiss) {
  TempDir dir;
  const std::string db = dir.File("g.db");
  StudyDefinition study;
  std::vector<StudyError> errors;
  ASSERT_TRUE(ParseStudyText(R"(
[study]
name = "flown"
[base]
mode = "guidance"
nodes = 25
tolerance = 1e-6
mass_offset = 0.01
[[search]]
name = "least_miss"
algorithm = "LN_COBYLA"
minimize = "guided_miss_m"
variables = { guidance_cycle_s = { min = 50, max = 250, start = 200, tolerance = 5 } }
max_evaluations = 6
)", "flown.toml", &study, &errors)) << (errors.empty() ? "" : errors[0].ToString());
  const SearchRecord x = RunTheSearch(study, db);
  const ResultsReader r(db);
  ASSERT_TRUE(x.best_job_id.has_value());
  ASSERT_GE(x.steps.size(), 3u);
  int adopted = 0;
  for (const SearchStepRecord& p : x.steps) {
    ASSERT_TRUE(p.job_id.has_value());
    const JobRecord j = r.Job(*p.job_id);
    EXPECT_EQ(j.spec.Text("mode"), "guidance");
    EXPECT_EQ(j.spec.Real("guidance_cycle_s"), p.variables.at(0));
    const std::optional<FlightRecord> f = r.Flight(*p.job_id);
    ASSERT_TRUE(f && f->impacted) << "job " << *p.job_id;
    EXPECT_EQ(p.result, "solved");
    ASSERT_TRUE(p.objective.has_value());
    EXPECT_EQ(*p.objective, f->e_pos_m);  // the flight's miss, to the bit
    EXPECT_LE(*x.best_objective, *p.objective);
    adopted += r.Solution(*p.job_id)->seed.rfind("plan of job ", 0) == 0;
  }
  EXPECT_GE(adopted, static_cast<int>(x.steps.size()) - 1);  // one flight solved the plan
  EXPECT_EQ(*x.best_objective, r.Flight(*x.best_job_id)->e_pos_m);
}

TEST(DesignCaseSource, EverySearchOutputIsReadFromASolvedCase) {
  TempDir dir;
  const std::string db = dir.File("o.db");
  StudyDefinition s;
  std::vector<StudyError> errors;
  ASSERT_TRUE(ParseStudyText("[study]\nname = \"one\"\n[base]\nnodes = 20\nverify = true\n", "one.toml", &s,
                             &errors));
  ASSERT_EQ(RunSweep(RealWorkers(), s, db).outcome, SweepRunner::Outcome::kFinished);
  const ResultsReader r(db);
  StoredEvaluations stored(r);
  const design::Evaluation& e = stored.Of(1, {"q_min_kpa"});
  ASSERT_EQ(e.result, design::Evaluation::Result::kSolved);
  for (const std::string& name : SearchOutputs()) {
    ASSERT_TRUE(e.outputs.count(name)) << name;
    EXPECT_TRUE(std::isfinite(e.outputs.at(name))) << name;
  }
  EXPECT_EQ(e.outputs.size(), SearchOutputs().size());
  ASSERT_TRUE(e.gradients.count("J"));  // dJ/dq_min from the certificate
  EXPECT_EQ(e.gradients.at("J").size(), 1u);
}

}  // namespace
}  // namespace cavopt

namespace cavopt {
namespace {

// A footprint counts a target reached only if RK4 flies there: a converged
// case missed by more than the bound is failed (not infeasible), with the
// miss as its reason; within it, unverified, or not solved, it is as stored.
// Issue 37: a footprint's probes refine from their seed's mesh, and a far
// end that failed is probed again, when the footprint asks (never for
// other searches).
TEST(DesignCaseSource, FootprintProbesStartOnTheirSeedsMeshAndRetryAFailedEnd) {
  StudyDefinition study;
  std::vector<StudyError> errors;
  ASSERT_TRUE(ParseStudyText(R"(
[study]
name = "fp"
[base]
mesh = "adaptive"
segments = 10
nodes = 81
[[search]]
name = "ray"
kind = "footprint"
azimuths_deg = [0]
range_km = { min = 300, max = 12000, tolerance = 50 }
start_on_seed_mesh = true
retry_failed_end = true
march_step_km = 1600
[[search]]
name = "plain"
kind = "footprint"
azimuths_deg = [0]
range_km = { min = 300, max = 12000, tolerance = 50 }
fixed = { entry_speed_mps = 6500 }
[[search]]
name = "smallest_qmax"
minimize = "heat_load_max_mj_m2"
variables = { heat_load_max_mj_m2 = { min = 1100, max = 2300, start = 2000, tolerance = 2 } }
constraints = ["J <= 0.01"]
)", "fp.toml", &study, &errors)) << (errors.empty() ? "" : errors[0].ToString());
  ASSERT_EQ(study.searches.size(), 5u);  // each footprint's two halves, then the search
  for (const StudySearch& s : study.searches) {
    const bool asked = s.footprint == "ray";
    EXPECT_EQ(s.frontier.retry_failed_end, asked) << s.name;
    EXPECT_EQ(s.frontier.march, asked) << s.name;
    EXPECT_EQ(s.frontier.march_max_step, asked ? 1600.0 : 0.0) << s.name;
  }
  const DesignCaseSource source(study);
  CaseSpec probe = study.searches[0].base, plain = study.searches[2].base, qmax = study.searches[4].base;
  std::string why;
  ASSERT_TRUE(probe.Set("target_downrange_km", 5000.0, &why)) << why;
  ASSERT_TRUE(probe.Set("target_crossrange_km", 0.0, &why)) << why;
  ASSERT_TRUE(qmax.Set("heat_load_max_mj_m2", 1500.0, &why)) << why;
  ASSERT_TRUE(plain.Set("target_downrange_km", 5000.0, &why)) << why;
  ASSERT_TRUE(plain.Set("target_crossrange_km", 0.0, &why)) << why;
  EXPECT_TRUE(source.StartsOnSeedMesh(probe));
  EXPECT_FALSE(source.StartsOnSeedMesh(plain));
  EXPECT_FALSE(source.StartsOnSeedMesh(qmax));
  EXPECT_FALSE(source.StartsOnSeedMesh(study.searches[0].base));
}

TEST(DesignCaseSource, AFootprintCountsATargetReachedOnlyIfRk4FliesThere) {
  design::Evaluation e;
  e.result = design::Evaluation::Result::kSolved;
  e.outputs["e_pos_m"] = 84817.3;
  const design::Evaluation missed = AsReached(e, kFootprintMaxMissM);
  EXPECT_EQ(missed.result, design::Evaluation::Result::kFailed);
  EXPECT_NE(missed.reason.find("RK4 missed the target by 84.8 km (> 1.0 km)"), std::string::npos)
      << missed.reason;
  e.outputs["e_pos_m"] = 0.3;
  EXPECT_EQ(AsReached(e, kFootprintMaxMissM).result, design::Evaluation::Result::kSolved);
  e.outputs["e_pos_m"] = NAN;  // not verified: the study did not ask
  EXPECT_EQ(AsReached(e, kFootprintMaxMissM).result, design::Evaluation::Result::kSolved);
  e.outputs.erase("e_pos_m");
  EXPECT_EQ(AsReached(e, kFootprintMaxMissM).result, design::Evaluation::Result::kSolved);
  design::Evaluation infeasible;
  infeasible.result = design::Evaluation::Result::kInfeasible;
  infeasible.outputs["e_pos_m"] = 5e5;
  EXPECT_EQ(AsReached(infeasible, kFootprintMaxMissM).result, design::Evaluation::Result::kInfeasible);
}

}  // namespace
}  // namespace cavopt

namespace cavopt {
namespace {

AttemptRecord Ended(const std::string& start, const std::string& reason) {
  AttemptRecord a;
  a.start = start;
  a.round = 1;
  a.outcome = AttemptOutcome::kNotConverged;
  a.reason = reason;
  return a;
}

// Infeasible is told from failed by every start (issue 36): Ipopt's
// infeasibility detection or the heat check's verdict at each, none having
// come within reach; a target's closest approach settles it alone.
TEST(DesignCaseSource, AnUnsolvedCaseIsInfeasibleOnlyIfEveryStartShowsIt) {
  using R = design::Evaluation::Result;
  const std::string detected = "not converged: infeasible (Infeasible_Problem_Detected)";
  const std::string heat =
      "not converged: infeasible (closest approach 2.963 MJ/m^2 of heat load above Q_max (Q in the"
      " cost, its limit dropped: converged; the solve at the limit ended max_iterations))";
  const std::string target =
      "not converged: infeasible (closest approach 14.645 km from the target (r(tf) free on |rf|:"
      " converged; the solve at the target ended restoration_failed))";
  const std::string iterations = "not converged: max_iterations (Maximum_Iterations_Exceeded)";
  const std::string within =
      "not converged: infeasible (Infeasible_Problem_Detected (from the closest approach, 0.5 MJ/m^2"
      " of heat load below Q_max, after the solve at the limit ended max_iterations))";
  EXPECT_EQ(UnsolvedResult({Ended("planned", heat), Ended("guess", detected)}), R::kInfeasible);
  EXPECT_EQ(UnsolvedResult({Ended("planned", heat), Ended("guess", heat)}), R::kInfeasible);
  // One start's heat verdict is not enough: it is local to that start.
  EXPECT_EQ(UnsolvedResult({Ended("planned", heat), Ended("guess", iterations)}), R::kFailed);
  // A start that came within reach of its limit is no evidence either.
  EXPECT_EQ(UnsolvedResult({Ended("planned", heat), Ended("guess", within)}), R::kFailed);
  // A target out of reach settles the case, whatever else ended how.
  EXPECT_EQ(UnsolvedResult({Ended("planned", target), Ended("guess", iterations)}), R::kInfeasible);
  // A later round's start, or one still running, does not count.
  AttemptRecord polish = Ended("polish", iterations);
  polish.round = 2;
  AttemptRecord running = Ended("guess", iterations);
  running.outcome = AttemptOutcome::kRunning;
  EXPECT_EQ(UnsolvedResult({Ended("planned", heat), polish, running}), R::kInfeasible);
  EXPECT_EQ(UnsolvedResult({}), R::kFailed);
}

}  // namespace
}  // namespace cavopt
