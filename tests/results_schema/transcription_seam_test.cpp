// The store takes any transcription's solution (issue 31): the toy problem
// of another scheme, solved by the same refine loop and finish, is recorded
// by the same writer, and its NLP point comes back as a point of its own
// scheme and layout, bit for bit; read as the CAV's, it is refused by name.
#include <gtest/gtest.h>

#include "core/case_solve_stages.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "tests/core/trapezoidal_double_integrator_problem.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::TrapezoidalDoubleIntegratorProblem;

TEST(TranscriptionSeam, AToyProblemIsStoredAndReadAsItsOwnScheme) {
  CaseSolver::Options o;
  o.mesh.kind = MeshOptions::Kind::kAdaptive;
  o.mesh.refinement.tolerance = 2e-6;  // 80 intervals: the certificate passes there
  o.refinement_rule = testing::HalveIntervals;
  const TrapezoidalDoubleIntegratorProblem problem;
  std::unique_ptr<Transcription> first = problem.Transcribe(Mesh::Uniform(4, 5, false));
  const StartPoint start{Eigen::VectorXd::Constant(first->NumVariables(), 0.5), {}, {}, {}};
  CaseResult r;
  RefinedSolve done = RefineLoop(o, problem, std::move(first), start, &r.stages, &r.passes);
  r.summary = done.summary;
  FinishSolve(o.certificate, problem, *done.kept, done.errors, &r);
  ASSERT_TRUE(r.Converged()) << r.summary.message;
  ASSERT_GT(r.passes.size(), 1u);
  ASSERT_TRUE(r.certificate && r.certificate->passed);

  testing::TempDir dir;
  const std::string db = dir.File("toy.db");
  CaseSpec spec;
  int64_t job = 0;
  {
    ResultsWriter w(db);
    job = w.AddJob(spec);
    w.MarkRunning(job);
    EXPECT_TRUE(w.RecordResult(job, spec, r));
  }
  const ResultsReader reader(db);
  const std::optional<StartPoint> back = reader.NlpPoint(job, *done.kept);
  ASSERT_TRUE(back.has_value());
  const StartPoint& want = PointOf(r.summary);
  for (const auto& [a, b] : {std::pair{&back->x, &want.x}, std::pair{&back->lambda, &want.lambda},
                             std::pair{&back->z_lo, &want.z_lo}, std::pair{&back->z_up, &want.z_up}}) {
    ASSERT_EQ(a->size(), b->size());
    for (int i = 0; i < a->size(); ++i) EXPECT_TRUE(testing::SameBits((*a)(i), (*b)(i))) << i;
  }
  EXPECT_EQ(reader.SolutionMesh(job), done.kept->mesh());
  EXPECT_EQ(reader.MeshPasses(job).size(), r.passes.size());
  // The figures every problem has are stored; the CAV's own are NULL.
  const std::optional<SolutionRecord> sol = reader.Solution(job);
  ASSERT_TRUE(sol.has_value());
  EXPECT_TRUE(sol->converged);
  EXPECT_TRUE(sol->certified);
  EXPECT_EQ(sol->metrics.cost_J, done.kept->Cost(r.summary.x));
  EXPECT_EQ(sol->metrics.tf_s, 1.0);
  EXPECT_EQ(testing::Count(reader.db(), "SELECT count(*) FROM solution WHERE heat_load_mj_m2 IS NULL"), 1);
  EXPECT_EQ(testing::Count(reader.db(), "SELECT count(*) FROM node"), 0);  // no CAV trajectory

  // As a CAV point it is refused, naming both layouts.
  try {
    reader.NlpPoint(job);
    ADD_FAILURE() << "a trapezoidal point was read as the CAV's";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a trapezoidal point of layout 1; this cavopt reads lgl"),
              std::string::npos)
        << e.what();
  }
  // As a point of the same scheme on another mesh it is refused by size.
  const auto other = problem.Transcribe(Mesh::Uniform(3, 4, false));
  EXPECT_THROW(reader.NlpPoint(job, *other), std::runtime_error);
}

}  // namespace
}  // namespace cavopt
