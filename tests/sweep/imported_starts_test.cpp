// Issue 34, starts across transcriptions and databases: a study's cases start
// from the stored solutions of the same problems in the databases it names
// (seeds_from), and an adaptive case from its problem's solution on another
// mesh in its own database; each such solution is copied once with its
// origin, and a known optimum survives a change of factorization.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "sweep/sweep_runner.hpp"

namespace cavopt {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cavopt-imported-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A study file written into `dir` (its seeds_from resolve against it).
StudyDefinition Load(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const std::string path = (dir / (name + ".toml")).string();
  std::ofstream(path) << text;
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(LoadStudyFile(path, &s, &errors)) << (errors.empty() ? "" : errors[0].ToString());
  return s;
}

SweepRunner::Summary RunStudy(const StudyDefinition& study, const std::string& db, std::ostream* log = nullptr,
                              const std::string& worker = CAVOPT_BINARY, int workers = 2) {
  SweepRunner::Options o;
  o.worker_binary = worker;
  o.workers = workers;
  o.log = log;
  const SweepRunner::Summary s = RunSweep(o, study, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
  EXPECT_EQ(s.failed, 0);
  return s;
}

// Two q_min cases at N = 25 with the policy lines and base lines given.
std::string Study(const std::string& name, const std::string& policy, const std::string& base) {
  return "[study]\nname = \"" + name + "\"\nguess_start = false\npolish_passes = 1\n" + policy +
         "\n[base]\nnodes = 25\nk3 = 0.1\n" + base +
         "\n[[sweep]]\nkind = \"grid\"\nq_min_kpa = [11.97, 20.0]\n";
}

struct Imported {
  int64_t job_id = 0;
  std::string uid, source_file;
  int64_t source_job_id = 0;
  double source_J = 0, J = 0;
  bool converged = false;
};
// The imported starts of a database: each attempt with its imported solution.
std::vector<Imported> ImportedStartsOf(const std::string& db) {
  const ResultsReader r(db);
  Statement q = r.db().Prepare(
      "SELECT a.job_id, a.seed_import, i.source_file, i.source_job_id, i.cost_J, a.cost_J, a.converged"
      " FROM attempt a JOIN imported_point i ON i.uid = a.seed_import WHERE a.start = 'imported'"
      " ORDER BY a.job_id, a.attempt");
  std::vector<Imported> out;
  while (q.Step())
    out.push_back({q.Int(0), q.Text(1), q.Text(2), q.Int(3), q.Double(4),
                   q.IsNull(5) ? NAN : q.Double(5), !q.IsNull(6) && q.Int(6) != 0});
  return out;
}

int Count(const std::string& db, const std::string& table) {
  const ResultsReader r(db);
  Statement q = r.db().Prepare("SELECT count(*) FROM " + table);
  q.Step();
  return static_cast<int>(q.Int(0));
}

// The same two cases solved with MUMPS into a.db, then with our factorization
// and seeds_from = ["a.db"] into b.db: each case starts once from a.db's
// solution of it, finds that optimum again, and ends at or below it.
TEST(ImportedStarts, ASeedDatabasesSolutionsOfTheSameCasesAreStartsWithTheirOrigin) {
  const auto dir = TempDir("seeds");
  const std::string a = (dir / "a.db").string(), b = (dir / "b.db").string();
  RunStudy(Load(dir, "a", Study("a", "", "")), a);
  std::ostringstream log;
  const StudyDefinition sb =
      Load(dir, "b", Study("b", "seeds_from = [\"a.db\", \"missing.db\"]", "linear_solver = \"cavopt\""));
  ASSERT_EQ(sb.search.seeds_from.size(), 2u);
  EXPECT_EQ(sb.search.seeds_from[0], std::filesystem::absolute(a).lexically_normal().string());
  RunStudy(sb, b, &log);
  EXPECT_NE(log.str().find("seeds_from: " + (dir / "missing.db").string() + " does not exist"),
            std::string::npos)
      << log.str();

  const ResultsReader ra(a), rb(b);
  std::map<std::string, int64_t> a_job;  // problem hash -> a.db's job
  for (const JobRecord& j : ra.Jobs({})) a_job[j.spec.ProblemHash()] = j.job_id;
  const std::vector<Imported> imported = ImportedStartsOf(b);
  ASSERT_EQ(imported.size(), 2u);  // one per case: a.db's solution of it
  for (const Imported& i : imported) {
    const JobRecord job = rb.Job(i.job_id);
    const int64_t source = a_job.at(job.spec.ProblemHash());
    const std::optional<ImportedPoint> expected = ra.SolutionAsImport(source);
    ASSERT_TRUE(expected);
    EXPECT_EQ(i.uid, expected->uid);
    EXPECT_EQ(i.source_file, std::filesystem::absolute(a).lexically_normal().string());
    EXPECT_EQ(i.source_job_id, source);
    EXPECT_EQ(i.source_J, ra.Solution(source)->metrics.cost_J);  // copied to the bit
    // The stored point is a.db's, to the bit.
    const std::optional<ImportedPoint> copy = rb.Imported(i.uid);
    ASSERT_TRUE(copy);
    EXPECT_EQ(copy->point.x, expected->point.x);
    EXPECT_EQ(copy->point.lambda, expected->point.lambda);
    EXPECT_EQ(copy->mesh, expected->mesh);
    EXPECT_EQ(copy->spec.Hash(), ra.Job(source).spec.Hash());
    // Started at a.db's optimum, our factorization finds it again, and the
    // case ends at or below it.
    EXPECT_TRUE(i.converged);
    EXPECT_NEAR(i.J, i.source_J, 1e-8 * i.source_J);
    const auto s = rb.Solution(i.job_id);
    ASSERT_TRUE(s && s->converged);
    EXPECT_LE(s->metrics.cost_J, i.source_J * (1 + 1e-8));
    EXPECT_LE(s->max_violation, 1e-6);
    EXPECT_GE(s->metrics.min_q_kpa, job.spec.Real("q_min_kpa") - 1e-6);
  }
  // A study that starts its cases cold takes no imported start.
  const std::string c = (dir / "c.db").string();
  RunStudy(Load(dir, "c", Study("c", "seeding = \"cold\"\nseeds_from = [\"a.db\"]", "")), c);
  EXPECT_TRUE(ImportedStartsOf(c).empty());
  EXPECT_EQ(Count(c, "imported_point"), 0);
  // Run again: nothing imported twice, no start made twice.
  const int attempts = Count(b, "attempt");
  EXPECT_EQ(Count(b, "imported_point"), 2);
  RunStudy(sb, b);
  EXPECT_EQ(Count(b, "attempt"), attempts);
  EXPECT_EQ(Count(b, "imported_point"), 2);
}

// A worker killed during a run that imports (tests/sweep/fixtures/
// kill_worker.sh, from each start in turn): the killed start is made again
// and every case ends with the uninterrupted run's J, to the bit (issue 34's
// first item, for the new start kind). Without polishing, a case whose
// solution is its imported start's would lose it if a killed import were
// not made again; some trial must kill that very start.
TEST(ImportedStarts, AWorkerKilledDuringAnImportedStartChangesNoAnswer) {
  const auto dir = TempDir("kill");
  const std::string a = (dir / "a.db").string(), clean = (dir / "clean.db").string();
  RunStudy(Load(dir, "a", Study("a", "", "")), a);
  const StudyDefinition sb =
      Load(dir, "b",
           "[study]\nname = \"b\"\nguess_start = false\npolish_passes = 0\nseeds_from = [\"a.db\"]\n"
           "[base]\nnodes = 25\nk3 = 0.1\n[[sweep]]\nkind = \"grid\"\nq_min_kpa = [11.97, 20.0]\n");
  RunStudy(sb, clean);
  std::map<std::string, double> want;
  std::set<std::string> decided;  // cases whose solution is their imported start's
  {
    const ResultsReader r(clean);
    for (const JobRecord& j : r.Jobs({})) want[j.case_hash] = r.Solution(j.job_id)->metrics.cost_J;
    Statement q = r.db().Prepare(
        "SELECT j.case_hash FROM attempt a JOIN job j USING (job_id) JOIN solution s USING (job_id)"
        " WHERE a.start = 'imported' AND a.kept = 1 AND a.cost_J = s.cost_J");
    while (q.Step()) decided.insert(q.Text(0));
  }
  ASSERT_EQ(want.size(), 2u);
  ASSERT_FALSE(decided.empty()) << "no case's solution is its imported start's";
  const int starts = Count(clean, "attempt");
  setenv("CAVOPT_REAL", CAVOPT_BINARY, 1);
  // The trials run one worker and kill each start as it is launched, so
  // trial n kills start n of the queue's order and some trial kills the
  // deciding imported start. With two workers, or a kill 0.02 s in, which
  // start died depended on timing: beside another test (ctest -j2) no trial
  // killed the deciding import, in 2 of 2 CI runs and 1 of 3 paired runs.
  setenv("CAVOPT_KILL_AFTER_S", "0", 1);
  bool killed_a_deciding_import = false;
  for (int n = 1; n <= starts; ++n) {
    const auto trial = dir / ("kill" + std::to_string(n));
    std::filesystem::create_directories(trial);
    setenv("CAVOPT_KILL_COUNTER", (trial / "starts").c_str(), 1);
    setenv("CAVOPT_KILL_NTH", std::to_string(n).c_str(), 1);
    const std::string db = (trial / "r.db").string();
    RunStudy(sb, db, nullptr, std::string(CAVOPT_SWEEP_FIXTURES) + "/kill_worker.sh", 1);
    SCOPED_TRACE("killed from start " + std::to_string(n));
    const ResultsReader r(db);
    Statement q = r.db().Prepare(
        "SELECT j.case_hash, a.start FROM attempt a JOIN job j USING (job_id) WHERE a.outcome = 'crashed'");
    int crashed = 0;
    while (q.Step()) {
      ++crashed;
      killed_a_deciding_import |= q.Text(1) == "imported" && decided.count(q.Text(0));
    }
    EXPECT_LE(crashed, 1);
    for (const JobRecord& j : r.Jobs({})) {
      const double got = r.Solution(j.job_id)->metrics.cost_J;
      EXPECT_EQ(std::memcmp(&got, &want.at(j.case_hash), sizeof got), 0) << j.label << ": " << got;
    }
  }
  unsetenv("CAVOPT_KILL_COUNTER");
  EXPECT_TRUE(killed_a_deciding_import) << "no trial killed the imported start a solution came from";
}

// In one database: a global N = 25 solution of the nominal, then an
// adaptive study of the same problem from two starting meshes. Each adaptive
// case starts from the global solution (the same problem on another mesh),
// not from the other adaptive case (a case of its own run); a fixed-mesh
// study of another node count takes no start from either.
TEST(ImportedStarts, AnAdaptiveCaseStartsFromItsProblemsSolutionOnAnotherMesh) {
  const auto dir = TempDir("meshes");
  const std::string db = (dir / "r.db").string();
  RunStudy(Load(dir, "g", "[study]\nname = \"g\"\nguess_start = false\n[base]\nnodes = 25\nk3 = 0.1\n"), db);
  const ResultsReader before(db);
  ASSERT_EQ(before.Jobs({}).size(), 1u);
  const int64_t global = before.Jobs({})[0].job_id;
  const std::string global_uid = before.SolutionAsImport(global)->uid;

  RunStudy(Load(dir, "ad",
           "[study]\nname = \"ad\"\npolish_passes = 0\n[base]\nk3 = 0.1\nmesh = \"adaptive\"\n"
           "mesh_max_passes = 2\n[[sweep]]\nkind = \"list\"\n"
           "cases = [ { nodes = 81, segments = 10 }, { nodes = 60, segments = 5 } ]\n"),
      db);
  const std::vector<Imported> imported = ImportedStartsOf(db);
  ASSERT_EQ(imported.size(), 2u);
  for (const Imported& i : imported) {
    EXPECT_NE(i.job_id, global);
    EXPECT_EQ(i.uid, global_uid);
    EXPECT_EQ(i.source_job_id, global);
    EXPECT_EQ(i.source_file, std::filesystem::absolute(db).lexically_normal().string());
    EXPECT_TRUE(i.converged);
  }
  RunStudy(Load(dir, "f", "[study]\nname = \"f\"\nguess_start = false\n[base]\nnodes = 30\nk3 = 0.1\n"), db);
  EXPECT_EQ(ImportedStartsOf(db).size(), 2u);
  EXPECT_EQ(Count(db, "imported_point"), 1);
}

// A seeds_from database of an older schema stops the run before any solve,
// naming the file and the command that migrates it.
TEST(ImportedStarts, AnOldSeedDatabaseIsRefusedNamingTheFileAndTheCommand) {
  const auto dir = TempDir("old");
  std::filesystem::copy_file(std::string(CAVOPT_SWEEP_FIXTURES) + "/../../results_schema/fixtures/schema_v10.db",
                             dir / "old.db");
  const StudyDefinition s = Load(dir, "o", Study("o", "seeds_from = [\"old.db\"]", ""));
  SweepRunner::Options o;
  o.worker_binary = CAVOPT_BINARY;
  const std::string db = (dir / "r.db").string();
  try {
    RunSweep(o, s, db);
    ADD_FAILURE() << "the run took an old seed database";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("seeds_from: " + (dir / "old.db").string()), std::string::npos) << what;
    EXPECT_NE(what.find("cavopt migrate"), std::string::npos) << what;
  }
  EXPECT_EQ(Count(db, "attempt"), 0);
}

}  // namespace
}  // namespace cavopt
