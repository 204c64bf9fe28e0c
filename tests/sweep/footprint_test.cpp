// A footprint (issue 37) run as a study: each ray's farthest and nearest
// reachable target bracketed by the frontier search, every evaluation a
// case whose target lies on its ray, the boundary in footprint_boundary in
// polygon order; and a run killed mid-footprint resumes to the same
// boundary, solving nothing twice. Coarse (N = 30, 2000 km brackets) so
// that it runs in a test; studies/footprint.toml is the real one.
#include <gtest/gtest.h>

#include <cmath>

#include "core/boundary_geometry.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/search_records.hpp"
#include "sweep/sweep_runner.hpp"
#include "tests/results_schema/store_test_support.hpp"
#include "tests/sweep/run_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::RealWorkers;
using testing::TempDir;

StudyDefinition Footprint() {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(ParseStudyText(R"(
[study]
name = "footprint"
[base]
nodes = 30
max_iterations = 300
[[search]]
name = "fp"
kind = "footprint"
azimuths_deg = [-30, 0, 30]
range_km = { min = 300, max = 12000, tolerance = 2000 }
max_evaluations = 8
)", "footprint.toml", &s, &errors)) << (errors.empty() ? "" : errors[0].ToString());
  return s;
}

// The boundary, to the bit.
std::string BoundaryRows(const ResultsReader& r) {
  std::string out;
  Statement q = r.db().Prepare(
      "SELECT side, azimuth_deg, state, printf('%.17g', reachable_range_km), printf('%.17g', unreachable_range_km),"
      " evaluations FROM footprint_boundary ORDER BY footprint, polygon_order");
  while (q.Step())
    for (int i = 0; i < 6; ++i) out += q.Text(i) + "|";
  return out;
}

// Each ray bracketed by cases on it; the boundary a polygon.
void ExpectEveryRayBracketedByCasesOnIt(const ResultsReader& r) {
  const std::vector<SearchRecord> halves = ReadSearchRecords(r.db());
  ASSERT_EQ(halves.size(), 2u);
  for (const SearchRecord& h : halves) {
    EXPECT_EQ(h.state, "finished") << h.name << " " << h.reason;
    ASSERT_EQ(h.frontier.size(), 3u) << h.name;
    for (const FrontierPointRecord& p : h.frontier) {
      EXPECT_NE(p.state, "running");
      EXPECT_NE(p.state, "budget");
      if (p.state == "bracketed" || p.state == "unclassified") {
        EXPECT_LE(p.width.value_or(1e9), 2000.0);
      }
      // The reachable end is a converged case whose target is on the ray.
      ASSERT_TRUE(p.feasible_job_id) << h.name << " " << p.swept_value.value_or(0);
      ASSERT_TRUE(r.Solution(*p.feasible_job_id)->converged);
      const CavParameters params = r.Job(*p.feasible_job_id).spec.Parameters();
      const TargetPoint want = TargetOnRay(*p.swept_value * M_PI / 180, *p.feasible_value * 1e3, params.model.re);
      const TargetPoint got = TargetOf(params);
      EXPECT_NEAR(got.downrange, want.downrange, 1e-3);
      EXPECT_NEAR(got.crossrange, want.crossrange, 1e-3);
    }
  }
  // Every probe starts warm from a solved case (DesignCaseSource::
  // SeedsFromSolvedOnly), not from another probe of its wave: only the
  // base case starts cold.
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM attempt a JOIN job j USING (job_id) WHERE a.start = 'planned'"
                          " AND a.seed_job_id IS NULL AND j.target_downrange_km IS NOT NULL"), 0);
  // Straight ahead the vehicle reaches beyond the thesis's target (the
  // reference, solved first on every ray) and falls short of 300 km.
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM footprint_boundary WHERE azimuth_deg = 0 AND side = 'far'"
                          " AND reachable_range_km > 2800"), 1);
  // The view walks the boundary: the far ends by bearing, then the near back.
  Statement q = r.db().Prepare("SELECT side, azimuth_deg FROM footprint_boundary ORDER BY polygon_order");
  std::string walk;
  while (q.Step()) walk += q.Text(0) + q.Text(1) + " ";
  EXPECT_EQ(walk, "far-30.0 far0.0 far30.0 near30.0 near0.0 near-30.0 ");
}

// One test, to solve the footprint once clean (2 x 40 s on 2 cores).
TEST(Footprint, EveryRayIsBracketedAndAKilledFootprintResumesToTheSameBoundary) {
  TempDir dir;
  const StudyDefinition study = Footprint();
  const std::string clean = dir.File("clean.db");
  ASSERT_EQ(RunSweep(RealWorkers(), study, clean).outcome, SweepRunner::Outcome::kFinished);
  ExpectEveryRayBracketedByCasesOnIt(ResultsReader(clean));

  const std::string db = dir.File("killed.db");
  // Killed once the far half has bisected on some ray and is solving more.
  const testing::KilledRun k = testing::RunAndKillWhen(
      db, "SELECT count(*) = 1 FROM design_search WHERE name = 'fp-far' AND evaluations >= 5 AND state = 'running'",
      120, 200000, [&] { RunSweep(RealWorkers(), study, db); });
  ASSERT_TRUE(k.reached) << "the footprint never got going";
  ASSERT_TRUE(k.killed);
  ASSERT_EQ(RunSweep(RealWorkers(), study, db).outcome, SweepRunner::Outcome::kFinished);
  const ResultsReader a(clean), b(db);
  EXPECT_EQ(BoundaryRows(a), BoundaryRows(b));
  EXPECT_EQ(Count(a.db(), "SELECT count(*) FROM job"), Count(b.db(), "SELECT count(*) FROM job"));
  EXPECT_EQ(testing::StartsMadeTwice(b.db()), 0);
}

}  // namespace
}  // namespace cavopt
