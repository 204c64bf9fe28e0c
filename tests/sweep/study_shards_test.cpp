// Shards and waves (issue 14) without a scheduler: the assignment of cases
// to shards, and a study run wave by wave in shards merged after each wave
// giving exactly the local run's answers (the Slurm tests do the same on a
// real cluster: tests/cluster/submit_test.py).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "results_schema/database_merge.hpp"
#include "results_schema/results_reader.hpp"
#include "sweep/study_file.hpp"
#include "sweep/study_shards.hpp"
#include "sweep/sweep_runner.hpp"

namespace cavopt {
namespace {

namespace fs = std::filesystem;

PlannedJob Job(int64_t id, std::optional<int64_t> seed, double start, double end) {
  PlannedJob j;
  j.job_id = id;
  j.seed = seed;
  j.est_start = start;
  j.est_finish = end;
  return j;
}

TEST(StudyShards, ChainsStayInTheirSeedsShardUpToItsShare) {
  // A root and a chain of five equal solves, plus a second root with one
  // dependant: 7 units of work, 3.5 per shard of two.
  const std::vector<PlannedJob> plan = {Job(1, std::nullopt, 0, 1), Job(2, 1, 1, 2), Job(3, 2, 2, 3),
                                        Job(4, 3, 3, 4),            Job(5, 4, 4, 5), Job(6, std::nullopt, 0, 1),
                                        Job(7, 6, 1, 2)};
  const auto place = AssignShards(plan, 2, 4.0);
  auto at = [&](int64_t id) { return place.at(id); };
  EXPECT_EQ(at(1), (ShardPlace{1, 1}));
  EXPECT_EQ(at(2), (ShardPlace{1, 1}));
  EXPECT_EQ(at(3), (ShardPlace{1, 1}));  // 3 units: within the share
  EXPECT_EQ(at(4), (ShardPlace{1, 2}));  // a fourth would pass it: the next wave's lightest shard
  EXPECT_EQ(at(5), (ShardPlace{1, 2}));  // (a tie: the lower number); its chain goes on there
  EXPECT_EQ(at(6), (ShardPlace{2, 1}));  // a root goes to the shard lightest in wave 1
  EXPECT_EQ(at(7), (ShardPlace{2, 1}));  // and its dependant stays with it
  // With waves that cost nothing, splitting the chain over more of them is
  // no shorter either (k = 2's share, 1.75, gives five waves of 1): the same.
  EXPECT_EQ(AssignShards(plan, 2, 0.0), place);
  // One shard: everything in one wave.
  for (const auto& [id, p] : AssignShards(plan, 1)) EXPECT_EQ(p, (ShardPlace{1, 1})) << id;
  // A fan: a root and eight dependants on 4 shards. The root's shard keeps
  // its share of wave 1; the rest go to wave 2, over all four shards, the
  // root's own included.
  std::vector<PlannedJob> fan = {Job(1, std::nullopt, 0, 2)};
  for (int i = 2; i <= 9; ++i) fan.push_back(Job(i, 1, 2, 3));
  const auto f = AssignShards(fan, 4, 0.5);
  std::map<int, int> per_shard_in_wave2;
  for (const auto& [id, p] : f)
    if (p.wave == 2) ++per_shard_in_wave2[p.shard];
  EXPECT_EQ(f.at(1), (ShardPlace{1, 1}));
  EXPECT_EQ(per_shard_in_wave2.size(), 4u);
}

TEST(StudyShards, OptionsNameTheShardFields) {
  SweepRunner::Options o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.shard_index = 1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("shard_index"), std::string::npos);
  o.shard_count = 4;
  EXPECT_TRUE(o.IsValid(&why));
  o.shard_index = 5;
  EXPECT_FALSE(o.IsValid(&why));
  o.wave_dry_run = true;
  o.shard_index = 0;
  EXPECT_TRUE(o.IsValid(&why));
}

struct CaseAnswer {
  double J = 0;
  std::string seed_case, check;
  int attempts = 0;
};

std::map<std::string, CaseAnswer> Answers(const std::string& db) {
  const ResultsReader r(db);
  std::map<int64_t, std::string> hash;
  for (const JobRecord& j : r.Jobs({})) hash[j.job_id] = j.case_hash;
  std::map<std::string, CaseAnswer> out;
  for (const JobRecord& j : r.Jobs({})) {
    CaseAnswer a;
    const auto s = r.Solution(j.job_id);
    EXPECT_TRUE(s && s->converged) << j.case_hash;
    if (s) a.J = s->metrics.cost_J;
    if (j.seed_job_id) a.seed_case = hash.at(*j.seed_job_id);
    Statement c = r.db().Prepare("SELECT coalesce(optimum_check, '') FROM job WHERE job_id = ?");
    c.Bind(1, j.job_id);
    if (c.Step()) a.check = c.Text(0);
    a.attempts = static_cast<int>(r.Attempts(j.job_id).size());
    out[j.case_hash] = a;
  }
  return out;
}

TEST(StudyShards, AStudyRunInWavesOfShardsGivesTheLocalAnswers) {
  StudyDefinition study;
  std::vector<StudyError> errors;
  ASSERT_TRUE(LoadStudyFile(std::string(CAVOPT_SWEEP_FIXTURES) + "/small_n30.toml", &study, &errors));
  const fs::path dir = fs::temp_directory_path() / ("cavopt-shards-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  SweepRunner::Options local;
  local.worker_binary = CAVOPT_BINARY;
  const std::string local_db = (dir / "local.db").string();
  ASSERT_EQ(RunSweep(local, study, local_db).failed, 0);

  const int shards = 3;
  const std::string merged = (dir / "merged.db").string();
  int waves = 0;
  for (;; ++waves) {
    ASSERT_LT(waves, 20) << "the waves do not end";
    // The next wave, planned on a copy (as `cavopt submit` does).
    const std::string plan_db = (dir / ("plan-" + std::to_string(waves) + ".db")).string();
    if (fs::exists(merged)) fs::copy_file(merged, plan_db);
    SweepRunner::Options dry;
    dry.shard_count = shards;
    dry.wave_dry_run = true;
    const SweepRunner::Summary plan = RunSweep(dry, study, plan_db);
    ASSERT_EQ(plan.wave_starts.size(), size_t(shards));
    if (plan.starts_left == 0) break;
    std::vector<std::string> published;
    for (int i = 1; i <= shards; ++i) {
      if (plan.wave_starts[size_t(i - 1)] == 0) continue;
      const std::string shard_db = (dir / ("w" + std::to_string(waves) + "-s" + std::to_string(i) + ".db")).string();
      if (fs::exists(merged)) fs::copy_file(merged, shard_db);
      SweepRunner::Options o = local;
      o.workers = 1;
      o.shard_index = i;
      o.shard_count = shards;
      o.shard_publish = shard_db + ".delta";  // what it added (as `cavopt submit`'s tasks do)
      const SweepRunner::Summary s = RunSweep(o, study, shard_db);
      ASSERT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
      EXPECT_GE(s.attempts, plan.wave_starts[size_t(i - 1)]);
      ASSERT_TRUE(fs::exists(o.shard_publish));
      if (waves > 0) {
        EXPECT_LT(fs::file_size(o.shard_publish), fs::file_size(shard_db)) << "a delta as big as the shard";
      }
      published.push_back(o.shard_publish);
    }
    ASSERT_FALSE(published.empty()) << "starts left, but no shard can run one";
    MergeShards({}, merged, published);
  }
  EXPECT_GE(waves, 3);  // chains cross shards, and polishing takes a wave per round
  RunSweep(local, study, merged);  // the conclusion: each case's polishing verdict

  const auto a = Answers(local_db), b = Answers(merged);
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), a.size());
  for (const auto& [h, x] : a) {
    const CaseAnswer& y = b.at(h);
    EXPECT_EQ(x.J, y.J) << h;  // bit for bit: the same seeds, the same solves
    EXPECT_EQ(x.seed_case, y.seed_case) << h;
    EXPECT_EQ(x.check, y.check) << h;
    EXPECT_EQ(x.attempts, y.attempts) << h;  // no start made twice, none missing
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cavopt
