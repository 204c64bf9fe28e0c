// Bad input and foreign files at the command line: a clear error (exit 2),
// no signal, and nothing written (issue 18's campaign, one test per finding).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "results_schema/sqlite_db.hpp"
#include "tests/cli/cli_test_support.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::RunCavopt;
using testing::TempDir;

std::string Bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Files that are not results databases, each made in `dir`.
std::vector<std::string> ForeignFiles(const TempDir& dir, const std::string& good_db) {
  std::vector<std::string> files;
  auto add = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir.File(name), std::ios::binary) << bytes;
    files.push_back(dir.File(name));
  };
  add("text.db", "just some text\n");
  std::mt19937 gen(7);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(gen());
  add("random.db", noise);
  const std::string whole = Bytes(good_db);
  add("truncated.db", whole.substr(0, whole.size() / 3));
  {
    Database d(dir.File("foreign.db"), Database::Mode::kReadWrite);  // WAL by our own opener
    d.Exec("PRAGMA journal_mode = DELETE; CREATE TABLE t (x); INSERT INTO t VALUES (1)");
  }
  files.push_back(dir.File("foreign.db"));
  for (const int version : {-1, 99, 2}) {  // 2: older than the schema (not a real v2 file)
    const std::string name = dir.File("version" + std::to_string(version) + ".db");
    std::filesystem::copy_file(good_db, name);
    Database d(name, Database::Mode::kReadWrite);
    d.Exec("PRAGMA user_version = " + std::to_string(version));
    d.Exec("PRAGMA journal_mode = DELETE");
    files.push_back(name);
  }
  return files;
}

TEST(Hardening, ReadOnlyCommandsRefuseForeignFilesAndWriteNothing) {
  TempDir dir;
  const std::string good = dir.File("good.db");
  ASSERT_EQ(RunCavopt("solve --nodes 25 --tol 1e-6 --quiet --db " + good).rc, 0);
  for (const std::string& f : ForeignFiles(dir, good)) {
    const std::string before = Bytes(f);
    for (const std::string& cmd :
         {"status --db " + f, "export --db " + f + " --what summary -o -",
          "plan " + std::string(CAVOPT_STUDIES) + "/quick.toml --db " + f}) {
      const auto r = RunCavopt(cmd);
      EXPECT_EQ(r.rc, 2) << cmd << "\n" << r.out;
      EXPECT_EQ(r.out.find("terminate called"), std::string::npos) << cmd << "\n" << r.out;
      EXPECT_NE(r.out.find(f), std::string::npos) << "the message names the file: " << r.out;
    }
    // Not a byte of the file changes: no migration, no switch to WAL. (SQLite
    // may make its -shm and -wal side files for a file already in WAL mode.)
    EXPECT_EQ(Bytes(f), before) << f << " was changed by a read-only command";
  }
  EXPECT_FALSE(std::filesystem::exists(dir.File("foreign.db-wal")));
  // An older schema is not migrated by a reader; the message names the
  // command that does (tests/results_schema/schema_migrations_test.cpp runs it).
  const auto old = RunCavopt("status --db " + dir.File("version2.db"));
  EXPECT_NE(old.out.find("cavopt migrate --db"), std::string::npos) << old.out;
}

TEST(Hardening, SolveDbKeepsTheStoredSolutionUnlessBetterAndRecordsEveryAttempt) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  ASSERT_EQ(RunCavopt("solve --nodes 25 --tol 1e-6 --quiet --db " + db).rc, 0);
  const auto again = RunCavopt("solve --nodes 25 --tol 1e-6 --db " + db);
  EXPECT_EQ(again.rc, 0) << again.out;
  EXPECT_NE(again.out.find("keeps its stored solution"), std::string::npos) << again.out;
  const Database d(db, Database::Mode::kReadOnly);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM job"), 1);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM solution"), 1);
  EXPECT_EQ(Count(d, "SELECT status = 'done' FROM job"), 1);
  // Every attempt is a row, and job.attempts counts them.
  EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt"), 2);
  EXPECT_EQ(Count(d, "SELECT attempts FROM job"), 2);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt WHERE reason LIKE 'not stored:%'"), 1);
}

TEST(Hardening, ASolveWithoutATrajectoryStoresNullFiguresNotZeros) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  // Its first continuation rung (M = 25) stops after one iteration: no trajectory at M = 30.
  EXPECT_EQ(RunCavopt("solve --nodes 30 --max-iter 1 --quiet --db " + db).rc, 1);
  const Database d(db, Database::Mode::kReadOnly);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM solution WHERE cost_J IS NULL AND tf_s IS NULL"), 1);
  EXPECT_EQ(Count(d, "SELECT status = 'failed' FROM job"), 1);
}

TEST(Hardening, FlagsAreCheckedAgainstTheCaseTable) {
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"solve --k1 0x10", "k1: must be a number"},
      {"solve --k1 inf", "k1: must be a number"},
      {"solve --nodes 30 --area-m2 1e308", "area_m2: must lie in"},
      {"solve --tf-max-s 1e308", "tf_max_s: must lie in"},
      {"guide --nodes 1000000", "nodes: must lie in [4, 400]"},
      {"guide --mass-offset 5", "mass_offset: must lie in [-0.5, 0.5]"},
      {"frobnicate", "unknown command 'frobnicate'"},
      {"run x.toml --db x.db --job-timeout -1", "--job-timeout: must be a number of seconds"},
  };
  for (const Case& c : cases) {
    const auto r = RunCavopt(c.args);
    EXPECT_EQ(r.rc, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_LT(r.out.size(), 2000u) << c.args << " printed a wall of text";
  }
}

TEST(Hardening, ValuesAtTheEndsOfTheirRangesDoNotCrashTheSolver) {
  // Each once segfaulted in the guess at 1e308 (or 1e-300); at the physical
  // bounds they solve or fail as data (exit 0 or 1), never by a signal.
  for (const std::string v : {"--area-m2 100", "--area-m2 0.001", "--cd0 2", "--rho0-kg-m3 10",
                              "--speed-f-mps 10706.85", "--mass-kg 1", "--mass-kg 100000",
                              "--tf-max-s 100000", "--scale-height-m 50000", "--k-polar 10"}) {
    const auto r = RunCavopt("solve --nodes 30 --max-iter 30 --quiet " + v);
    EXPECT_TRUE(r.rc == 0 || r.rc == 1) << v << " rc " << r.rc << "\n" << r.out;
  }
}

TEST(Hardening, ExportRefusesWhatItCannotDoBeforeWritingAnything) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  ASSERT_EQ(RunCavopt("solve --nodes 25 --tol 1e-6 --quiet --db " + db).rc, 0);
  const std::string out = dir.File("samples.csv");
  std::ofstream(out) << "an earlier export\n";
  auto r = RunCavopt("export --db " + db + " --what samples --dt 1e-9 -o " + out);
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("rows"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("use a larger --dt"), std::string::npos) << r.out;
  EXPECT_EQ(Bytes(out), "an earlier export\n");  // left as it was
  r = RunCavopt("export --db " + db + " --what summary --where \"1; DELETE FROM job\" -o -");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--where"), std::string::npos) << r.out;
  EXPECT_EQ(Count(Database(db, Database::Mode::kReadOnly), "SELECT count(*) FROM job"), 1);
}

// issue 33, item 9: a FIFO or a device where a database or the plotting
// library belongs is refused at once (merge and migrate hung on a FIFO,
// report read /dev/zero forever). `timeout` turns a hang into exit 124.
TEST(Hardening, FifosAndDevicesAreRefusedNotReadForever) {
  TempDir dir;
  const std::string fifo = dir.File("shard.db"), db = dir.File("t.db");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ASSERT_EQ(RunCavopt("solve --nodes 25 --tol 1e-6 --quiet --db " + db).rc, 0);
  for (const std::string& args :
       {"merge " + dir.File("out.db") + " " + fifo, "migrate --db " + fifo,
        "report --db " + db + " -o " + dir.File("page.html") + " --plotting-library /dev/zero",
        "report --db " + fifo + " -o " + dir.File("page.html"), "export --db " + fifo + " -o -"}) {
    FILE* p = popen(("timeout 60 " + std::string(CAVOPT_BINARY) + " " + args + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    const int rc = pclose(p);
    EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 2) << args << "\n" << out;
    EXPECT_NE(out.find("not a regular file"), std::string::npos) << args << "\n" << out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.File("page.html")));
}

// issue 33, item 1: `-o` naming the results database (or a file of it) is
// refused, and the database is left as it was, byte for byte.
TEST(Hardening, ReportAndExportNeverWriteOverTheirDatabase) {
  TempDir dir;
  const std::string db = dir.File("t.db");
  ASSERT_EQ(RunCavopt("solve --nodes 25 --tol 1e-6 --quiet --db " + db).rc, 0);
  const std::string before = Bytes(db);
  for (const std::string& out : {db, db + "-wal", db + "-shm", db + ".lock"}) {
    for (const std::string& cmd : {"report --db " + db + " -o " + out,
                                   "export --db " + db + " --what summary -o " + out}) {
      const auto r = RunCavopt(cmd);
      EXPECT_EQ(r.rc, 2) << cmd << "\n" << r.out;
      EXPECT_NE(r.out.find("input database"), std::string::npos) << cmd << "\n" << r.out;
    }
  }
  EXPECT_EQ(Bytes(db), before);
  EXPECT_EQ(Count(Database(db, Database::Mode::kReadOnly), "SELECT count(*) FROM solution"), 1);
}

}  // namespace
}  // namespace cavopt
