// Trend checks (sweep/trend_check.hpp) on a store with known costs.
#include "sweep/trend_check.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>
#include <map>
#include <tuple>

#include "results_schema/results_writer.hpp"

namespace cavopt {
namespace {

// An empty folder for one test's database, named for the test and process.
std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Stores `spec` as a converged case of `study` at `position` with cost J, as
// a solve would have stored it (without a trajectory the writer leaves the
// figures empty, so J is set afterwards); `r` may carry sensitivities.
int64_t StoreSolved(ResultsWriter& w, int64_t study, int position, const CaseSpec& spec, double J,
                    CaseResult r = {}) {
  const int64_t job = w.AddJob(spec);
  w.LinkJob(study, job, position);
  r.nodes = spec.Nodes();
  r.mesh = Mesh::Single(spec.Nodes() - 1);
  r.summary.status = SolveStatus::kConverged;
  w.RecordResult(job, spec, r);
  w.db().Prepare("UPDATE solution SET cost_J = ? WHERE job_id = ?").Bind(1, J).Bind(2, job).Run();
  return job;
}

TEST(TrendCheck, ExpectedDirections) {
  EXPECT_EQ(ExpectedTrend("q_min_kpa"), +1);           // a floor: tighter costs
  EXPECT_EQ(ExpectedTrend("heat_load_max_mj_m2"), -1); // a ceiling: looser helps
  EXPECT_EQ(ExpectedTrend("ld_max"), -1);
  EXPECT_EQ(ExpectedTrend("k3"), +1);
  EXPECT_FALSE(ExpectedTrend("nodes"));
  EXPECT_FALSE(ExpectedTrend("mass_kg"));
}

// A q_min sweep whose middle case is too cheap and a Q_max sweep (with the
// unlimited case as its loosest end) that is monotone but for one pair.
TEST(TrendCheck, FlagsThePairsThatMoveAgainstTheExpectedDirection) {
  const auto dir = FreshDir("cavopt-trend");
  const std::string db = (dir / "r.db").string();
  {
    ResultsWriter w(db);
    const int64_t study = w.AddStudy({"s", "", "s.toml", "text"});
    int position = 0;
    auto add = [&](const char* key, ParamValue v, double J) {
      CaseSpec spec;
      std::string why;
      if (key) {
        EXPECT_TRUE(spec.Set(key, v, &why)) << why;
      }
      EXPECT_TRUE(spec.Set("nodes", int64_t{20}, &why));
      return StoreSolved(w, study, position++, spec, J);
    };
    add(nullptr, {}, 0.0045);                 // the base: q_min 11.97, no Q_max
    add("q_min_kpa", 23.94, 0.0040);          // cheaper than the base: flagged
    add("q_min_kpa", 35.91, 0.0052);
    add("heat_load_max_mj_m2", 2000.0, 0.0046);
    add("heat_load_max_mj_m2", 1600.0, 0.0044);  // cheaper than 2000: flagged
    add("heat_load_max_mj_m2", 1200.0, 0.0300);
  }
  const ResultsReader r(db);
  const TrendReport t = CheckTrends(r);
  EXPECT_EQ(t.sweeps, 2);
  EXPECT_EQ(t.pairs, 5);  // 2 along q_min, 3 along Q_max (1200, 1600, 2000, none)
  ASSERT_EQ(t.flags.size(), 2u);
  EXPECT_EQ(t.flags[0].parameter, "q_min_kpa");
  EXPECT_DOUBLE_EQ(t.flags[0].from_value, 11.97);
  EXPECT_DOUBLE_EQ(t.flags[0].to_value, 23.94);
  EXPECT_EQ(t.flags[1].parameter, "heat_load_max_mj_m2");
  EXPECT_DOUBLE_EQ(t.flags[1].from_value, 1600.0);
  EXPECT_DOUBLE_EQ(t.flags[1].to_value, 2000.0);
  EXPECT_NE(t.flags[1].ToString().find("1600 -> 2000"), std::string::npos) << t.flags[1].ToString();
  std::filesystem::remove_all(dir);
}

// Each case's stored dJ/dp against its neighbours' secant: the middle one has
// the wrong sign (as a case on another local optimum would), the ends agree.
TEST(TrendCheck, SetsEachSensitivityAgainstTheNeighboursSecant) {
  const auto dir = FreshDir("cavopt-sens");
  const std::string db = (dir / "r.db").string();
  std::map<double, int64_t> job_of;
  {
    ResultsWriter w(db);
    const int64_t study = w.AddStudy({"s", "", "s.toml", "text"});
    int position = 0;
    for (auto [q_kpa, J, dj_per_kpa] : {std::tuple{11.97, 0.0045, 4.0e-5},
                                        {23.94, 0.0050, -7.0e-5},
                                        {35.91, 0.0062, 1.1e-4}}) {
      CaseSpec spec;
      std::string why;
      EXPECT_TRUE(spec.Set("q_min_kpa", q_kpa, &why)) << why;
      CaseResult r;
      r.sensitivities.push_back({CaseParameter::kQMin, dj_per_kpa / 1e3, 0, 0.0});  // per Pa
      job_of[q_kpa] = StoreSolved(w, study, position++, spec, J, r);
    }
  }
  const ResultsReader r(db);
  const TrendReport t = CheckTrends(r);
  ASSERT_EQ(t.sensitivities.size(), 3u);
  EXPECT_EQ(t.SensitivityDisagreements(), 1);
  for (const SensitivityComparison& c : t.sensitivities) {
    EXPECT_EQ(c.parameter, "q_min_kpa");
    if (c.value == 23.94) {
      EXPECT_FALSE(c.agrees);
      EXPECT_EQ(c.job, job_of[23.94]);
      EXPECT_NEAR(c.secant, (0.0062 - 0.0045) / (35.91 - 11.97), 1e-15);
      EXPECT_NEAR(c.dj_dp, -7.0e-5, 1e-18);
    } else {
      EXPECT_TRUE(c.agrees) << c.ToString();
    }
  }
  std::filesystem::remove_all(dir);
}

// On adaptive meshes J is resolved to about mesh_tolerance: a move against the
// trend within it is mesh noise (the adaptive thesis study's 2300 MJ/m^2 sat
// 2e-6 below the unlimited case), one beyond it is flagged. The same 2e-6 on
// the fixed mesh, whose NLP is solved exactly, is flagged.
TEST(TrendCheck, OnAdaptiveMeshesToleratesWhatTheMeshDoesNotResolve) {
  const auto dir = FreshDir("cavopt-trend-mesh");
  const std::string db = (dir / "r.db").string();
  {
    ResultsWriter w(db);
    for (const char* mesh : {"fixed", "adaptive"}) {
      const int64_t study = w.AddStudy({mesh, "", std::string(mesh) + ".toml", "text"});
      int position = 0;
      for (auto [q_max, J] : {std::pair{0.0, 0.0045}, {2300.0, 0.0045 * (1 - 2e-6)},
                              {2000.0, 0.0045 * (1 - 2e-6) * (1 - 1e-4)}}) {
        CaseSpec spec;
        std::string why;
        EXPECT_TRUE(spec.Set("mesh", std::string(mesh), &why)) << why;
        EXPECT_TRUE(spec.Set("mesh_tolerance", 1e-5, &why)) << why;
        if (q_max > 0) {
          EXPECT_TRUE(spec.Set("heat_load_max_mj_m2", q_max, &why)) << why;
        }
        StoreSolved(w, study, position++, spec, J);
      }
    }
  }
  const ResultsReader r(db);
  const TrendReport t = CheckTrends(r);
  EXPECT_EQ(t.pairs, 4);
  std::vector<std::tuple<std::string, double, double>> flagged;
  for (const TrendFlag& f : t.flags) flagged.emplace_back(f.study, f.from_value, f.to_value);
  const double none = std::numeric_limits<double>::infinity();
  EXPECT_EQ(flagged, (std::vector<std::tuple<std::string, double, double>>{
                         {"fixed", 2000.0, 2300.0}, {"fixed", 2300.0, none}, {"adaptive", 2000.0, 2300.0}}));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cavopt
