// Issue 34, first acceptance item, on the issue's own study: 8 cases of
// q_min 11.97 ... 26 kPa at N = 30, k = (1, 1, 0.1), verified. The default
// search ends at or below every case's cold solve from the program's guess
// (the optimum family a crash-and-retry run used to stumble on), and a
// worker killed at a random moment of the run changes no answer, bit for
// bit, in each of 5 runs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "results_schema/results_reader.hpp"
#include "sweep/sweep_runner.hpp"

namespace cavopt {
namespace {

const std::string kFixtures = CAVOPT_SWEEP_FIXTURES;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cavopt-crash-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

StudyDefinition Load(const std::string& policy) {
  const std::string text = "[study]\nname = \"grid8\"\n" + policy +
                           "\n[base]\nnodes = 30\nk1 = 1.0\nk2 = 1.0\nk3 = 0.1\nverify = true\n"
                           "[[sweep]]\nkind = \"grid\"\n"
                           "q_min_kpa = [11.97, 13.97, 15.98, 17.98, 19.99, 21.99, 23.99, 26.0]\n";
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(ParseStudyText(text, "grid8.toml", &s, &errors))
      << (errors.empty() ? "" : errors[0].ToString());
  return s;
}

// Each case's stored J by case hash; every case must be solved.
std::map<std::string, double> Optima(const std::string& db) {
  const ResultsReader r(db);
  std::map<std::string, double> out;
  for (const JobRecord& j : r.Jobs({})) {
    const auto s = r.Solution(j.job_id);
    EXPECT_TRUE(s && s->converged) << j.label;
    if (s && s->converged) out[j.spec.Hash()] = s->metrics.cost_J;
  }
  return out;
}

int64_t Count(const std::string& db, const std::string& sql) {
  const ResultsReader r(db);
  Statement s = r.db().Prepare(sql);
  s.Step();
  return s.Int(0);
}

std::string RunStudy(const StudyDefinition& study, const std::string& worker, const std::string& dir) {
  SweepRunner::Options o;
  o.worker_binary = worker;
  std::ostringstream log;
  o.log = &log;
  const std::string db = dir + "/r.db";
  const SweepRunner::Summary s = RunSweep(o, study, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished) << log.str();
  EXPECT_EQ(s.failed, 0) << s.Report();
  return db;
}

class CrashIndependence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { clean_ = RunStudy(Load(""), CAVOPT_BINARY, TempDir("clean")); }
  static inline std::string clean_;
};

// Every case's answer is at or below its cold solve from the program's
// guess alone (the same case solved with no neighbour and no polishing).
// Before issue 34 the planned chain and polishing ended at J = 0.0081224
// (11.97 kPa) ... 0.0081375 (26 kPa), a family the guess start beats by
// 17-20 %.
TEST_F(CrashIndependence, TheDefaultSearchEndsAtOrBelowEveryColdStart) {
  const auto best = Optima(clean_);
  ASSERT_EQ(best.size(), 8u);
  const auto cold = Optima(RunStudy(Load("seeding = \"cold\"\npolish_passes = 0"), CAVOPT_BINARY, TempDir("cold")));
  ASSERT_EQ(cold.size(), 8u);
  for (const auto& [c, j] : cold) EXPECT_LE(best.at(c), j * (1 + 1e-9)) << c.substr(0, 8);
  // And the stored answers are solutions: feasible, q_min held.
  const ResultsReader r(clean_);
  for (const JobRecord& j : r.Jobs({})) {
    const auto s = r.Solution(j.job_id);
    ASSERT_TRUE(s && s->converged);
    EXPECT_LE(s->max_violation, 1e-6) << j.label;
    EXPECT_GE(s->metrics.min_q_kpa, j.spec.Real("q_min_kpa") - 1e-6) << j.label;
  }
}

// Five runs, each with one worker killed (SIGKILL) at a moment drawn at
// random: the n-th start of the run or the first later one still running
// t seconds after it began. Each run repeats the killed start and ends with
// the uninterrupted run's J in every case, to the bit.
TEST_F(CrashIndependence, AWorkerKilledAtARandomMomentChangesNoAnswer) {
  const auto clean = Optima(clean_);
  ASSERT_EQ(clean.size(), 8u);
  const int64_t starts = Count(clean_, "SELECT count(*) FROM attempt");
  ASSERT_GT(starts, 8);
  std::mt19937 random(34);  // fixed: the same moments every time the test runs
  std::uniform_int_distribution<int64_t> nth(1, starts - 2);
  std::uniform_real_distribution<double> after(0.02, 0.25);
  setenv("CAVOPT_REAL", CAVOPT_BINARY, 1);
  for (int trial = 1; trial <= 5; ++trial) {
    const std::string dir = TempDir("kill" + std::to_string(trial));
    const int64_t n = nth(random);
    const double t = after(random);
    setenv("CAVOPT_KILL_COUNTER", (dir + "/starts").c_str(), 1);
    setenv("CAVOPT_KILL_NTH", std::to_string(n).c_str(), 1);
    setenv("CAVOPT_KILL_AFTER_S", std::to_string(t).c_str(), 1);
    const std::string db = RunStudy(Load(""), kFixtures + "/kill_worker.sh", dir);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": start " + std::to_string(n) + " on, after " +
                 std::to_string(t) + " s");
    ASSERT_TRUE(std::filesystem::exists(dir + "/starts.killed/start")) << "no start was killed";
    EXPECT_EQ(Count(db, "SELECT count(*) FROM attempt WHERE outcome = 'crashed'"), 1);
    const auto got = Optima(db);
    ASSERT_EQ(got.size(), clean.size());
    for (const auto& [c, j] : clean)
      EXPECT_TRUE(SameBits(got.at(c), j)) << c.substr(0, 8) << ": " << got.at(c) << " against " << j;
  }
  unsetenv("CAVOPT_KILL_COUNTER");
}

}  // namespace
}  // namespace cavopt
