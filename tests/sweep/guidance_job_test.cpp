// The guidance job kind run as the worker runs it: a flight into a fresh
// database, every row it stores read back against the flight itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "tests/results_schema/store_test_support.hpp"
#include "results_schema/csv_export.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "sweep/job_kind.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::SameBits;
using testing::TempDir;

// A guided flight stored and read back: every cycle, the flown samples, the
// initial plan as the job's solution.
TEST(GuidanceJob, FlightIsStoredWholeWithItsAttempt) {
  CaseSpec spec;
  std::string why;
  ASSERT_TRUE(spec.Set("mode", std::string("guidance"), &why));
  ASSERT_TRUE(spec.Set("nodes", int64_t{25}, &why));
  ASSERT_TRUE(spec.Set("guidance_cycle_s", 100.0, &why));  // few re-solves: quick
  ASSERT_TRUE(spec.Set("guidance_step_s", 2.0, &why));
  ASSERT_TRUE(spec.Set("mass_offset", 0.01, &why));
  ASSERT_TRUE(spec.Set("tolerance", 1e-6, &why));
  const GuidanceResult g = SimulateGuidance(spec.GuidanceOptions(), spec.Parameters());
  ASSERT_TRUE(g.initial_converged);
  ASSERT_TRUE(g.impacted);
  TempDir dir;
  ResultsWriter w(dir.File("g.db"));
  const int64_t job = w.AddJob(spec);
  const int attempt = w.BeginAttempt(job, std::nullopt, "log");
  // The worker's part of a guidance job: the same flight flown again (it is
  // deterministic) and stored with its rows, the attempt closed with it.
  WorkerJob wj;
  wj.db_path = dir.File("g.db");
  wj.job_id = job;
  wj.attempt = attempt;
  const JobKinds kinds;
  EXPECT_EQ(kinds.For(spec).Execute(wj, spec), kWorkerConverged);

  Statement s = w.db().Prepare(
      "SELECT mass_offset, e_pos_m, e_speed_mps, t_closed_loop_s, t_open_loop_s, dtf_s, cycles,"
      " impacted, job_status FROM guidance_summary WHERE job_id = ?");
  s.Bind(1, job);
  ASSERT_TRUE(s.Step());
  EXPECT_EQ(s.Double(0), 0.01);
  EXPECT_TRUE(SameBits(s.Double(1), g.e_pos_m));
  EXPECT_TRUE(SameBits(s.Double(2), g.e_speed_mps));
  EXPECT_TRUE(SameBits(s.Double(3), g.t_closed_loop_s));
  EXPECT_TRUE(SameBits(s.Double(4), g.t_open_loop_s));
  EXPECT_TRUE(SameBits(s.Double(5), g.dtf_s));
  EXPECT_EQ(s.Int(6), int64_t(g.cycles.size()));
  EXPECT_EQ(s.Int(7), 1);
  EXPECT_EQ(s.Text(8), "done");
  // The reader gives the flight back as it was recorded; other jobs have none.
  const ResultsReader reader(dir.File("g.db"));
  const std::optional<FlightRecord> f = reader.Flight(job);
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->impacted);
  EXPECT_TRUE(SameBits(f->e_pos_m, g.e_pos_m));
  EXPECT_TRUE(SameBits(f->t_closed_loop_s, g.t_closed_loop_s));
  // The path constraints flown, in the keys' units (schema v15).
  EXPECT_TRUE(SameBits(f->min_q_kpa, g.flown_path.min_q_pa / 1e3));
  EXPECT_TRUE(SameBits(f->max_q_kpa, g.flown_path.max_q_pa / 1e3));
  EXPECT_TRUE(SameBits(f->heat_load_mj_m2, g.flown_path.heat_load_j_m2 / 1e6));
  EXPECT_TRUE(SameBits(f->max_heat_rate_w_m2, g.flown_path.max_heat_rate_w_m2));
  EXPECT_NEAR(f->max_accel_g, g.flown_path.max_accel_mps2 / 9.80665, 1e-12 * f->max_accel_g);
  EXPECT_GT(f->min_q_kpa, 0.0);
  // Solve times are the worker's own (wall clock): consistent with its cycles.
  double longest = 0.0;
  for (const CycleRecord& c : reader.Cycles(job)) longest = std::max(longest, c.solve_seconds);
  EXPECT_TRUE(SameBits(f->max_solve_s, longest));
  EXPECT_EQ(f->cycles, int(g.cycles.size()));
  EXPECT_EQ(f->converged_cycles, g.ConvergedCycles());
  EXPECT_FALSE(reader.Flight(job + 1));
  const std::string id = std::to_string(job);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM guidance_cycle WHERE job_id = " + id),
            int64_t(g.cycles.size()));
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM guidance_sample WHERE job_id = " + id),
            g.flown->times().size());
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM node WHERE job_id = " + id), 25);
  EXPECT_EQ(Count(w.db(), "SELECT outcome = 'converged' FROM attempt WHERE job_id = " + id), 1);
  // The last flown sample is the impact, on the ground.
  Statement last = w.db().Prepare(
      "SELECT altitude_km, t_s FROM guidance_sample WHERE job_id = ? ORDER BY i DESC LIMIT 1");
  last.Bind(1, job);
  ASSERT_TRUE(last.Step());
  EXPECT_NEAR(last.Double(0), 0.0, 1e-6);
  EXPECT_TRUE(SameBits(last.Double(1), g.impact_time_s));

  // The exports of a guided flight: one row per flight, cycle and step.
  auto rows = [&](ExportWhat what, std::string* header) {
    ExportOptions o;
    o.what = what;
    std::ostringstream out;
    const long n = ExportCsv(reader, o, out);
    *header = out.str().substr(0, out.str().find('\n'));
    return n;
  };
  std::string header;
  EXPECT_EQ(rows(ExportWhat::kGuidance, &header), 1);
  EXPECT_NE(header.find("e_pos_m"), std::string::npos) << header;
  EXPECT_NE(header.find("t_closed_loop_s"), std::string::npos) << header;
  EXPECT_EQ(rows(ExportWhat::kCycles, &header), long(g.cycles.size()));
  EXPECT_NE(header.find("solve_seconds"), std::string::npos) << header;
  EXPECT_EQ(rows(ExportWhat::kFlown, &header), long(g.flown->times().size()));
  EXPECT_NE(header.find("mass_offset"), std::string::npos) << header;
  // ... and the flown trajectory exported value for value: the core's table
  // of the flight (17 digits read back are the same doubles).
  ExportOptions fo;
  fo.what = ExportWhat::kFlown;
  std::ostringstream csv;
  ExportCsv(reader, fo, csv);
  std::istringstream lines(csv.str());
  std::string line;
  std::getline(lines, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string f; std::getline(h, f, ',');) names.push_back(f);
  }
  const NodeTable want = MakePropagatedTable(spec.Parameters(), *g.flown);
  for (Eigen::Index r = 0; std::getline(lines, line); ++r) {
    std::vector<std::string> fields;
    std::istringstream in(line);
    for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
    ASSERT_EQ(fields.size(), names.size());
    for (size_t c = 0; c < want.columns.size(); ++c) {
      const size_t at = size_t(std::find(names.begin(), names.end(), want.columns[c]) - names.begin());
      ASSERT_LT(at, names.size()) << want.columns[c];
      ASSERT_EQ(std::stod(fields[at]), want.rows(r, Eigen::Index(c))) << want.columns[c] << " row " << r;
    }
  }
}

}  // namespace
}  // namespace cavopt
