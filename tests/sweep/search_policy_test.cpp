// Issue 13 end to end, on real solves at N = 30 (where the CAV problem has
// local optima enough to matter): multi-start finds what a single start
// misses, polishing ends at a fixed point that an independent re-solve
// confirms, and the chosen optima do not depend on the worker count, the
// case order in the file or a 1e-10 perturbation of the seeds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>

#include "core/case_solver.hpp"
#include "results_schema/results_reader.hpp"
#include "sweep/seed_planner.hpp"
#include "sweep/sweep_runner.hpp"

namespace cavopt {
namespace {

std::string TempDb(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cavopt-search-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return (dir / "r.db").string();
}

StudyDefinition Load(const std::string& text) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(ParseStudyText(text, "test.toml", &s, &errors))
      << (errors.empty() ? "" : errors[0].ToString());
  return s;
}

// Six cases, checked by RK4 as the thesis's studies are; `policy` goes into
// [study], `qmin` and `k3` are the sweep's lists in the order given.
std::string Study(const std::string& policy, const std::string& qmin = "[11.97, 17.0, 23.94]",
                  const std::string& k3 = "[0.1, 0.5]") {
  return "[study]\nname = \"search\"\n" + policy + "\n[base]\nnodes = 30\nverify = true\n[[sweep]]\nkind = \"grid\"\n" +
         "q_min_kpa = " + qmin + "\nk3 = " + k3 + "\n";
}

std::string RunInto(const StudyDefinition& study, int workers, const std::string& name) {
  SweepRunner::Options o;
  o.worker_binary = CAVOPT_BINARY;
  o.workers = workers;
  const std::string db = TempDb(name);
  const SweepRunner::Summary s = RunSweep(o, study, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
  EXPECT_EQ(s.failed, 0);
  return db;
}

struct Chosen {
  double J = 0;
  std::string seed_case, start, check;
  int round = 0;
  bool operator==(const Chosen&) const = default;
};
void PrintTo(const Chosen& c, std::ostream* os) {
  *os << "J=" << c.J << " from " << c.seed_case.substr(0, 8) << " (" << c.start << ", round "
      << c.round << ", " << c.check << ")";
}
// Per case hash: the stored optimum and how it was found.
std::map<std::string, Chosen> Outcomes(const std::string& db) {
  const ResultsReader r(db);
  std::map<std::string, Chosen> out;
  Statement q = r.db().Prepare(
      "SELECT j.case_hash, s.cost_J, coalesce(sj.case_hash, 'cold'), a.start, a.round,"
      " j.optimum_check FROM job j JOIN solution s USING (job_id)"
      " LEFT JOIN job sj ON sj.job_id = j.seed_job_id"
      " JOIN attempt a ON a.job_id = j.job_id AND a.kept = 1 AND a.cost_J = s.cost_J"
      " WHERE s.converged");
  while (q.Step()) out[q.Text(0)] = {q.Double(1), q.Text(2), q.Text(3), q.Text(5), int(q.Int(4))};
  return out;
}

// The default policy's run, shared by the tests that read it.
class SearchPolicyRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { db_ = RunInto(Load(Study("")), 2, "default"); }
  static void TearDownTestSuite() { db_.reset(); }
  static inline std::optional<std::string> db_;
};

TEST_F(SearchPolicyRun, SameOptimaWithOneOrFourWorkersAndInAnyCaseOrder) {
  const auto two = Outcomes(*db_);
  ASSERT_EQ(two.size(), 6u);
  // Another case order in the file (and so other job ids), one worker.
  const auto one = Outcomes(RunInto(Load(Study("", "[23.94, 11.97, 17.0]", "[0.5, 0.1]")), 1, "one"));
  const auto four = Outcomes(RunInto(Load(Study("")), 4, "four"));
  for (const auto& [c, x] : two) {
    ASSERT_TRUE(one.count(c) && four.count(c)) << c;
    EXPECT_EQ(one.at(c), x) << c.substr(0, 8) << " J " << x.J << " against " << one.at(c).J;
    EXPECT_EQ(four.at(c), x) << c.substr(0, 8) << " J " << x.J << " against " << four.at(c).J;
  }
}

// A 1e-10 perturbation of every seed picks the same optima (J within 1e-6)
// when the search is thorough: all six guess starts and polishing to the
// fixed point. (With polishing alone, the policy before issue 34, it does
// not on this study: measured, 2 of its 6 cases land on other optima; issue
// 13's note.) Both runs must end at the fixed point.
const std::string kThorough =
    "extra_starts = [\"guess\", \"bank_low\", \"bank_high\", \"reversal_early\", \"reversal_late\","
    " \"low_late\"]\npolish_passes = 10\n";

// Both runs found the same optima (J within 1e-6) and ended at the fixed point.
void ExpectTheSameOptima(const std::map<std::string, Chosen>& base,
                         const std::map<std::string, Chosen>& other) {
  ASSERT_EQ(base.size(), 6u);
  ASSERT_EQ(other.size(), base.size());
  for (const auto& [c, x] : base) {
    ASSERT_TRUE(other.count(c)) << c;
    EXPECT_NEAR(other.at(c).J, x.J, 1e-6 * x.J) << c.substr(0, 8);
    EXPECT_EQ(x.check, "fixed_point") << c.substr(0, 8);
    EXPECT_EQ(other.at(c).check, "fixed_point") << c.substr(0, 8);
  }
}

TEST(SearchPolicy, PerturbedSeedsPickTheSameOptimaWhenTheSearchIsThorough) {
  const auto base = Outcomes(RunInto(Load(Study(kThorough)), 2, "thorough"));
  const auto perturbed =
      Outcomes(RunInto(Load(Study(kThorough + "seed_perturbation = 1e-10\n")), 2, "perturbed"));
  ExpectTheSameOptima(base, perturbed);
}

// Issue 32 item 4: the watchdog ends the polishing starts that run long and
// records why, and every case still ends at the optimum the run without a
// watchdog reaches. Measured on this study without it: first solves of 6 to
// 109 iterations, polishing starts of 5 to 19; a budget of half the first
// solve's (at least 8) cuts the long ones.
// Without the guess start (the policy this was measured on): with it, the
// run without the watchdog reaches lower optima through long polishing
// starts that a factor of 0.5 cuts (measured: all 6 cases, e.g. J 0.0086625
// with the watchdog against 0.0075759 without). The default factor, 3, does
// not fire on the thesis studies (README).
TEST(SearchPolicy, TheWatchdogEndsLongPolishingStartsAndEveryCaseKeepsItsOptimum) {
  const std::string off_db =
      RunInto(Load(Study("guess_start = false\nwatchdog_factor = 0\n")), 2, "watchdog-off");
  StudyDefinition on = Load(Study("guess_start = false\nwatchdog_factor = 0.5\n"));
  on.search.watchdog_floor_iterations = 8;
  const std::string on_db = RunInto(on, 2, "watchdog-on");
  const auto budget = [](const ResultsReader& r, int64_t job) {
    return std::max(8, static_cast<int>(std::ceil(0.5 * *r.Attempt(job, 1)->iterations)));
  };
  const ResultsReader off(off_db), with(on_db);
  int long_starts = 0, ended = 0;
  for (const AttemptRecord& a : off.Attempts())
    if (a.start == "polish" && *a.iterations > budget(off, a.job_id)) ++long_starts;
  for (const AttemptRecord& a : with.Attempts()) {
    if (a.start != "polish") {
      EXPECT_TRUE(a.watchdog_reason.empty()) << a.job_id << "/" << a.attempt;
      continue;
    }
    ASSERT_TRUE(a.iterations) << a.job_id << "/" << a.attempt;
    EXPECT_LE(*a.iterations, budget(with, a.job_id)) << a.job_id << "/" << a.attempt;
    if (a.watchdog_reason.empty()) continue;
    ++ended;
    EXPECT_EQ(*a.iterations, budget(with, a.job_id));
    EXPECT_EQ(a.outcome, AttemptOutcome::kNotConverged);
    EXPECT_FALSE(a.kept);
    EXPECT_NE(a.watchdog_reason.find("watchdog: "), std::string::npos) << a.watchdog_reason;
  }
  EXPECT_GE(long_starts, 1);
  EXPECT_GE(ended, 1);
  const auto base = Outcomes(off_db), cut = Outcomes(on_db);
  ASSERT_EQ(base.size(), 6u);
  ASSERT_EQ(cut.size(), 6u);
  for (const auto& [c, x] : base) EXPECT_NEAR(cut.at(c).J, x.J, 1e-8 * x.J) << c.substr(0, 8);
  std::printf("%d polishing starts ran past the budget without the watchdog; it ended %d\n",
              long_starts, ended);
}

// A pass limit that binds (issue 33: none did in a test): with the thorough
// search, polishing this study improves cases in rounds 2 to 5 (measured:
// 4, 3, 2 and 1 kept starts; fixed point after round 5). With one pass the
// run stops after round 2 and says which cases were not at a fixed point.
TEST(SearchPolicy, APolishingPassLimitThatBindsStopsThereAndSaysSo) {
  const std::string one_pass =
      "extra_starts = [\"guess\", \"bank_low\", \"bank_high\", \"reversal_early\","
      " \"reversal_late\", \"low_late\"]\npolish_passes = 1\n";
  const std::string db = RunInto(Load(Study(one_pass)), 2, "pass-limit");
  const ResultsReader r(db);
  auto count = [&](const std::string& sql) {
    Statement q = r.db().Prepare(sql);
    return q.Step() ? q.Int(0) : -1;
  };
  EXPECT_EQ(count("SELECT max(round) FROM attempt"), 2);
  EXPECT_GT(count("SELECT count(*) FROM attempt WHERE round = 2 AND kept"), 0);  // it still improved
  EXPECT_GT(count("SELECT count(*) FROM job WHERE optimum_check = 'pass_limit'"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM job WHERE optimum_check IS NULL"), 0);
}

// Total Ipopt iterations over every attempt of a run: equal only if the
// runs rounded alike.
long TotalIterations(const std::string& db) {
  const ResultsReader r(db);
  Statement q = r.db().Prepare("SELECT coalesce(sum(iterations), 0) FROM attempt");
  return q.Step() ? q.Int(0) : -1;
}

// Sets an environment variable for the scope (the workers inherit it).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ~ScopedEnv() { unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

// Another machine, as far as one machine can be another: OpenBLAS made to
// load another CPU's kernels (OPENBLAS_CORETYPE=Prescott, SSE3), as it picks
// SkylakeX's on an Intel Xeon and Haswell's here. Left to that choice
// (CAVOPT_BLAS_KERNEL=auto) MUMPS rounds differently: the runs' iteration
// counts differ (the check that this test can fail). By default cavopt pins
// Haswell's kernels (cli/blas_kernel.hpp), so the run is the same to the
// bit, its optima and its iteration counts, whatever OpenBLAS would pick.
TEST(SearchPolicy, TheBlasKernelIsPinnedWhateverTheMachinePicks) {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma"))
    GTEST_SKIP() << "no AVX2/FMA: cavopt does not pin the kernel on this CPU";
  const std::string own = RunInto(Load(Study("")), 2, "kernel-own");
  std::string other, unpinned;
  {
    const ScopedEnv machine("OPENBLAS_CORETYPE", "Prescott");
    other = RunInto(Load(Study("")), 2, "kernel-other");
    const ScopedEnv autopick("CAVOPT_BLAS_KERNEL", "auto");
    unpinned = RunInto(Load(Study("")), 2, "kernel-unpinned");
  }
  EXPECT_NE(TotalIterations(unpinned), TotalIterations(own));
  EXPECT_EQ(TotalIterations(other), TotalIterations(own));
  const auto a = Outcomes(own), b = Outcomes(other);
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a, b);  // J to the bit, the same seeds, starts and verdicts
}

// At the fixed point no neighbour's final solution improves any case: each
// case solved again here, in-process, from each neighbour's stored solution
// lands at or above its stored J.
TEST_F(SearchPolicyRun, PolishingEndsWhereNoNeighbourImprovesAnyCase) {
  const ResultsReader r(*db_);
  std::vector<PlanInput> cases;
  for (const JobRecord& j : r.Jobs({})) cases.push_back({j.job_id, j.spec, false});
  ASSERT_EQ(cases.size(), 6u);
  const auto neighbours = PolishNeighbours(cases, 1.5, 4);
  int checked = 0, fixed = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    Statement q = r.db().Prepare("SELECT optimum_check FROM job WHERE job_id = ?");
    q.Bind(1, cases[i].job_id);
    ASSERT_TRUE(q.Step());
    if (q.Text(0) != "fixed_point") continue;
    ++fixed;
    const double stored = r.Solution(cases[i].job_id)->metrics.cost_J;
    EXPECT_FALSE(neighbours[i].empty());
    for (int64_t n : neighbours[i]) {
      const CaseSeed seed{r.Job(n).spec.Parameters(), *r.SolutionMesh(n), *r.NlpPoint(n)};
      const CaseResult again =
          SolveCase(cases[i].spec.SolverOptions(), cases[i].spec.Parameters(), 30, &seed);
      if (!again.Converged()) continue;
      ++checked;
      EXPECT_GE(again.metrics.cost_J, stored * (1 - 1e-7))
          << "job " << cases[i].job_id << " from job " << n;
    }
  }
  // Three polishing passes reach the fixed point for most of these cases.
  EXPECT_GE(fixed, 3);
  EXPECT_GE(checked, fixed);
}

// A neighbour's solution replaced by one with the same J to 1e-6 (a start
// that reconverged to its optimum, a few ulps lower) is not a new seed: no
// case polishes twice from one optimum of a neighbour. (Before this rule 14
// of this study's 24 polishing starts did, and found nothing.)
TEST_F(SearchPolicyRun, NoCaseStartsTwiceFromOneOptimumOfANeighbour) {
  const ResultsReader r(*db_);
  Statement q = r.db().Prepare(
      "SELECT count(*), sum(EXISTS (SELECT 1 FROM attempt b JOIN attempt sw"
      "   ON sw.job_id = b.seed_job_id AND sw.attempt = b.seed_attempt"
      "   WHERE b.job_id = a.job_id AND b.attempt < a.attempt AND b.seed_job_id = a.seed_job_id"
      "   AND b.seed_attempt <> a.seed_attempt AND abs(sw.cost_J - sv.cost_J) <= 1e-6 * sv.cost_J))"
      " FROM attempt a JOIN attempt sv ON sv.job_id = a.seed_job_id AND sv.attempt = a.seed_attempt"
      " WHERE a.start = 'polish'");
  ASSERT_TRUE(q.Step());
  EXPECT_GE(q.Int(0), 6);  // polishing ran: a start per case at least
  EXPECT_EQ(q.Int(1), 0);
}

TEST_F(SearchPolicyRun, EveryAttemptIsKeptAndTheSolutionIsTheBest) {
  const ResultsReader r(*db_);
  Statement q = r.db().Prepare(
      "SELECT count(*), sum(abs(best_J - solution_J) <= 1e-12 * solution_J), sum(distinct_optima),"
      " sum(converged_attempts) FROM case_optima");
  ASSERT_TRUE(q.Step());
  EXPECT_EQ(q.Int(0), 6);
  EXPECT_EQ(q.Int(1), 6);   // solution = the best converged attempt
  EXPECT_GE(q.Int(2), 6);
  EXPECT_GE(q.Int(3), 12);  // polishing: two starts per case at least
  // Every converged attempt's J, tf and seed are there.
  Statement a = r.db().Prepare(
      "SELECT count(*) FROM attempt WHERE converged = 1 AND (cost_J IS NULL OR tf_s IS NULL"
      " OR round IS NULL OR start IS NULL OR (start IN ('planned', 'polish') AND seed_job_id IS NOT NULL"
      " AND seed_attempt IS NULL))");
  ASSERT_TRUE(a.Step());
  EXPECT_EQ(a.Int(0), 0);
  // A worker checks by RK4 only a result it will store; every stored
  // solution, polished ones included, has its check.
  Statement v = r.db().Prepare("SELECT count(*), count(e_pos_m) FROM solution");
  ASSERT_TRUE(v.Step());
  EXPECT_EQ(v.Int(0), 6);
  EXPECT_EQ(v.Int(1), 6);
}

// q_min = 23.94 kPa at N = 30: warm from the nominal case a single start
// lands on J ~ 8.1e-3; the program's own guess finds ~7.2e-3. (Measured on
// the project's machine; a machine where both starts agree makes this test
// fail, and then the pair no longer shows what it is here to show.)
// polish_optima = 3: polishing starts also from a neighbour's optima other
// than its solution (attempts not kept), each optimum of a neighbour once,
// and only from converged attempts of rounds already ended.
TEST(SearchPolicy, PolishingFromThreeOptimaUsesANeighboursOtherOptimaEachOnce) {
  const std::string db =
      RunInto(Load(Study("polish_optima = 3\npolish_passes = 3\nguess_start = true\n")), 2, "optima");
  const ResultsReader r(db);
  Statement q = r.db().Prepare(
      "SELECT count(*), sum(sv.kept = 0), sum(sv.converged = 1 AND sv.round < a.round),"
      " sum(EXISTS (SELECT 1 FROM attempt b JOIN attempt sw"
      "   ON sw.job_id = b.seed_job_id AND sw.attempt = b.seed_attempt"
      "   WHERE b.job_id = a.job_id AND b.attempt < a.attempt AND b.seed_job_id = a.seed_job_id"
      "   AND abs(sw.cost_J - sv.cost_J) <= 1e-6 * sv.cost_J))"
      " FROM attempt a JOIN attempt sv ON sv.job_id = a.seed_job_id AND sv.attempt = a.seed_attempt"
      " WHERE a.start = 'polish'");
  ASSERT_TRUE(q.Step());
  const int64_t polishing = q.Int(0);
  EXPECT_GE(polishing, 6);
  EXPECT_GE(q.Int(1), 1);  // from an optimum that was not its neighbour's solution
  EXPECT_EQ(q.Int(2), polishing);  // every seed converged, in an earlier round
  EXPECT_EQ(q.Int(3), 0);  // no optimum of a neighbour twice
  // Each case's solution is still its best converged attempt.
  Statement best = r.db().Prepare(
      "SELECT count(*), sum(abs(best_J - solution_J) <= 1e-12 * solution_J) FROM case_optima");
  ASSERT_TRUE(best.Step());
  EXPECT_EQ(best.Int(0), 6);
  EXPECT_EQ(best.Int(1), 6);
}

// seed_limit_path = true reaches the workers: the 1400 MJ/m^2 case, seeded
// from the 1700 one, is solved along the limit path (its stages name the
// limits), and without the key it is not.
TEST(SearchPolicy, TheSeedLimitPathKeyReachesTheWorkers) {
  auto stages_at_1400 = [](const std::string& policy, const std::string& name) {
    const std::string text = "[study]\nname = \"q\"\nguess_start = false\npolish_passes = 0\n" +
                             policy + "\n[base]\nnodes = 30\nk3 = 0.1\n[[sweep]]\nkind = \"grid\"\n" +
                             "heat_load_max_mj_m2 = [1700, 1400]\n";
    const ResultsReader r(RunInto(Load(text), 1, name));
    Statement q = r.db().Prepare(
        "SELECT s.stages_json, j.seed_job_id IS NOT NULL, s.heat_load_mj_m2 FROM solution s"
        " JOIN job j USING (job_id) WHERE j.heat_load_max_mj_m2 = 1400 AND s.converged = 1");
    EXPECT_TRUE(q.Step());
    EXPECT_EQ(q.Int(1), 1);  // seeded from the 1700 case
    EXPECT_LE(q.Double(2), 1400.0 + 0.01);
    return q.Text(0);
  };
  const std::string with = stages_at_1400("seed_limit_path = true", "seedpath");
  EXPECT_NE(with.find("\"limit\""), std::string::npos) << with;
  EXPECT_NE(with.find("heat_load_max_mj_m2"), std::string::npos) << with;
  const std::string without = stages_at_1400("", "noseedpath");
  EXPECT_EQ(without.find("\"limit\""), std::string::npos) << without;
}

TEST(SearchPolicy, MultiStartFindsTheBetterOfTwoLocalOptima) {
  const std::string lists = "[11.97, 23.94]";
  const auto single =
      Outcomes(RunInto(Load(Study("guess_start = false\npolish_passes = 0", lists, "[0.1]")), 2, "single"));
  // The default policy: the planned start and the guess start (issue 34).
  const std::string db = RunInto(Load(Study("", lists, "[0.1]")), 2, "multi");
  const auto multi = Outcomes(db);
  ASSERT_EQ(single.size(), 2u);
  ASSERT_EQ(multi.size(), 2u);
  int better = 0;
  for (const auto& [c, x] : single) {
    EXPECT_LE(multi.at(c).J, x.J * (1 + 1e-9)) << c.substr(0, 8);
    better += multi.at(c).J < x.J * (1 - 1e-3);
  }
  EXPECT_GE(better, 1);
  {  // both optima of the case are kept
    const ResultsReader rr(db);
    Statement o = rr.db().Prepare("SELECT max(distinct_optima) FROM case_optima");
    ASSERT_TRUE(o.Step());
    EXPECT_GE(o.Int(0), 2);
  }
  // The better answer is a converged, feasible solution.
  const ResultsReader r(db);
  for (const JobRecord& j : r.Jobs({})) {
    const auto s = r.Solution(j.job_id);
    ASSERT_TRUE(s && s->converged);
    EXPECT_LE(s->max_violation, 1e-6);
    EXPECT_GE(s->metrics.min_q_kpa, j.spec.Real("q_min_kpa") - 1e-6);
  }
}

}  // namespace
}  // namespace cavopt
