#include "sweep/slurm_submit.hpp"

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "case/sha256.hpp"
#include "results_schema/database_merge.hpp"
#include "results_schema/sqlite_db.hpp"
#include "results_schema/writer_lock.hpp"
#include "sweep/sweep_runner.hpp"
#include "sweep/worker_process.hpp"

namespace cavopt {

namespace fs = std::filesystem;

namespace {

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// For the generated bash scripts: like Quote, but a value with a control
// character (a newline in a path) as bash's $'...' with escapes, so that no
// line of a script comes from a value (a line "#SBATCH ..." would).
std::string ScriptQuote(const std::string& s) {
  bool control = false;
  for (unsigned char c : s) control |= c < 0x20 || c == 0x7f;
  if (!control) return Quote(s);
  std::string out = "$'";
  for (unsigned char c : s) {
    if (c == '\\' || c == '\'') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "'";
}

struct CommandResult {
  int rc = -1;
  std::string out;
};

// Runs a command line through the shell; its standard output, and its exit
// code (127: not found).
CommandResult Shell(const std::string& command) {
  CommandResult r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) throw std::runtime_error("cannot run: " + command);
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return r;
}

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string JobName(const std::string& db_abs) { return "cavopt-" + Sha256Hex(db_abs).substr(0, 10); }

// A temporary folder on node-local disk, removed with this object.
class Scratch {
 public:
  Scratch() {
    const char* base = getenv("CAVOPT_SCRATCH");
    if (!base || !*base) base = getenv("TMPDIR");
    std::string t = std::string(base && *base ? base : "/tmp") + "/cavopt-submit-XXXXXX";
    if (!mkdtemp(t.data())) throw std::runtime_error("cannot create a scratch folder under " + t);
    path_ = t;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  std::string File(const std::string& name) const { return (fs::path(path_) / name).string(); }

 private:
  std::string path_;
};

// Copies a database file (its WAL folded in: every writer here checkpoints
// before it closes) over `to`, atomically: readers see the old or the new.
void Publish(const std::string& from, const std::string& to) {
  const std::string tmp = to + ".publish-" + std::to_string(getpid());
  fs::copy_file(from, tmp, fs::copy_options::overwrite_existing);
  fs::rename(tmp, to);
}

// The merged database copied as a file to `work`, with the results still
// in a WAL beside it (a local run killed on it, issue 33 item 8): folded in
// first, or, for a dry run that must write nothing, copied with it (SQLite
// reads a WAL without its -shm index).
void CopyWithWal(const std::string& db, const std::string& work, bool dry_run) {
  const bool wal = fs::exists(db + "-wal") && fs::file_size(db + "-wal") > 0;
  if (wal && !dry_run) Database(db).Checkpoint();
  if (!fs::exists(db)) return;
  fs::copy_file(db, work);
  if (wal && dry_run) fs::copy_file(db + "-wal", work + "-wal");
}

// The shards published in the waves' folders and not merged yet.
std::vector<std::string> UnmergedShards(const std::string& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  static const std::regex name(R"(shard-[0-9]+\.db)");
  for (const auto& wave : fs::directory_iterator(dir)) {
    if (!wave.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(wave.path()))
      if (std::regex_match(f.path().filename().string(), name)) out.push_back(f.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

int LastWave(const std::string& dir) {
  int last = 0;
  if (!fs::exists(dir)) return 0;
  static const std::regex name(R"(wave-([0-9]+))");
  std::smatch m;
  for (const auto& wave : fs::directory_iterator(dir)) {
    const std::string n = wave.path().filename().string();
    if (std::regex_match(n, m, name)) last = std::max(last, std::stoi(m[1]));
  }
  return last;
}

struct QueuedJob {
  std::string id, state, reason;
};

// The study's jobs in Slurm's queue (not counting the calling job itself).
std::vector<QueuedJob> Queue(const std::string& name, bool required) {
  const CommandResult r = Shell("squeue --noheader --name=" + Quote(name) + " --format='%i|%T|%r'");
  if (r.rc != 0) {
    if (!required) return {};
    throw std::runtime_error("squeue failed (exit " + std::to_string(r.rc) + "): " + Trim(r.out));
  }
  const char* self = getenv("SLURM_JOB_ID");
  std::vector<QueuedJob> out;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    QueuedJob q;
    std::istringstream f(line);
    std::getline(f, q.id, '|');
    std::getline(f, q.state, '|');
    std::getline(f, q.reason);
    if (self && q.id == self) continue;
    out.push_back(q);
  }
  return out;
}

// Only values of a checked format go into #SBATCH lines (Slurm reads them
// with its own syntax, not the shell's): the job name (a hash), counts, and
// partition and time (IsValid). Paths go on sbatch's command line, quoted
// for the shell (SbatchCommand).
std::string Header(const SlurmSubmit::Options& o, const std::string& name) {
  std::string h = "#!/bin/bash\n#SBATCH --job-name=" + name + "\n";
  h += "#SBATCH --cpus-per-task=" + std::to_string(o.workers_per_task) + "\n";
  if (!o.partition.empty()) h += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) h += "#SBATCH --time=" + o.time + "\n";
  return h;
}

// One array task: a copy of the merged database on node-local scratch (SQLite's
// WAL does not work over a network file system), this shard's share of the
// wave solved into it, then what it added published beside the others. A task
// that does not finish publishes nothing: its starts run again in the next wave.
std::string TaskScript(const SlurmSubmit::Options& o, const std::string& name, const std::string& wave_dir,
                       const std::string& bin, const std::string& study, const std::string& db) {
  std::ostringstream s;
  s << Header(o, name) << "set -euo pipefail\n"
    << "I=$SLURM_ARRAY_TASK_ID\n"
    << "SCRATCH=$(mktemp -d \"${CAVOPT_SCRATCH:-${TMPDIR:-/tmp}}/cavopt-shard-XXXXXX\")\n"
    << "trap 'rm -rf \"$SCRATCH\"' EXIT\n"
    << "cp " << ScriptQuote(db) << " \"$SCRATCH/shard.db\"\n"
    << "rc=0\n"
    << "# The shard's additions are published (atomically) only when its wave is done;\n"
    << "# exit 1 means some cases failed, each recorded with its reason: the shard is whole.\n"
    << ScriptQuote(bin) << " run " << ScriptQuote(study) << " --db \"$SCRATCH/shard.db\" --shard \"$I/" << o.tasks
    << "\" --workers " << o.workers_per_task << " --quiet --publish " << ScriptQuote(wave_dir)
    << "/shard-$I.db || rc=$?\n"
    << "if [ \"$rc\" -gt 1 ]; then exit \"$rc\"; fi\n";
  return s.str();
}

std::string MergeScript(const SlurmSubmit::Options& o, const std::string& name,
                        const std::string& bin, const std::string& study, const std::string& db) {
  std::ostringstream s;
  s << Header(o, name) << "set -euo pipefail\n"
    << "# Merges this wave's shards and submits the next wave (or finishes the study).\n"
    << ScriptQuote(bin) << " submit " << ScriptQuote(study) << " --db " << ScriptQuote(db) << " --tasks " << o.tasks
    << " --workers-per-task " << o.workers_per_task;
  if (!o.partition.empty()) s << " --partition " << ScriptQuote(o.partition);
  if (!o.time.empty()) s << " --time " << ScriptQuote(o.time);
  s << "\n";
  return s.str();
}

// A literal path inside a Slurm filename pattern: '%' doubled, so that only
// the pattern's own %a names the array task.
std::string SlurmLiteral(const std::string& path) {
  std::string out;
  for (char c : path) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out;
}

// The sbatch command line of one of a wave's scripts: `extra` (the array or
// the dependency) and the output file, each quoted for the shell.
std::string SbatchCommand(const std::string& extra, const std::string& output,
                          const std::string& script) {
  return "sbatch --parsable " + extra + " --output=" + Quote(output) + " " + Quote(script);
}

// Slurm's formats (sbatch(1)): partition names, comma-separated; a time
// limit as minutes, [days-]hours:minutes[:seconds], days-hours[:minutes]...
bool IsPartition(const std::string& s) {
  static const std::regex f(R"([A-Za-z0-9_.\-]+(,[A-Za-z0-9_.\-]+)*)");
  return std::regex_match(s, f);
}
bool IsTimeLimit(const std::string& s) {
  static const std::regex f(
      R"([0-9]+(:[0-9]{1,2}){0,2}|[0-9]+-[0-9]{1,2}(:[0-9]{1,2}){0,2}|UNLIMITED|INFINITE)",
      std::regex::icase);
  return std::regex_match(s, f);
}

}  // namespace

std::string SlurmFolder(const std::string& db_path) { return fs::absolute(db_path).string() + ".slurm"; }

bool SlurmSubmit::Options::IsValid(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (tasks < 1 || tasks > 10000) return fail("tasks: must be in [1, 10000]");
  if (workers_per_task < 1 || workers_per_task > 256) return fail("workers_per_task: must be in [1, 256]");
  if (!partition.empty() && !IsPartition(partition))
    return fail("partition: must be Slurm partition names (letters, digits, '_', '.', '-'),"
                " separated by commas");
  if (!time.empty() && !IsTimeLimit(time))
    return fail("time: must be Slurm's time format: minutes, minutes:seconds,"
                " hours:minutes:seconds, days-hours, days-hours:minutes or"
                " days-hours:minutes:seconds (e.g. 2:00:00)");
  return true;
}

SlurmSubmit::Summary SubmitStudy(const SlurmSubmit::Options& o, const std::string& study_path,
                                 const StudyDefinition& study, const std::string& db_path) {
  SlurmSubmit::Summary sum;
  const std::string db = fs::absolute(db_path).string();
  const std::string study_abs = fs::absolute(study_path).string();
  const std::string dir = SlurmFolder(db);
  const std::string name = JobName(db);
  const std::string bin = o.binary.empty() ? SelfExecutable() : o.binary;
  auto log = [&](const std::string& line) {
    if (o.log) *o.log << line << "\n";
  };

  // The study's jobs already queued: one that waits on a dependency that can
  // never be met (a task of its wave failed or was cancelled) is cancelled;
  // any other means the study is in the scheduler's hands.
  std::vector<QueuedJob> queued = Queue(name, !o.dry_run);
  std::vector<QueuedJob> live;
  for (const QueuedJob& q : queued) {
    if (q.state == "PENDING" && q.reason.find("DependencyNeverSatisfied") != std::string::npos) {
      if (!o.dry_run) {
        log("cancelling job " + q.id + ": it waits on a wave that did not finish");
        Shell("scancel " + Quote(q.id));
      }
      continue;
    }
    live.push_back(q);
  }
  if (!live.empty()) {
    sum.outcome = SlurmSubmit::Outcome::kAlreadyQueued;
    for (const QueuedJob& q : live) sum.queued.push_back(q.id + " " + q.state + " (" + q.reason + ")");
    return sum;
  }

  std::unique_ptr<WriterLock> lock;
  if (!o.dry_run) lock = std::make_unique<WriterLock>(db);
  const Scratch scratch;
  const std::string work = scratch.File("merged.db");
  CopyWithWal(db, work, o.dry_run);
  const std::vector<std::string> shards = UnmergedShards(dir);
  if (!shards.empty()) {
    const DatabaseMerge::Summary m = MergeShards(DatabaseMerge::Options{}, work, shards);
    sum.merged_shards = m.shards;
    log("merged " + std::to_string(m.shards) + " shard(s): " + std::to_string(m.attempts_added) + " attempt(s)");
  }

  SweepRunner::Options plan;
  plan.shard_count = o.tasks;
  plan.wave_dry_run = true;
  plan.workers = o.workers_per_task;
  plan.log_dir = scratch.File("logs");
  const SweepRunner::Summary wave = RunSweep(plan, study, work);
  sum.starts_left = wave.starts_left;
  for (size_t i = 0; i < wave.wave_starts.size(); ++i)
    if (wave.wave_starts[i] > 0) sum.shards.push_back(static_cast<int>(i) + 1);

  // Merged shards are renamed once the database that holds them is published.
  auto settle = [&] {
    Publish(work, db);
    for (const std::string& s : shards) fs::rename(s, s.substr(0, s.size() - 3) + ".merged.db");
  };
  if (wave.starts_left == 0) {
    if (o.dry_run) {  // what a submit would say, having done nothing
      sum.outcome = SlurmSubmit::Outcome::kComplete;
      return sum;
    }
    // The study is complete: its run's conclusion (each case's polishing
    // verdict) is written by a run that finds nothing left to do.
    SweepRunner::Options finish;
    finish.log_dir = scratch.File("logs");
    RunSweep(finish, study, work);
    settle();
    sum.outcome = SlurmSubmit::Outcome::kComplete;
    return sum;
  }
  if (sum.shards.empty())
    throw std::runtime_error("the study's " + std::to_string(wave.starts_left) +
                             " remaining start(s) wait on one another; nothing can be submitted");

  sum.wave = LastWave(dir) + 1;
  const std::string wave_dir = dir + "/wave-" + std::to_string(sum.wave);
  const std::string task = TaskScript(o, name, wave_dir, bin, study_abs, db);
  const std::string merge = MergeScript(o, name, bin, study_abs, db);
  std::string array;
  for (int s : sum.shards) array += (array.empty() ? "" : ",") + std::to_string(s);
  const std::string task_out = SlurmLiteral(wave_dir) + "/task-%a.out";
  const std::string merge_out = SlurmLiteral(wave_dir) + "/merge.out";
  if (o.dry_run) {
    sum.outcome = SlurmSubmit::Outcome::kDryRun;
    log("# " + SbatchCommand("--array=" + array, task_out, wave_dir + "/task.sbatch") + "\n" + task);
    log("# " + SbatchCommand("--dependency=afterok:<the array's job id>", merge_out,
                             wave_dir + "/merge.sbatch") + "\n" + merge);
    return sum;
  }
  settle();
  fs::create_directories(wave_dir);
  auto write = [](const std::string& path, const std::string& text) {
    std::ofstream f(path);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + path);
  };
  write(wave_dir + "/task.sbatch", task);
  write(wave_dir + "/merge.sbatch", merge);
  const CommandResult a = Shell(SbatchCommand("--array=" + array, task_out, wave_dir + "/task.sbatch"));
  if (a.rc != 0) throw std::runtime_error("sbatch of " + wave_dir + "/task.sbatch failed: " + Trim(a.out));
  sum.array_job = Trim(a.out).substr(0, Trim(a.out).find(';'));
  const CommandResult m = Shell(SbatchCommand("--dependency=afterok:" + sum.array_job, merge_out,
                                              wave_dir + "/merge.sbatch"));
  if (m.rc != 0) {
    Shell("scancel " + Quote(sum.array_job));
    throw std::runtime_error("sbatch of " + wave_dir + "/merge.sbatch failed (its array was cancelled): " +
                             Trim(m.out));
  }
  sum.merge_job = Trim(m.out).substr(0, Trim(m.out).find(';'));
  sum.outcome = SlurmSubmit::Outcome::kSubmitted;
  return sum;
}

std::string SlurmSubmit::Summary::Report() const {
  std::ostringstream s;
  switch (outcome) {
    case SlurmSubmit::Outcome::kAlreadyQueued:
      s << "The study is in Slurm's queue already; nothing submitted:\n";
      for (const std::string& q : queued) s << "  " << q << "\n";
      break;
    case SlurmSubmit::Outcome::kComplete:
      s << "The study is complete" << (merged_shards ? " (" + std::to_string(merged_shards) + " shard(s) merged)" : "")
        << ": nothing to submit\n";
      break;
    case SlurmSubmit::Outcome::kDryRun:
    case SlurmSubmit::Outcome::kSubmitted: {
      std::string list;
      for (int t : shards) list += (list.empty() ? "" : ",") + std::to_string(t);
      s << (outcome == SlurmSubmit::Outcome::kDryRun ? "Would submit wave " : "Submitted wave ") << wave
        << ": array tasks " << list << " (" << starts_left << " start(s) of the study left)";
      if (outcome == SlurmSubmit::Outcome::kSubmitted)
        s << ", array job " << array_job << ", merge job " << merge_job;
      s << "\n";
      break;
    }
  }
  return s.str();
}

std::string SlurmProgress(const std::string& db_path) {
  const std::string dir = SlurmFolder(db_path);
  if (!fs::exists(dir)) return "";
  std::ostringstream s;
  const int last = LastWave(dir);
  s << "cluster: " << last << " wave(s) submitted (" << dir << ")\n";
  for (int w = 1; w <= last; ++w) {
    const std::string wd = dir + "/wave-" + std::to_string(w);
    int published = 0, merged = 0;
    if (fs::exists(wd))
      for (const auto& f : fs::directory_iterator(wd)) {
        const std::string n = f.path().filename().string();
        if (n.ends_with(".merged.db")) ++merged;
        else if (n.starts_with("shard-") && n.ends_with(".db")) ++published;
      }
    s << "  wave " << w << ": " << merged << " shard(s) merged, " << published << " waiting to be merged\n";
  }
  const std::vector<QueuedJob> q = Queue(JobName(fs::absolute(db_path).string()), false);
  if (q.empty()) s << "  in Slurm's queue: none\n";
  for (const QueuedJob& j : q) s << "  in Slurm's queue: job " << j.id << " " << j.state << " (" << j.reason << ")\n";
  return s.str();
}

}  // namespace cavopt
