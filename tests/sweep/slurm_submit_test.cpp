// `cavopt submit`'s generated scripts (issue 33, item 7): a path with a
// newline, spaces, quotes or '%' reaches the programs as one argument and
// runs no injected command; only checked formats go into #SBATCH lines; a
// partition or time limit not in Slurm's format is refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "sweep/slurm_submit.hpp"

namespace cavopt {
namespace {

namespace fs = std::filesystem;

const std::string kStudy = std::string(CAVOPT_SWEEP_FIXTURES) + "/small_n30.toml";

struct Folder {
  fs::path path = fs::temp_directory_path() / ("cavopt-submit-test-" + std::to_string(getpid()));
  Folder() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
};

void WriteExecutable(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  fs::permissions(p, fs::perms::owner_all);
}

// The arguments a stub recorded, NUL-separated.
std::vector<std::string> Args(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  std::vector<std::string> out;
  for (std::string a; std::getline(f, a, '\0');) out.push_back(a);
  return out;
}

// The dry run prints each script after its sbatch command line ("# sbatch
// ..."): the script from its "#!/bin/bash" up to the next command line, and
// the command line itself (which may span lines: a path holds newlines).
std::string Script(const std::string& log, size_t marker) {
  const size_t begin = log.find("#!/bin/bash\n", marker);
  const size_t end = log.find("\n# sbatch --parsable", begin);
  return log.substr(begin, end == std::string::npos ? std::string::npos : end - begin + 1);
}
std::string CommandLine(const std::string& log, size_t marker) {
  return log.substr(marker + 2, log.find("\n#!/bin/bash\n", marker) - marker - 2);
}

TEST(SlurmSubmit, PathsReachTheProgramsWholeAndRunNothingElse) {
  const Folder f;
  const fs::path hostile = f.path / "a b'c\n#SBATCH --wrap=touch PWNED\n$(touch PWNED) 100%a";
  fs::create_directories(hostile);
  const std::string db = (hostile / "r.db").string();
  const fs::path stub = f.path / "stub.sh";
  WriteExecutable(stub, "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\0' \"$a\"; done > \"$ARGS_FILE\"\n");

  StudyDefinition study;
  std::vector<StudyError> errors;
  ASSERT_TRUE(LoadStudyFile(kStudy, &study, &errors));
  SlurmSubmit::Options o;
  o.tasks = 2;
  o.dry_run = true;
  o.binary = stub.string();
  o.partition = "debug";
  o.time = "1:00:00";
  std::ostringstream log;
  o.log = &log;
  const SlurmSubmit::Summary sum = SubmitStudy(o, kStudy, study, db);
  ASSERT_EQ(sum.outcome, SlurmSubmit::Outcome::kDryRun) << log.str();
  const std::string text = log.str();

  const size_t task_at = text.find("# sbatch --parsable --array=");
  const size_t merge_at = text.find("# sbatch --parsable --dependency=");
  ASSERT_NE(task_at, std::string::npos) << text;
  ASSERT_NE(merge_at, std::string::npos) << text;
  const std::string task = Script(text, task_at), merge = Script(text, merge_at);

  // Only checked values in the scripts' #SBATCH lines (Slurm reads every
  // line that starts so, whatever the shell makes of it).
  const std::regex directive(R"(#SBATCH --(job-name|cpus-per-task|partition|time)=[A-Za-z0-9_.:,\-]+)");
  for (const std::string& script : {task, merge}) {
    std::istringstream lines(script);
    int directives = 0;
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("#SBATCH", 0) == 0) {
        ++directives;
        EXPECT_TRUE(std::regex_match(line, directive)) << line;
      }
    EXPECT_EQ(directives, 4) << script;
  }

  // The task script, run as Slurm would run task 1: the stub gets each path whole.
  WriteExecutable(f.path / "task.sh", task);
  std::ofstream(db) << "";
  const std::string run = "cd " + f.path.string() + " && SLURM_ARRAY_TASK_ID=1 CAVOPT_SCRATCH=" +
                          f.path.string() + " ARGS_FILE=" + (f.path / "task.args").string() +
                          " bash task.sh";
  ASSERT_EQ(std::system(run.c_str()), 0);
  const std::vector<std::string> a = Args(f.path / "task.args");
  const std::string wave_dir = fs::absolute(db).string() + ".slurm/wave-1";
  ASSERT_EQ(a.size(), 11u);
  EXPECT_EQ(a[0], "run");
  EXPECT_EQ(a[1], fs::absolute(kStudy).string());
  EXPECT_EQ(a[2], "--db");
  EXPECT_EQ(a[4], "--shard");
  EXPECT_EQ(a[5], "1/2");
  EXPECT_EQ(a[9], "--publish");
  EXPECT_EQ(a[10], wave_dir + "/shard-1.db");

  // The merge script passes the database and study whole too.
  WriteExecutable(f.path / "merge.sh", merge);
  ASSERT_EQ(std::system(("cd " + f.path.string() + " && ARGS_FILE=" + (f.path / "merge.args").string() +
                         " bash merge.sh").c_str()), 0);
  const std::vector<std::string> m = Args(f.path / "merge.args");
  ASSERT_GE(m.size(), 4u);
  EXPECT_EQ(m[1], fs::absolute(kStudy).string());
  EXPECT_EQ(m[3], fs::absolute(db).string());

  // sbatch's own command line: the output path whole, its '%' doubled.
  const fs::path bin = f.path / "bin";
  fs::create_directories(bin);
  WriteExecutable(bin / "sbatch", "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\0' \"$a\"; done > \"$ARGS_FILE\"\n");
  const std::string command = CommandLine(text, task_at);
  const std::string sb = "cd " + f.path.string() + " && PATH=" + bin.string() + ":$PATH ARGS_FILE=" +
                         (f.path / "sbatch.args").string() + " sh -c \"$CMD\"";
  ASSERT_EQ(::setenv("CMD", command.c_str(), 1), 0);
  ASSERT_EQ(std::system(sb.c_str()), 0);
  const std::vector<std::string> s = Args(f.path / "sbatch.args");
  ASSERT_EQ(s.size(), 4u);
  std::string literal = wave_dir;
  literal = std::regex_replace(literal, std::regex("%"), "%%");
  EXPECT_EQ(s[2], "--output=" + literal + "/task-%a.out");
  EXPECT_EQ(s[3], wave_dir + "/task.sbatch");

  // Nothing injected ran anywhere.
  for (const auto& e : fs::recursive_directory_iterator(f.path))
    EXPECT_NE(e.path().filename(), "PWNED") << e.path();
}

TEST(SlurmSubmit, PartitionAndTimeMustBeInSlurmsFormat) {
  SlurmSubmit::Options o;
  std::string why;
  for (const char* t : {"abc", "-1", "1;id", "1:00\t", "1:00:00:00", "1 -1", "2:0o"}) {
    o.time = t;
    EXPECT_FALSE(o.IsValid(&why)) << t;
    EXPECT_NE(why.find("time"), std::string::npos) << why;
  }
  for (const char* t : {"30", "30:00", "2:00:00", "1-12", "1-12:30", "1-12:30:00", "UNLIMITED"}) {
    o.time = t;
    EXPECT_TRUE(o.IsValid(&why)) << t << ": " << why;
  }
  o.time.clear();
  for (const char* p : {"a b", "a\tb", "a;b", "a'b", "gpu,", "$(id)"}) {
    o.partition = p;
    EXPECT_FALSE(o.IsValid(&why)) << p;
    EXPECT_NE(why.find("partition"), std::string::npos) << why;
  }
  for (const char* p : {"debug", "gpu,cpu", "long_q.1-x"}) {
    o.partition = p;
    EXPECT_TRUE(o.IsValid(&why)) << p << ": " << why;
  }
}

}  // namespace
}  // namespace cavopt
