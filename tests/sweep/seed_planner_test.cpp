#include "sweep/seed_planner.hpp"

#include "sweep/study_plan.hpp"

#include <gtest/gtest.h>

#include <map>

namespace cavopt {
namespace {

CaseSpec With(std::initializer_list<std::pair<const char*, ParamValue>> kv) {
  CaseSpec s;
  std::string why;
  for (const auto& [k, v] : kv) EXPECT_TRUE(s.Set(k, v, &why)) << why;
  return s;
}

std::vector<PlanInput> Inputs(const std::vector<CaseSpec>& specs) {
  std::vector<PlanInput> v;
  for (size_t i = 0; i < specs.size(); ++i) v.push_back({int64_t(i + 1), specs[i]});
  return v;
}

// Structural checks every plan must pass.
void CheckPlan(const std::vector<PlannedJob>& plan, size_t n) {
  ASSERT_EQ(plan.size(), n);
  std::map<int64_t, const PlannedJob*> by_id;
  for (const auto& p : plan) {
    EXPECT_TRUE(by_id.emplace(p.job_id, &p).second) << "job planned twice";
    EXPECT_LE(p.est_start, p.est_finish);
  }
  for (const auto& p : plan)
    if (p.seed && by_id.count(*p.seed)) {
      EXPECT_LE(by_id[*p.seed]->est_finish, p.est_start + 1e-12) << "seed not solved first";
    }
}

TEST(CaseDistance, NormalizesAndUsesLogForWideRanges) {
  const CaseSpec a = With({{"k1", 0.1}}), b = With({{"k1", 1.0}}), c = With({{"k1", 10.0}}),
                 d = With({{"k1", 100.0}});
  const CaseDistance dist({a, b, c, d});
  EXPECT_NEAR(dist(a, d), 1.0, 1e-12);
  EXPECT_NEAR(dist(a, b), 1.0 / 3, 1e-12);  // log scale: equal steps per decade
  EXPECT_NEAR(dist(b, c), dist(c, d), 1e-12);
  EXPECT_EQ(dist(a, a), 0.0);
}

TEST(CaseDistance, NoLimitIsBeyondTheLoosestAndBranchesAreApart) {
  const CaseSpec none, loose = With({{"heat_load_max_mj_m2", 2300.0}}),
                       tight = With({{"heat_load_max_mj_m2", 1100.0}});
  const CaseDistance dist({none, loose, tight});
  EXPECT_LT(dist(none, loose), dist(none, tight));
  const CaseSpec mirror = With({{"branch", std::string("positive")}});
  const CaseDistance d2({none, mirror});
  EXPECT_GT(d2(none, mirror), 1e3);
  // Node count counts a quarter; solver options not at all.
  const CaseSpec n50 = With({{"nodes", int64_t{50}}}), tol = With({{"tolerance", 1e-6}});
  const CaseDistance d3({none, n50, tol});
  EXPECT_NEAR(d3(none, n50), 0.25, 1e-12);
  EXPECT_EQ(d3.Physical(none, n50), 0.0);
  EXPECT_EQ(d3(none, tol), 0.0);
}

TEST(PlanSeeds, QminChainStartsColdOnceAndKeepsTwoWorkersBusy) {
  std::vector<CaseSpec> specs;
  for (double q : {11.97, 23.94, 35.91, 47.88}) specs.push_back(With({{"q_min_kpa", q}}));
  SeedPlanner::Options o;
  const auto plan = PlanSeeds(o, CaseSpec(), Inputs(specs), {});
  CheckPlan(plan, 4);
  int cold = 0;
  std::set<int> workers;
  for (const auto& p : plan) {
    cold += !p.seed;
    workers.insert(p.worker);
  }
  EXPECT_EQ(cold, 1);
  EXPECT_EQ(plan[0].job_id, 1);  // the nominal case first, cold
  EXPECT_FALSE(plan[0].seed);
  EXPECT_EQ(workers.size(), 2u);
  // The second worker does not wait for a chain: two jobs start when the root ends.
  EXPECT_EQ(plan[1].est_start, plan[0].est_finish);
  EXPECT_EQ(plan[2].est_start, plan[0].est_finish);
}

TEST(PlanSeeds, SolvedJobsSeedAtOnceAndColdModeSeedsNothing) {
  const std::vector<CaseSpec> specs = {With({{"k1", 2.0}}), With({{"k1", 3.0}})};
  const std::vector<PlanInput> solved = {{100, CaseSpec()}};
  SeedPlanner::Options o;
  auto plan = PlanSeeds(o, CaseSpec(), Inputs(specs), solved);
  CheckPlan(plan, 2);
  for (const auto& p : plan) {
    EXPECT_TRUE(p.seed.has_value());
    EXPECT_EQ(p.est_start, 0.0);  // both start at once from the stored solution
  }
  o.mode = SeedingMode::kCold;
  plan = PlanSeeds(o, CaseSpec(), Inputs(specs), solved);
  CheckPlan(plan, 2);
  for (const auto& p : plan) EXPECT_FALSE(p.seed.has_value());
}

TEST(PlanSeeds, OffBaseStudyStartsFromTheCaseNearestTheBase) {
  std::vector<CaseSpec> specs;
  for (double q : {40.0, 30.0, 20.0}) specs.push_back(With({{"q_min_kpa", q}}));
  const auto plan = PlanSeeds(SeedPlanner::Options(), CaseSpec(), Inputs(specs), {});
  CheckPlan(plan, 3);
  EXPECT_EQ(plan[0].job_id, 3);  // q_min 20 is nearest the nominal 11.97
  EXPECT_FALSE(plan[0].seed);
  EXPECT_TRUE(plan[1].seed && plan[2].seed);
}

TEST(NearestFirst, OrdersByDistance) {
  const std::vector<CaseSpec> specs = {With({{"k1", 1.0}}), With({{"k1", 5.0}}),
                                       With({{"k1", 2.0}})};
  const CaseDistance d(specs);
  const auto order = NearestFirst(d, With({{"k1", 4.0}}), Inputs(specs));
  EXPECT_EQ(order, (std::vector<int64_t>{2, 3, 1}));
}

TEST(PolishNeighbours, BothSidesOfASweepAndTheNearestOfTheRest) {
  std::vector<CaseSpec> specs;
  for (double q : {11.97, 23.94, 35.91, 47.88}) specs.push_back(With({{"q_min_kpa", q}}));
  specs.push_back(With({{"k3", 10.0}}));  // another axis, from the nominal
  const auto n = PolishNeighbours(Inputs(specs), 1.5, 4);
  ASSERT_EQ(n.size(), 5u);
  EXPECT_EQ(n[1], (std::vector<int64_t>{1, 3}));  // 23.94: both sides (a tie: in case order)
  EXPECT_EQ(n[2], (std::vector<int64_t>{2, 4}));
  EXPECT_EQ(n[3], (std::vector<int64_t>{3}));     // the end of the sweep: one side
  // k3 = 10, off the q_min axis: the nominal it was swept from first, then
  // the q_min cases within 1.5 times that distance.
  EXPECT_EQ(n[4], (std::vector<int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(PolishNeighbours(Inputs(specs), 1.5, 1)[1], (std::vector<int64_t>{1}));  // the cap
  // A mirror-branch case has no neighbour on the other branch.
  specs.push_back(With({{"branch", std::string("positive")}}));
  EXPECT_TRUE(PolishNeighbours(Inputs(specs), 1.5, 4)[5].empty());
}

// A search's evaluations (issue 36) are seeds of the study's polishing, not
// polished themselves: a grid case's nearest neighbour may be one, and the
// evaluations get no neighbours.
TEST(PolishNeighbours, CasesNotPolishedAreSeedsOnly) {
  std::vector<CaseSpec> specs;
  for (double q : {1300.0, 1340.0, 1380.0, 1335.9, 1336.3})
    specs.push_back(With({{"heat_load_max_mj_m2", q}}));
  const std::vector<bool> polished = {true, true, true, false, false};
  const auto n = PolishNeighbours(Inputs(specs), 1.5, 4, polished);
  ASSERT_EQ(n.size(), 5u);
  EXPECT_EQ(n[1], (std::vector<int64_t>{5, 4, 3}));  // 1340: 1336.3 and 1335.9 first, then 1380
  EXPECT_EQ(n[0], (std::vector<int64_t>{4, 5, 2}));  // 1300: 1335.9, and within 1.5 times it
  EXPECT_TRUE(n[3].empty());
  EXPECT_TRUE(n[4].empty());
  // Without the flags every case is polished, from the same candidates.
  EXPECT_FALSE(PolishNeighbours(Inputs(specs), 1.5, 4)[3].empty());
}

// An unevenly spaced sweep (the thesis's Q_max): every case polishes from
// the cases next to it on both sides, however far the farther one is. By
// distance alone (reach 1.5) 1600 and 1400 were never each other's
// neighbours, and a run whose 1600 case landed on a worse optimum kept it
// although 1400's solution is feasible there.
TEST(PolishNeighbours, TheAdjacentCasesOfAnUnevenSweep) {
  std::vector<CaseSpec> specs;
  for (double q : {2300.0, 2000.0, 1900.0, 1700.0, 1600.0, 1400.0, 1300.0})
    specs.push_back(With({{"heat_load_max_mj_m2", q}}));
  const auto n = PolishNeighbours(Inputs(specs), 1.5, 4);
  EXPECT_EQ(n[0], (std::vector<int64_t>{2, 3}));  // 2300: 2000, and 1900 within reach
  EXPECT_EQ(n[1], (std::vector<int64_t>{3, 1}));  // 2000: 1900 near, 2300 adjacent
  EXPECT_EQ(n[4], (std::vector<int64_t>{4, 6}));  // 1600: 1700 and 1400
  EXPECT_EQ(n[5], (std::vector<int64_t>{7, 5}));  // 1400: 1300 and 1600
  // No more: 1700 is not 1400's neighbour, nor 2000 1700's.
  for (const auto& list : n) EXPECT_LE(list.size(), 2u);
}

// The plan depends on the study's cases only: not on their order in the
// file, on what is stored, or on the run's worker count.
TEST(PlanStudy, TheSameSeedsInAnyCaseOrderAndWhateverIsStored) {
  auto study = [](const std::string& qmin) {
    StudyDefinition s;
    std::vector<StudyError> e;
    EXPECT_TRUE(ParseStudyText("[study]\nname = \"p\"\n[[sweep]]\nkind = \"grid\"\nq_min_kpa = " + qmin +
                                   "\nk3 = [0.1, 1.0]\n", "p.toml", &s, &e));
    return s;
  };
  const JobKinds kinds;
  // Seeds by case hash, so that plans of differently numbered cases compare.
  auto seeds = [&](const StudyDefinition& s, bool some_done) {
    const auto cases = s.DistinctCases();
    const StudyPlan p = PlanStudy(
        s, kinds, [](size_t i, const StudyCase&) { return int64_t(i + 1); },
        [&](int64_t id, const StudyCase&) -> std::optional<JobStatus> {
          if (some_done && id % 2 == 0) return JobStatus::kDone;
          return std::nullopt;
        },
        StudyPlanOptions{});
    EXPECT_EQ(p.cases_in_order.size(), cases.size());
    EXPECT_EQ(p.todo.size(), some_done ? cases.size() / 2 : cases.size());
    std::map<std::string, std::string> out;
    for (const PlannedJob& j : p.jobs)
      out[cases[size_t(j.job_id - 1)].spec.Hash()] =
          j.seed ? cases[size_t(*j.seed - 1)].spec.Hash() : "cold";
    return out;
  };
  const auto a = seeds(study("[11.97, 23.94, 35.91]"), false);
  EXPECT_EQ(a.size(), 6u);
  EXPECT_EQ(seeds(study("[35.91, 11.97, 23.94]"), false), a);
  EXPECT_EQ(seeds(study("[11.97, 23.94, 35.91]"), true), a);
  int cold = 0;
  for (const auto& [c, s] : a) cold += s == "cold";
  EXPECT_EQ(cold, 1);  // the base case alone
}

}  // namespace
}  // namespace cavopt
