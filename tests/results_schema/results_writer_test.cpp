#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <sstream>

#include "core/case_solver.hpp"
#include "results_schema/csv_export.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/schema_migrations.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::SmallSolvedCase;
using testing::TempDir;

using testing::Count;
using testing::SameBits;

// In a forked child: stores `count` copies of the case (k2 = 1, 2, ...),
// each a whole job, then exits; never returns into the test framework.
[[noreturn]] void WriteCopiesAndExit(const std::string& path, const testing::SolvedCase& c,
                                     int count, bool mark_running) {
  try {
    ResultsWriter w(path);
    for (int i = 0; i < count; ++i) {
      CaseSpec s = c.spec;
      std::string why;
      s.Set("k2", 1.0 + i, &why);
      const int64_t job = w.AddJob(s);
      if (mark_running) w.MarkRunning(job);
      w.RecordResult(job, s, c.result);
    }
  } catch (...) {
    _exit(1);
  }
  _exit(0);
}

TEST(ResultsWriter, StoredCaseReadsBackBitForBit) {
  const auto& c = SmallSolvedCase();
  ASSERT_TRUE(c.result.Converged());
  TempDir dir;
  const std::string path = dir.File("r.db");
  int64_t job = 0;
  {
    ResultsWriter w(path);
    job = w.AddJob(c.spec);
    w.MarkRunning(job);
    w.RecordResult(job, c.spec, c.result);
  }
  const ResultsReader r(path);
  const JobRecord j = r.Job(job);
  EXPECT_EQ(j.status, JobStatus::kDone);
  EXPECT_EQ(j.attempts, 1);
  EXPECT_EQ(j.case_hash, c.spec.Hash());
  EXPECT_EQ(j.spec.CanonicalText(), c.spec.CanonicalText());

  const auto s = r.Solution(job);
  ASSERT_TRUE(s);
  const SolutionMetrics& a = s->metrics;
  const SolutionMetrics& b = c.result.metrics;
  for (auto [x, y] : {std::pair{a.cost_J, b.cost_J}, {a.term1, b.term1}, {a.term2, b.term2},
                      {a.term3, b.term3}, {a.total, b.total}, {a.tf_s, b.tf_s},
                      {a.alpha_max_deg, b.alpha_max_deg}, {a.heat_load_mj_m2, b.heat_load_mj_m2},
                      {a.max_crosstrack_km, b.max_crosstrack_km}, {a.max_q_kpa, b.max_q_kpa},
                      {a.min_q_kpa, b.min_q_kpa}, {a.max_accel_g, b.max_accel_g},
                      {a.max_heat_rate_w_m2, b.max_heat_rate_w_m2},
                      {s->max_violation, c.result.summary.max_violation},
                      {s->objective, c.result.summary.objective},
                      {*s->e_pos_m, c.result.verification->e_pos_m},
                      {*s->e_speed_mps, c.result.verification->e_speed_mps}})
    EXPECT_TRUE(SameBits(x, y)) << x << " vs " << y;
  EXPECT_TRUE(s->converged);
  // The certificate and every sensitivity, under the study-file names.
  ASSERT_TRUE(c.result.certificate);
  EXPECT_EQ(s->certificate, c.result.certificate->verdict);
  ASSERT_TRUE(s->certified && s->hamiltonian_spread);
  EXPECT_EQ(*s->certified, c.result.certificate->passed);
  EXPECT_TRUE(SameBits(*s->hamiltonian_spread, c.result.certificate->hamiltonian_spread));
  const std::vector<SensitivityRecord> sens = r.Sensitivities(job);
  ASSERT_EQ(sens.size(), size_t(CaseParameter::kCount));
  for (size_t i = 0; i < sens.size(); ++i) {
    const CostSensitivity& cs = c.result.sensitivities[i];
    const StudyKeyUnit key = StudyKeyOf(cs.parameter);
    EXPECT_EQ(sens[i].parameter, key.name);
    EXPECT_TRUE(SameBits(sens[i].dj_dp, cs.dj_dp * key.si_per_unit)) << key.name;
    EXPECT_EQ(sens[i].active, cs.active) << key.name;
    EXPECT_NE(FindCaseParameter(key.name), nullptr) << key.name;  // a real study-file key
  }
  EXPECT_EQ(s->iterations, c.result.summary.iterations);
  EXPECT_EQ(s->ipopt_status, c.result.summary.ipopt_status);

  const NodeTable stored = r.Nodes(job);
  ASSERT_TRUE(c.result.certificate);  // its costates and H are stored with the nodes
  const NodeTable made =
      MakeNodeTable(c.spec.Parameters(), *c.result.trajectory, &*c.result.certificate);
  ASSERT_EQ(stored.columns, made.columns);
  ASSERT_TRUE(std::isfinite(stored.rows(3, stored.Column("hamiltonian_per_s"))));
  ASSERT_TRUE(std::isfinite(stored.rows(3, stored.Column("lambda_vx_per_mps"))));
  ASSERT_EQ(stored.rows.rows(), 25);
  for (Eigen::Index i = 0; i < made.rows.size(); ++i)
    ASSERT_TRUE(SameBits(stored.rows.data()[i], made.rows.data()[i])) << i;

  const auto p = r.NlpPoint(job);
  ASSERT_TRUE(p);
  ASSERT_EQ(p->x.size(), c.result.summary.x.size());
  EXPECT_EQ(std::memcmp(p->x.data(), c.result.summary.x.data(), sizeof(double) * p->x.size()), 0);
  // The multipliers seed warm starts: every one back to the bit.
  const auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return a.size() == b.size() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
  };
  EXPECT_TRUE(same(p->lambda, c.result.summary.lambda));
  EXPECT_TRUE(same(p->z_lo, c.result.summary.z_lo));
  EXPECT_TRUE(same(p->z_up, c.result.summary.z_up));

  // The interpolant rebuilt from the stored nodes flies the same trajectory.
  const auto tr = r.Trajectory(job);
  ASSERT_TRUE(tr);
  for (double t : {0.0, 100.0, 333.3, tr->FinalTime()})
    EXPECT_LT((tr->At(t) - c.result.trajectory->At(t)).head<3>().norm(), 1e-6) << t;

  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM sample WHERE job_id = " + std::to_string(job)),
            c.result.verification->samples->times().size());
}

// An adaptive solution keeps its mesh: the segments, the passes and each
// node's segment are stored, and the reader rebuilds the same mesh, the same
// interpolant and a seed that another case on another mesh can use.
TEST(ResultsWriter, AnAdaptiveSolutionKeepsItsMeshAndPasses) {
  CaseSpec spec;
  std::string why;
  ASSERT_TRUE(spec.Set("mesh", std::string("adaptive"), &why)) << why;
  ASSERT_TRUE(spec.Set("nodes", int64_t{41}, &why)) << why;
  ASSERT_TRUE(spec.Set("segments", int64_t{4}, &why)) << why;
  ASSERT_TRUE(spec.Set("mesh_tolerance", 1e-3, &why)) << why;
  ASSERT_TRUE(spec.IsValid(&why)) << why;
  EXPECT_NE(spec.Hash(), CaseSpec().Hash());
  CaseSolver::Options o = spec.SolverOptions();
  o.ladder = {25};
  const CaseResult r = SolveCase(o, spec.Parameters(), spec.Nodes());
  ASSERT_TRUE(r.Converged() && r.mesh_tolerance_met) << r.Report();
  ASSERT_GT(r.passes.size(), 1u);
  TempDir dir;
  const std::string path = dir.File("a.db");
  int64_t job = 0;
  {
    // A pass that started otherwise than from the one before says how
    // (schema v11; the others store NULL).
    CaseResult stored = r;
    stored.passes[1].start = "damped step from pass 0 (pass 1 ended max_iterations)";
    ResultsWriter w(path);
    job = w.AddJob(spec);
    w.MarkRunning(job);
    w.RecordResult(job, spec, stored);
  }
  const ResultsReader reader(path);
  EXPECT_EQ(reader.MeshPasses(job)[1].start, "damped step from pass 0 (pass 1 ended max_iterations)");
  EXPECT_EQ(Count(reader.db(), "SELECT count(*) FROM mesh_pass WHERE start IS NULL AND job_id = " +
                                   std::to_string(job)),
            int64_t(r.passes.size()) - 1);
  EXPECT_EQ(reader.Job(job).spec.Text("mesh"), "adaptive");
  const std::optional<Mesh> mesh = reader.SolutionMesh(job);
  ASSERT_TRUE(mesh);
  EXPECT_EQ(*mesh, r.mesh);  // breaks to the bit, degrees, zero mode
  const auto s = reader.Solution(job);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->segments, r.mesh.NumSegments());
  EXPECT_EQ(s->mesh_nodes, r.nodes);
  EXPECT_EQ(s->mesh_passes, int(r.passes.size()));
  EXPECT_TRUE(SameBits(s->mesh_max_error, r.MaxMeshError()));
  const std::vector<MeshPassRecord> passes = reader.MeshPasses(job);
  ASSERT_EQ(passes.size(), r.passes.size());
  for (size_t i = 0; i < passes.size(); ++i) {
    EXPECT_EQ(passes[i].nodes, r.passes[i].mesh.NumNodes()) << i;
    EXPECT_EQ(passes[i].iterations, r.passes[i].iterations) << i;
    EXPECT_TRUE(SameBits(passes[i].max_error, r.passes[i].max_error)) << i;
  }
  const NodeTable nodes = reader.Nodes(job);
  const int seg = nodes.Column("segment");
  ASSERT_GE(seg, 0);
  for (int k = 0; k < r.nodes; ++k) EXPECT_EQ(nodes.rows(k, seg), r.mesh.SegmentOfNode(k)) << k;
  EXPECT_EQ(Count(reader.db(), "SELECT count(*) FROM mesh_segment WHERE job_id = " + std::to_string(job)),
            r.mesh.NumSegments());
  EXPECT_EQ(Count(reader.db(), "SELECT count(*) FROM mesh_summary WHERE mesh_tolerance_met AND job_id = " +
                                   std::to_string(job)),
            1);
  const auto tr = reader.Trajectory(job);
  ASSERT_TRUE(tr);
  for (double t : {0.0, 100.0, 333.3, 600.0, tr->FinalTime()})
    EXPECT_LT((tr->At(t) - r.trajectory->At(t)).head<6>().cwiseAbs().maxCoeff(), 1e-6) << t;
  // The stored point and mesh seed a fixed two-segment case.
  const auto point = reader.NlpPoint(job);
  ASSERT_TRUE(point);
  const CaseSeed seed{spec.Parameters(), *mesh, *point};
  CaseSolver::Options two;
  two.mesh.segments = 2;
  const CaseResult warm = SolveCase(two, spec.Parameters(), 31, &seed);
  EXPECT_TRUE(warm.Converged()) << warm.Report();
  EXPECT_EQ(warm.mesh, Mesh::Uniform(2, 31, true));
}

// A stored converged solution is replaced only by a converged one of lower
// J; each attempt is closed either way, and a kept solution keeps its seed.
TEST(ResultsWriter, AStoredSolutionIsReplacedOnlyByABetterOne) {
  const auto& c = SmallSolvedCase();
  ASSERT_TRUE(c.result.Converged());
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  const int64_t job = w.AddJob(c.spec);
  const int seed_job = static_cast<int>(w.AddJob(CaseSpec()));
  auto cost = [&] { return ResultsReader(dir.File("r.db")).Solution(job)->metrics.cost_J; };
  const int a1 = w.BeginAttempt(job, seed_job, "log");
  EXPECT_TRUE(w.RecordResult(job, c.spec, c.result, seed_job, a1));
  CaseResult worse = c.result;
  worse.metrics.cost_J *= 1.01;
  const int a2 = w.BeginAttempt(job, std::nullopt, "log");
  EXPECT_FALSE(w.RecordResult(job, c.spec, worse, std::nullopt, a2));
  EXPECT_EQ(cost(), c.result.metrics.cost_J);
  CaseResult failed = c.result;
  failed.summary.status = SolveStatus::kMaxIterations;
  failed.metrics.cost_J *= 0.5;  // lower, but not converged
  const int a3 = w.BeginAttempt(job, std::nullopt, "log");
  EXPECT_FALSE(w.RecordResult(job, c.spec, failed, std::nullopt, a3));
  EXPECT_EQ(cost(), c.result.metrics.cost_J);
  const ResultsReader r(dir.File("r.db"));
  EXPECT_EQ(r.Job(job).status, JobStatus::kDone);
  EXPECT_EQ(r.Job(job).seed_job_id, seed_job);  // the kept solution's seed
  CaseResult better = c.result;
  better.metrics.cost_J *= 0.99;
  const int a4 = w.BeginAttempt(job, std::nullopt, "log");
  EXPECT_TRUE(w.RecordResult(job, c.spec, better, std::nullopt, a4));
  EXPECT_EQ(cost(), better.metrics.cost_J);
  EXPECT_FALSE(r.Job(job).seed_job_id);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM attempt WHERE job_id = " + std::to_string(job)), 4);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM attempt WHERE outcome = 'running'"), 0);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM attempt WHERE reason LIKE 'not stored:%'"), 2);
}

// Schema v6: each converged attempt's J, tf and point are kept; the
// solution's version is its kept attempt of lowest J (as of a round, too);
// a solution stored without an attempt point is entered under its attempt.
TEST(ResultsWriter, EveryConvergedAttemptKeepsItsPointAndTheSolutionNamesItsAttempt) {
  const auto& c = SmallSolvedCase();
  ASSERT_TRUE(c.result.Converged());
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  const int64_t job = w.AddJob(c.spec);
  EXPECT_FALSE(w.SolutionVersion(job));  // nothing solved yet
  AttemptStart first;
  first.round = 1;
  first.start = "planned";
  const int a1 = w.BeginAttempt(job, first, "log");
  ASSERT_TRUE(w.RecordResult(job, c.spec, c.result, std::nullopt, a1));
  EXPECT_EQ(w.SolutionVersion(job), a1);
  CaseResult worse = c.result;
  worse.metrics.cost_J *= 1.01;
  worse.summary.x *= 1.5;  // tell the points apart
  AttemptStart polish;
  polish.round = 2;
  polish.start = "polish";
  polish.seed_job_id = job;
  polish.seed_attempt = a1;
  const int a2 = w.BeginAttempt(job, polish, "log");
  EXPECT_FALSE(w.RecordResult(job, c.spec, worse, std::nullopt, a2));
  CaseResult better = c.result;
  better.metrics.cost_J *= 0.99;
  const int a3 = w.BeginAttempt(job, polish, "log");
  EXPECT_TRUE(w.RecordResult(job, c.spec, better, std::nullopt, a3));
  EXPECT_EQ(w.SolutionVersion(job), a3);
  EXPECT_EQ(w.SolutionVersion(job, 1), a1);  // as it was after round 1
  const ResultsReader r(dir.File("r.db"));
  const auto attempts = r.Attempts(job);
  ASSERT_EQ(attempts.size(), 3u);
  EXPECT_EQ(attempts[1].start, "polish");
  EXPECT_EQ(attempts[1].round, 2);
  EXPECT_EQ(attempts[1].seed_attempt, a1);
  EXPECT_TRUE(attempts[1].converged);
  EXPECT_FALSE(attempts[1].kept);
  ASSERT_TRUE(attempts[1].cost_J);
  EXPECT_EQ(*attempts[1].cost_J, worse.metrics.cost_J);
  EXPECT_TRUE(attempts[2].kept);
  // The not-kept attempt's point is its own, with its mesh.
  const auto p2 = r.AttemptPoint(job, a2);
  ASSERT_TRUE(p2);
  EXPECT_EQ(p2->point.x, worse.summary.x);
  EXPECT_EQ(p2->mesh, c.result.mesh);
  EXPECT_EQ(r.AttemptPoint(job, a1)->point.x, c.result.summary.x);
  {
    Statement v = r.db().Prepare("SELECT distinct_optima, converged_attempts, best_J, solution_J FROM case_optima");
    ASSERT_TRUE(v.Step());
    EXPECT_EQ(v.Int(0), 3);
    EXPECT_EQ(v.Int(1), 3);
    EXPECT_EQ(v.Double(2), better.metrics.cost_J);
    EXPECT_EQ(v.Double(3), better.metrics.cost_J);
  }  // (a statement left stepping would hold the reader's snapshot)

  // A solution stored without an attempt (as before schema v6).
  const int64_t other = w.AddJob(CaseSpec());
  w.RecordResult(other, CaseSpec(), c.result);
  EXPECT_EQ(w.SolutionVersion(other), 0);
  const auto p0 = r.AttemptPoint(other, 0);
  ASSERT_TRUE(p0);
  EXPECT_EQ(p0->point.x, c.result.summary.x);
  EXPECT_EQ(p0->mesh, c.result.mesh);
}

// job.optimum_check holds OptimumCheck's names, and nothing else.
TEST(ResultsWriter, OptimumCheckIsStoredUnderItsOneName) {
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  const int64_t job = w.AddJob(CaseSpec());
  for (const OptimumCheck c : {OptimumCheck::kNotPolished, OptimumCheck::kFixedPoint, OptimumCheck::kPassLimit}) {
    w.SetOptimumCheck(job, c);
    Statement q = w.db().Prepare("SELECT optimum_check FROM job WHERE job_id = ?");
    q.Bind(1, job);
    ASSERT_TRUE(q.Step());
    OptimumCheck back;
    ASSERT_TRUE(ParseOptimumCheck(q.Text(0), &back)) << q.Text(0);
    EXPECT_EQ(back, c) << q.Text(0);
  }
  EXPECT_STREQ(ToString(OptimumCheck::kFixedPoint), "fixed_point");
  OptimumCheck none;
  EXPECT_FALSE(ParseOptimumCheck("fixed point", &none));  // a damaged database's text
}

TEST(ResultsWriter, SameCaseIsOneJobAndOverlappingStudiesShareIt) {
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  CaseSpec a, b;
  std::string why;
  ASSERT_TRUE(b.Set("q_min_kpa", 23.94, &why)) << why;
  const int64_t ja = w.AddJob(a), jb = w.AddJob(b);
  EXPECT_NE(ja, jb);
  EXPECT_EQ(w.AddJob(CaseSpec()), ja);
  const int64_t s1 = w.AddStudy({"one", "", "one.toml", "text 1"});
  const int64_t s2 = w.AddStudy({"two", "", "two.toml", "text 2"});
  EXPECT_EQ(w.AddStudy({"one", "", "one.toml", "text 1"}), s1);
  w.LinkJob(s1, ja, 0);
  w.LinkJob(s2, ja, 0);
  w.LinkJob(s2, jb, 1);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM job"), 2);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM study_job"), 3);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM job WHERE q_min_kpa = 23.94"), 1);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM job WHERE heat_load_max_mj_m2 IS NULL"), 2);
}

TEST(ResultsWriter, FailedSolveIsRecordedWithItsReason) {
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  CaseSpec spec;
  std::string why;
  ASSERT_TRUE(spec.Set("nodes", int64_t{25}, &why));
  ASSERT_TRUE(spec.Set("max_iterations", int64_t{2}, &why));
  const CaseResult r = SolveCase(spec.SolverOptions(), spec.Parameters(), spec.Nodes());
  ASSERT_FALSE(r.Converged());
  const int64_t job = w.AddJob(spec);
  w.MarkRunning(job);
  w.RecordResult(job, spec, r);
  const int64_t crashed = w.AddJob(CaseSpec());
  w.MarkRunning(crashed);
  w.RecordFailure(crashed, "worker crashed: signal 11");
  Statement s = w.db().Prepare("SELECT job_id, status, failure_reason FROM failed_jobs ORDER BY job_id");
  ASSERT_TRUE(s.Step());
  EXPECT_EQ(s.Int(0), job);
  EXPECT_EQ(s.Text(1), "failed");
  EXPECT_NE(s.Text(2).find("Maximum_Iterations_Exceeded"), std::string::npos) << s.Text(2);
  ASSERT_TRUE(s.Step());
  EXPECT_EQ(s.Int(0), crashed);
  EXPECT_EQ(s.Text(2), "worker crashed: signal 11");
  EXPECT_FALSE(s.Step());
}

// Issue 32 item 3: a solve whose factorization of ours fails (planted: in
// every Ipopt call of the case, its first factorization and all later ones)
// is solved with MUMPS instead, and the solution and the attempt say so: the
// calls that fell back, the first one's reason, the factorization asked for.
TEST(ResultsWriter, AFallbackToMumpsIsRecordedInTheSolutionAndTheAttempt) {
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  CaseSpec spec;
  std::string why;
  ASSERT_TRUE(spec.Set("nodes", int64_t{30}, &why));
  ASSERT_TRUE(spec.Set("linear_solver", std::string("cavopt"), &why)) << why;
  CaseSolver::Options o = spec.SolverOptions();
  o.ipopt.kkt_planted_failure = 1;
  const CaseResult r = SolveCase(o, spec.Parameters(), spec.Nodes());
  ASSERT_TRUE(r.Converged()) << r.Report();
  ASSERT_EQ(r.stages.size(), 2u);  // the M = 25 rung and the M = 30 solve
  EXPECT_EQ(r.Fallbacks(), 2);
  EXPECT_NE(r.Report().find("fell back to MUMPS: cavopt: "), std::string::npos) << r.Report();
  const int64_t job = w.AddJob(spec);
  const int attempt = w.BeginAttempt(job, std::nullopt, "");
  w.RecordResult(job, spec, r, std::nullopt, attempt);
  const ResultsReader reader(dir.File("r.db"));
  const std::optional<SolutionRecord> sol = reader.Solution(job);
  ASSERT_TRUE(sol);
  EXPECT_EQ(sol->linear_solver, "cavopt");
  EXPECT_EQ(sol->fallbacks, 2);
  EXPECT_NE(sol->fallback_reason.find("factorization failure"), std::string::npos) << sol->fallback_reason;
  EXPECT_TRUE(sol->watchdog_reason.empty());
  const std::optional<AttemptRecord> a = reader.Attempt(job, attempt);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->outcome, AttemptOutcome::kConverged);
  EXPECT_EQ(a->linear_solver, "cavopt");
  EXPECT_EQ(a->fallbacks, 2);
  EXPECT_EQ(a->fallback_reason, sol->fallback_reason);
  ASSERT_TRUE(a->factorizations);
  EXPECT_EQ(*a->factorizations, 0);  // every one of ours failed before it counted
  // Without a failure nothing is said about a fallback, and the work is counted.
  const CaseResult clean = SolveCase(spec.SolverOptions(), spec.Parameters(), spec.Nodes());
  ASSERT_TRUE(clean.Converged());
  CaseSpec other = spec;
  ASSERT_TRUE(other.Set("k2", 2.0, &why));
  const int64_t job2 = w.AddJob(other);
  w.MarkRunning(job2);
  w.RecordResult(job2, other, clean);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM solution WHERE job_id = " + std::to_string(job2) +
                              " AND fallbacks = 0 AND fallback_reason IS NULL AND factorizations > 0"),
            1);
}

TEST(ResultsWriter, InterruptedJobsGoBackToPending) {
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  const int64_t job = w.AddJob(CaseSpec());
  w.MarkRunning(job);
  EXPECT_EQ(w.ResetInterrupted(), 1);
  EXPECT_EQ(Count(w.db(), "SELECT count(*) FROM job WHERE status = 'pending'"), 1);
  EXPECT_EQ(w.ResetInterrupted(), 0);
}

// A writer killed inside a job's transaction leaves nothing of that job.
TEST(ResultsWriter, SigkillInsideTransactionLeavesNoPartialJob) {
  const auto& c = SmallSolvedCase();
  TempDir dir;
  const std::string path = dir.File("r.db");
  int64_t first = 0, victim = 0;
  {
    ResultsWriter w(path);
    first = w.AddJob(c.spec);
    w.RecordResult(first, c.spec, c.result);
    CaseSpec other = c.spec;
    std::string why;
    other.Set("k1", 2.0, &why);
    victim = w.AddJob(other);
  }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // Child: the writer's own job transaction, killed after it has written
    // every row of the job (solution, nodes, samples, NLP point) and before
    // it commits.
    try {
      ResultsWriter w(path);
      CaseSpec other = c.spec;
      std::string why;
      other.Set("k1", 2.0, &why);
      JobEnd end;
      w.RecordJob(victim, [&] {
        w.WriteSolution(victim, other.Parameters(), c.result);
        raise(SIGKILL);
      }, end);
    } catch (...) {
    }
    _exit(1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(WTERMSIG(status), SIGKILL);

  const ResultsReader r(path);
  Statement ic = r.db().Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(ic.Step());
  EXPECT_EQ(ic.Text(0), "ok");
  const std::string v = std::to_string(victim);
  for (const char* table : {"solution", "node", "sample", "nlp_point"})
    EXPECT_EQ(Count(r.db(), std::string("SELECT count(*) FROM ") + table + " WHERE job_id = " + v), 0)
        << table;
  EXPECT_EQ(Count(r.db(), "SELECT status = 'pending' FROM job WHERE job_id = " + v), 1);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM node WHERE job_id = " + std::to_string(first)), 25);
}

// Kills a writer that is storing jobs back to back at an arbitrary moment:
// every job is there whole or not at all.
TEST(ResultsWriter, SigkillDuringBusyWritingKeepsJobsWhole) {
  const auto& c = SmallSolvedCase();
  TempDir dir;
  const std::string path = dir.File("r.db");
  { ResultsWriter w(path); }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) WriteCopiesAndExit(path, c, 1000000, true);
  {
    // Let it commit a few jobs, then kill it wherever it is.
    ResultsReader r(path);
    for (int i = 0; i < 400 && Count(r.db(), "SELECT count(*) FROM solution") < 3; ++i) usleep(20000);
    usleep(7000);
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the writer ended before it was killed";
  const ResultsReader r(path);
  Statement ic = r.db().Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(ic.Step());
  EXPECT_EQ(ic.Text(0), "ok");
  EXPECT_GE(Count(r.db(), "SELECT count(*) FROM solution"), 3);
  // No solution without all its nodes and its done status, no done job without them.
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM solution s WHERE (SELECT count(*) FROM node n"
                          " WHERE n.job_id = s.job_id) != 25"), 0);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM solution s WHERE NOT EXISTS (SELECT 1 FROM"
                          " nlp_point p WHERE p.job_id = s.job_id)"), 0);
  EXPECT_EQ(Count(r.db(), "SELECT count(DISTINCT n) FROM (SELECT count(*) AS n FROM sample"
                          " GROUP BY job_id)"), 1);  // every stored job has all its samples
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE status = 'done'"),
            Count(r.db(), "SELECT count(*) FROM solution"));
  EXPECT_LE(Count(r.db(), "SELECT count(*) FROM job WHERE status = 'running'"), 1);
}

// The acceptance check: the sqlite3 shell answers while a run is writing.
TEST(ResultsWriter, Sqlite3ShellQueriesWhileAWriterIsBusy) {
  if (std::system("command -v sqlite3 > /dev/null") != 0) GTEST_SKIP() << "no sqlite3 shell";
  const auto& c = SmallSolvedCase();
  TempDir dir;
  const std::string path = dir.File("r.db");
  { ResultsWriter w(path); }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) WriteCopiesAndExit(path, c, 100000, false);
  long last = -1;
  int answers = 0;
  for (int i = 0; i < 20; ++i) {
    FILE* f = popen(("sqlite3 " + path + " 'select count(*) from solution_summary' 2>&1").c_str(), "r");
    ASSERT_NE(f, nullptr);
    char buf[256] = {0};
    const bool got = fgets(buf, sizeof buf, f) != nullptr;
    const int rc = pclose(f);
    ASSERT_TRUE(got);
    ASSERT_EQ(rc, 0) << buf;
    const long n = std::strtol(buf, nullptr, 10);
    EXPECT_GE(n, last) << buf;
    last = n;
    ++answers;
    usleep(20000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  EXPECT_EQ(answers, 20);
  EXPECT_GT(last, 0);
}

TEST(SchemaMigrations, RefusesNewerOrForeignDatabases) {
  TempDir dir;
  {
    Database db(dir.File("newer.db"));
    db.Exec("PRAGMA user_version = " + std::to_string(LatestSchemaVersion() + 1));
  }
  EXPECT_THROW(ResultsWriter(dir.File("newer.db")), SqliteError);
  {
    Database db(dir.File("foreign.db"));
    db.Exec("CREATE TABLE t (x)");
  }
  EXPECT_THROW(ResultsWriter(dir.File("foreign.db")), SqliteError);
  EXPECT_THROW(ResultsReader(dir.File("missing.db")), SqliteError);
}

}  // namespace
}  // namespace cavopt
