// A study file run again into its database by a newer program that gives
// some of its cases another identity (here: schema v12's iteration budget of
// the guidance re-solves, a new default, so a flight at the default is a new
// case). The study is then its cases as this program defines them: the new
// case is solved although the earlier run had reached its polishing rounds,
// the replaced one leaves the study but stays in the database, and nothing
// else is solved again.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <sstream>

#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "sweep/sweep_runner.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;

TEST(StudyUpgrade, ACaseWhoseIdentityChangedIsSolvedAndReplacesTheOldOneInTheStudy) {
  const auto dir = std::filesystem::temp_directory_path() / ("cavopt-upgrade-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string fixtures = std::string(CAVOPT_SWEEP_FIXTURES) + "/../../results_schema/fixtures/";
  const std::string db = (dir / "v11.db").string();
  // The v11 program's run of schema_v11.toml: two optimizations polished
  // (rounds 1-3) and a flight with no cap on its re-solves.
  std::filesystem::copy_file(fixtures + "schema_v11.db", db);
  StudyDefinition study;
  std::vector<StudyError> errors;
  ASSERT_TRUE(LoadStudyFile(fixtures + "schema_v11.toml", &study, &errors));
  int64_t old_flight = 0;
  { const ResultsWriter migrate(db); }  // to v12
  for (const JobRecord& j : ResultsReader(db).Jobs({}))
    if (j.spec.Text("mode") == "guidance") old_flight = j.job_id;
  ASSERT_GT(old_flight, 0);
  const int64_t attempts_before = Count(ResultsReader(db).db(), "SELECT count(*) FROM attempt");

  SweepRunner::Options o;
  o.worker_binary = CAVOPT_BINARY;
  o.workers = 2;
  std::ostringstream log;
  o.log = &log;
  const SweepRunner::Summary s = RunSweep(o, study, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
  EXPECT_EQ(s.failed, 0);
  EXPECT_EQ(s.solved, 1);
  EXPECT_EQ(s.pending, 0);
  EXPECT_NE(log.str().find("1 case(s) of study fixture_v11 stored by an earlier run are other cases"),
            std::string::npos)
      << log.str();

  const ResultsReader r(db);
  // The study's flight is a new job, flown with the budget, the only new attempt.
  const std::string flights =
      "SELECT j.job_id FROM study_job sj JOIN study s USING (study_id) JOIN job j USING (job_id)"
      " WHERE s.name = 'fixture_v11' AND j.mode = 'guidance'";
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM (" + flights + ")"), 1);
  const int64_t new_flight = Count(r.db(), flights);
  EXPECT_NE(new_flight, old_flight);
  EXPECT_EQ(std::get<int64_t>(r.Job(new_flight).spec.Get("resolve_max_iterations")),
            GuidanceSimulation::Options{}.resolve_max_iterations);
  ASSERT_TRUE(r.Flight(new_flight));
  EXPECT_TRUE(r.Flight(new_flight)->impacted);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM attempt"), attempts_before + 1);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM study_job sj JOIN study s USING (study_id)"
                          " WHERE s.name = 'fixture_v11'"),
            3);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM study_guidance WHERE study = 'fixture_v11'"), 1);
  // The old flight is kept, as it was flown: uncapped.
  ASSERT_TRUE(r.Flight(old_flight));
  EXPECT_EQ(std::get<int64_t>(r.Job(old_flight).spec.Get("resolve_max_iterations")), 0);

  // Run again: nothing to do.
  const SweepRunner::Summary again = RunSweep(o, study, db);
  EXPECT_EQ(again.solved, 0);
  EXPECT_EQ(again.attempts, 0);
  EXPECT_EQ(Count(ResultsReader(db).db(), "SELECT count(*) FROM attempt"), attempts_before + 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cavopt
