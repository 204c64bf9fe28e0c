#include "cli/study_commands.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "cli/blas_kernel.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/schema_migrations.hpp"
#include "results_schema/search_records.hpp"
#include "sweep/job_kind.hpp"
#include "sweep/seed_planner.hpp"
#include "sweep/study_file.hpp"
#include "sweep/slurm_submit.hpp"
#include "sweep/study_plan.hpp"
#include "sweep/study_shards.hpp"
#include "sweep/sweep_runner.hpp"
#include "sweep/trend_check.hpp"
#include "sweep/worker_job.hpp"

namespace cavopt {

namespace {

// Loads and validates; prints every error. Exit code 2 on failure.
bool Load(const std::string& path, StudyDefinition* study) {
  std::vector<StudyError> errors;
  if (LoadStudyFile(path, study, &errors)) return true;
  for (const StudyError& e : errors) std::cerr << e.ToString() << "\n";
  std::cerr << errors.size() << " error(s) in " << path << "; nothing was run or written\n";
  return false;
}

int Validate(const std::string& path) {
  StudyDefinition s;
  if (!Load(path, &s)) return 2;
  std::cout << path << ": study " << s.name << " is valid: " << s.entries.size()
            << " entries, " << s.DistinctCases().size() << " distinct cases";
  // Searches and adaptive sweeps add their cases as they run (a footprint
  // is two frontiers).
  if (!s.searches.empty())
    std::cout << ", " << s.searches.size() << " searches or adaptive sweeps (their cases come as they run)";
  std::cout << "\n";
  return 0;
}

struct PlanArgs {
  std::string study, db;
  int shards = 0;
};

int Plan(const PlanArgs& a) {
  StudyDefinition s;
  if (!Load(a.study, &s)) return 2;
  // Plan-local numbers 1..n for the study's cases; with --db, the cases
  // already solved there are marked (the plan itself does not depend on it).
  std::map<std::string, JobStatus> stored;  // case hash -> status
  try {
    if (!a.db.empty() && std::filesystem::exists(a.db)) {
      const ResultsReader r(a.db);
      for (const JobRecord& j : r.Jobs(JobSelector{{}, {}, {}, false})) stored[j.case_hash] = j.status;
    }
  } catch (const std::exception& e) {
    std::cerr << "cavopt plan: " << e.what() << "\n";
    return 2;
  }
  const JobKinds kinds;
  const StudyPlan sp = PlanStudy(
      s, kinds, [](size_t i, const StudyCase&) { return int64_t(i + 1); },
      [&](int64_t, const StudyCase& c) -> std::optional<JobStatus> {
        const auto it = stored.find(c.spec.Hash());
        if (it == stored.end()) return std::nullopt;
        return it->second;
      },
      StudyPlanOptions{});
  const SearchPolicy& policy = s.search;
  int fixed = 0, adaptive = 0;  // cases on each kind of mesh
  for (const StudyCase& c : s.DistinctCases()) (c.spec.Text("mesh") == "adaptive" ? adaptive : fixed) += 1;
  std::string extra = policy.guess_start && fixed > 0 ? "the program's guess (fixed meshes)" : "";
  for (const std::string& e : policy.extra_starts) extra += (extra.empty() ? "" : ", ") + e;
  int own = 0;  // cases whose study file asks for starts of its own
  for (const StudyCase& c : s.DistinctCases()) own += !c.cold && !c.extra_starts.empty();
  if (own > 0 && extra.empty()) extra = "their study file's extra starts (" + std::to_string(own) + " cases)";
  else if (own > 0) extra += ", and their study file's for " + std::to_string(own) + " cases";
  std::cout << "study " << s.name << ": " << s.entries.size() << " entries, " << sp.cases
            << " distinct cases, " << sp.already_done << " already solved in the database, "
            << sp.todo.size() << " to solve\n"
            << "search: round 1 from the planned seed" << (extra.empty() ? "" : " and " + extra)
            << "; up to " << policy.polish_passes << " polishing round(s)"
            << (policy.polish_optima > 1
                    ? " from each neighbour's " + std::to_string(policy.polish_optima) + " lowest optima"
                    : std::string())
            << (policy.seed_limit_path ? "; seeds over a case's heat-load limit by the limit path" : "")
            << "\n";
  // The imported starts (sweep/imported_starts.hpp): which databases, found or not.
  std::string imports = s.seeding == SeedingMode::kCold || adaptive == 0
                            ? ""
                            : "adaptive cases from other meshes in the run's database";
  for (const std::string& f : policy.seeds_from)
    imports += (imports.empty() ? "" : "; ") + std::string("every case from ") + f +
               (std::filesystem::exists(f) ? "" : " (missing: skipped)");
  std::cout << "imported starts: " << (imports.empty() ? "none" : imports) << "\n";
  const std::map<int64_t, ShardPlace> place = AssignShards(sp.jobs, a.shards);
  std::cout << "  #  seed            worker  est. start  est. end  " << (a.shards ? "shard  wave  " : "")
            << "case\n";
  std::map<int64_t, std::string> label;
  std::set<int64_t> todo;
  for (const auto& t : sp.cases_in_order) label[t.job_id] = t.spec.Label();
  for (const auto& t : sp.todo) todo.insert(t.job_id);
  for (const PlannedJob& p : sp.jobs) {
    const std::string seed = p.seed ? "#" + std::to_string(*p.seed) : "cold (guess)";
    char buf[160];
    std::snprintf(buf, sizeof buf, "%3lld  %-15s %6d  %10.1f  %8.1f  ", (long long)p.job_id,
                  seed.c_str(), p.worker + 1, p.est_start, p.est_finish);
    std::cout << buf;
    if (a.shards) {
      std::snprintf(buf, sizeof buf, "%5d  %4d  ", place.at(p.job_id).shard, place.at(p.job_id).wave);
      std::cout << buf;
    }
    std::cout << label[p.job_id] << (todo.count(p.job_id) ? "" : "  (stored)") << "\n";
  }
  if (a.shards) {
    // Per wave: its cases and the estimated work of its busiest shard (the
    // wave's length), against a perfect spread of all the work.
    std::map<int, std::map<int, double>> work;  // wave -> shard -> estimate
    std::map<int, int> count;
    double total = 0;
    for (const PlannedJob& p : sp.jobs) {
      const double c = p.est_finish - p.est_start;
      work[place.at(p.job_id).wave][place.at(p.job_id).shard] += c;
      ++count[place.at(p.job_id).wave];
      total += c;
    }
    double span = 0;
    for (const auto& [w, shards] : work) {
      double busiest = 0;
      for (const auto& [sh, c] : shards) busiest = std::max(busiest, c);
      span += busiest;
      std::printf("wave %d: %d case(s) on %zu shard(s), busiest shard %.1f units\n", w, count[w],
                  shards.size(), busiest);
    }
    std::printf("(%d shards: the first solves take %zu wave(s), %.1f units of the busiest shards"
                " against %.1f if spread evenly; polishing takes one wave more per round)\n",
                a.shards, work.size(), span, total / a.shards);
  }
  std::cout << "(first solves only; times in units of a short warm solve at N = 100, for "
            << s.search.plan_width << " workers (the study's plan_width): the plan is the same for any --workers)\n";
  return 0;
}

struct RunArgs {
  std::string study, db;
  SweepRunner::Options options;
  bool quiet = false;
  std::string shard;  // "I/N"
};

std::string SearchProgress(Database& d);

int Run(RunArgs& a) {
  StudyDefinition s;
  if (!Load(a.study, &s)) return 2;
  if (!a.shard.empty()) {
    int i = 0, n = 0;
    char tail = 0;
    if (std::sscanf(a.shard.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n) {
      std::cerr << "cavopt run: --shard: must be I/N with 1 <= I <= N (is " << a.shard << ")\n";
      return 2;
    }
    a.options.shard_index = i;
    a.options.shard_count = n;
  }
  std::string why;
  if (!a.options.IsValid(&why)) {
    std::cerr << "cavopt run: " << why << "\n";
    return 2;
  }
  a.options.log = a.quiet ? nullptr : &std::cerr;
  a.options.warnings = &std::cerr;
  a.options.live_progress = !a.quiet && isatty(2);
  try {
    const SweepRunner::Summary sum = RunSweep(a.options, s, a.db);
    if (!a.quiet) {
      std::cout << sum.Report() << "  database         " << a.db << "\n";
      if (!s.searches.empty()) std::cout << SearchProgress(ResultsReader(a.db).db());
      // Which BLAS kernels this machine's answers came from (blas_kernel.hpp).
      if (*BlasKernelName()) std::cout << "  BLAS kernels     OpenBLAS " << BlasKernelName() << "\n";
    }
    if (sum.outcome == SweepRunner::Outcome::kStoreUnavailable) return 3;
    if (sum.outcome != SweepRunner::Outcome::kFinished) return 130;
    return sum.failed > 0 ? 1 : 0;
  } catch (const SqliteError& e) {
    if (!e.IsUnavailable()) {
      std::cerr << "cavopt run: " << e.what() << "\n";
      return 2;
    }
    // Before any job ran (a full disk, a database or folder this user cannot
    // write, another program's lock): nothing was lost, and the same command
    // resumes once the cause is gone (issue 33, item 10).
    std::cerr << "cavopt run: the database " << a.db << " cannot be written now ("
              << e.Reason() << "); nothing was lost: " << e.Remedy()
              << ", then run the same command\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "cavopt run: " << e.what() << "\n";
    return 2;
  }
}

std::string Fmt1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string Fmt6(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Each design search's state (issue 36): where it stands, its answer so far
// and what it took; a frontier's brackets.
std::string SearchProgress(Database& d) {
  std::ostringstream out;
  const std::vector<SearchRecord> searches = ReadSearchRecords(d);
  if (searches.empty()) return "";
  out << "design searches:\n";
  char b[512];
  std::optional<int64_t> study;
  for (const SearchRecord& r : searches) {
    if (r.study_id != study) {
      Statement q = d.Prepare("SELECT name, file_hash FROM study WHERE study_id = ?");
      q.Bind(1, r.study_id);
      if (q.Step()) out << "  study " << q.Text(0) << " (registration " << r.study_id << ", file "
                        << q.Text(1).substr(0, 8) << "):\n";
      study = r.study_id;
    }
    std::snprintf(b, sizeof b, "  %-24s %-9s %-8s %3d evaluation(s), %3d solve(s)%s%s\n", r.name.c_str(),
                  r.kind.c_str(), r.state.c_str(), r.evaluations, r.solves,
                  r.result.empty() ? "" : ("  " + r.result).c_str(),
                  r.reason.empty() ? "" : ("  (" + r.reason + ")").c_str());
    out << b << "    " << r.definition << "\n";
    if (r.best_job_id && r.best_objective) {
      std::string x;
      for (size_t i = 0; i < r.variables.size() && i < r.best_variables.size(); ++i)
        x += (i ? ", " : "") + r.variables[i] + " = " + Fmt6(r.best_variables[i]);
      out << "    best: " << x << " (job " << *r.best_job_id << "), objective " << Fmt6(*r.best_objective) << "\n";
    }
    for (const FrontierPointRecord& f : r.frontier) {
      std::string at = f.swept_parameter.empty() ? "base" : f.swept_parameter + " = " + Fmt6(*f.swept_value);
      std::snprintf(b, sizeof b, "    %-22s %-13s feasible %s (job %s), other %s (%s), width %s\n", at.c_str(),
                    f.state.c_str(), f.feasible_value ? Fmt6(*f.feasible_value).c_str() : "-",
                    f.feasible_job_id ? std::to_string(*f.feasible_job_id).c_str() : "-",
                    f.other_value ? Fmt6(*f.other_value).c_str() : "-",
                    f.other_result.empty() ? "-" : f.other_result.c_str(),
                    f.width ? Fmt6(*f.width).c_str() : "-");
      out << b;
    }
    for (const BreakpointRecord& x : r.breakpoints) {
      std::string what;
      if (x.kind == "active_set") {
        for (const std::string& a : x.bounds_added) what += (what.empty() ? "" : ", ") + a + " starts to hold";
        for (const std::string& a : x.bounds_removed) what += (what.empty() ? "" : ", ") + a + " stops holding";
      } else if (x.kind == "feasibility") {
        what = "solved " + std::string(x.solved_end == "lo" ? "below" : "above") + ", " + x.other_result +
               (x.solved_end == "lo" ? " above" : " below");
      } else {
        what = "J jumps (different optima, or a bound not watched)";
      }
      std::snprintf(b, sizeof b, "    breakpoint %s in (%s, %s], width %s%s: %s\n", x.parameter.c_str(),
                    Fmt6(x.lo).c_str(), Fmt6(x.hi).c_str(), Fmt6(x.width).c_str(),
                    x.resolved ? "" : " (not yet resolved)", what.c_str());
      out << b;
    }
  }
  return out.str();
}

int Status(const std::string& db) {
  try {
    const ResultsReader r(db);
    Database& d = r.db();
    auto scalar = [&](const std::string& sql) {
      Statement s = d.Prepare(sql);
      s.Step();
      return s.IsNull(0) ? 0.0 : s.Double(0);
    };
    std::cout << db << " (schema version " << d.UserVersion() << ")\n";
    std::cout << "jobs: " << scalar("SELECT count(*) FROM job") << " — ";
    Statement st = d.Prepare("SELECT status, count(*) FROM job GROUP BY status ORDER BY status");
    while (st.Step()) std::cout << st.Text(0) << " " << st.Int(1) << "  ";
    std::cout << "\n";
    std::printf("solve time: %.1f s in all; attempts: %.0f (warm %.0f, cold %.0f)\n",
                scalar("SELECT sum(wall_seconds) FROM attempt"),
                scalar("SELECT count(*) FROM attempt"),
                scalar("SELECT count(*) FROM attempt WHERE seed_job_id IS NOT NULL"),
                scalar("SELECT count(*) FROM attempt WHERE seed_job_id IS NULL"));
    auto mean_iterations = [&](const char* seeded) {
      Statement st = d.Prepare(std::string("SELECT avg(iterations) FROM attempt WHERE outcome ="
                                           " 'converged' AND seed_job_id ") + seeded);
      st.Step();
      return st.IsNull(0) ? std::string("-") : Fmt1(st.Double(0));
    };
    std::printf("mean iterations of converged attempts: warm %s, cold %s\n",
                mean_iterations("IS NOT NULL").c_str(), mean_iterations("IS NULL").c_str());
    Statement studies = d.Prepare(
        "SELECT s.name, count(*), sum(j.status = 'done'), sum(j.status = 'failed'),"
        " sum(j.status IN ('pending', 'running')), s.last_run_at FROM study s"
        " JOIN study_job USING (study_id) JOIN job j USING (job_id) GROUP BY s.study_id ORDER BY s.name");
    std::cout << "studies:\n";
    while (studies.Step())
      std::printf("  %-20s %3lld cases: %3lld done, %3lld failed, %3lld to run  (last run %s)\n",
                  studies.Text(0).c_str(), (long long)studies.Int(1), (long long)studies.Int(2),
                  (long long)studies.Int(3), (long long)studies.Int(4), studies.Text(5).c_str());
    if (scalar("SELECT count(*) FROM case_optima") > 0)
      std::printf("optima: %.0f case(s) with more than one local optimum found; %.0f at a neighbour"
                  " fixed point, %.0f stopped by the pass limit\n",
                  scalar("SELECT count(*) FROM case_optima WHERE distinct_optima > 1"),
                  scalar(std::string("SELECT count(*) FROM job WHERE optimum_check = '") +
                         ToString(OptimumCheck::kFixedPoint) + "'"),
                  scalar(std::string("SELECT count(*) FROM job WHERE optimum_check = '") +
                         ToString(OptimumCheck::kPassLimit) + "'"));
    const TrendReport trends = CheckTrends(r);
    std::printf("trend checks: %d one-parameter sweep(s), %d adjacent pair(s), %zu against the"
                " expected direction%s\n",
                trends.sweeps, trends.pairs, trends.flags.size(), trends.flags.empty() ? "" : ":");
    for (const TrendFlag& f : trends.flags) std::cout << "  " << f.ToString() << "\n";
    if (!trends.sensitivities.empty()) {
      std::printf("sensitivity checks: %zu case(s), dJ/dp against the neighbours' secant; %d"
                  " disagree (other sign, or more than a factor 2)%s\n",
                  trends.sensitivities.size(), trends.SensitivityDisagreements(),
                  trends.SensitivityDisagreements() ? ":" : "");
      for (const SensitivityComparison& c : trends.sensitivities)
        if (!c.agrees) std::cout << "  " << c.ToString() << "\n";
    }
    Statement runs = d.Prepare(
        "SELECT run_id, started_at, coalesce(finished_at, '-'), outcome, jobs_done, jobs_failed"
        " FROM run ORDER BY run_id DESC LIMIT 5");
    std::cout << "recent runs:\n";
    while (runs.Step())
      std::printf("  run %lld  %s -> %s  %-11s %lld solved, %lld failed\n", (long long)runs.Int(0),
                  runs.Text(1).c_str(), runs.Text(2).c_str(), runs.Text(3).c_str(),
                  (long long)runs.Int(4), (long long)runs.Int(5));
    if (scalar("SELECT count(*) FROM sqlite_schema WHERE name = 'guidance_run'") > 0 &&
        scalar("SELECT count(*) FROM guidance_run") > 0)
      std::printf("guided flights: %.0f (%.0f impacted), largest miss %.1f m, longest re-solve %.2f s\n",
                  scalar("SELECT count(*) FROM guidance_run"),
                  scalar("SELECT sum(impacted) FROM guidance_run"),
                  scalar("SELECT max(e_pos_m) FROM guidance_run WHERE impacted"),
                  scalar("SELECT max(max_solve_s) FROM guidance_run"));
    std::cout << SearchProgress(d);
    std::cout << SlurmProgress(db);
    Statement f = d.Prepare("SELECT job_id, label, coalesce(failure_reason, status) FROM failed_jobs");
    bool header = false;
    while (f.Step()) {
      if (!header) std::cout << "failed:\n";
      header = true;
      std::printf("  job %lld [%s]: %s\n", (long long)f.Int(0), f.Text(1).c_str(), f.Text(2).c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "cavopt status: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

int Migrate(const std::string& db) {
  try {
    if (!std::filesystem::exists(db)) {
      std::cerr << "cavopt migrate: no such database: " << db << "\n";
      return 2;
    }
    int before = 0;
    {
      const Database d(db, Database::Mode::kReadOnly);
      before = d.UserVersion();
    }
    const ResultsWriter w(db);  // a writer migrates, once
    std::cout << db << ": schema version " << before << " -> " << LatestSchemaVersion() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "cavopt migrate: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

void AddStudyCommands(CLI::App& app, int* exit_code) {
  auto study = std::make_shared<std::string>();
  CLI::App* v = app.add_subcommand("validate", "Check a study file; report every error; run nothing");
  v->add_option("study", *study, "Study file (TOML)")->required();
  v->callback([study, exit_code] { *exit_code = Validate(*study); });

  auto pa = std::make_shared<PlanArgs>();
  CLI::App* p = app.add_subcommand("plan", "Print a study's jobs and who seeds whom, without solving");
  p->add_option("study", pa->study, "Study file (TOML)")->required();
  p->add_option("--db", pa->db, "Mark the cases already stored in this database");
  p->add_option("--shards", pa->shards, "Show each case's shard and wave when cut into this many shards")
      ->check(CLI::Range(1, 10000));
  p->callback([pa, exit_code] { *exit_code = Plan(*pa); });

  auto ra = std::make_shared<RunArgs>();
  CLI::App* r = app.add_subcommand(
      "run", "Solve a study's cases into a database; resumes where an earlier run stopped");
  r->add_option("study", ra->study, "Study file (TOML)")->required();
  r->add_option("--db", ra->db, "Results database (created if missing)")->required();
  r->add_option("--workers", ra->options.workers, "Worker processes")
      ->check(CLI::Range(1, 256))->capture_default_str();
  r->add_option("--job-timeout", ra->options.job_timeout_s,
                "Kill a solve after this many seconds and record it failed")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0' || !(x > 0) || x > 1e7)
              return "--job-timeout: must be a number of seconds in (0, 1e7] (is " + v + ")";
            return "";
          },
          "SECONDS"))
      ->capture_default_str();
  r->add_flag("--retry-failed", ra->options.retry_failed, "Run again the jobs an earlier run left failed");
  r->add_option("--busy-timeout", ra->options.busy_timeout_s,
                "Seconds to wait for another program's write lock on the database; then the run"
                " stops, losing nothing (exit 3)")
      ->check(CLI::Range(0.0, 3600.0))->capture_default_str();
  r->add_option("--log-dir", ra->options.log_dir, "Ipopt logs (default: <db>.logs)");
  r->add_option("--shard", ra->shard,
                "I/N: solve only shard I's share of the study's next wave, then stop (cavopt merge"
                " brings shards together; cavopt submit does it all on Slurm)");
  r->add_option("--publish", ra->options.shard_publish,
                "With --shard: when the wave is done, write what this shard added to this file (for cavopt merge)");
  r->add_flag("--quiet", ra->quiet, "No progress output");
  r->callback([ra, exit_code] { *exit_code = Run(*ra); });

  auto db = std::make_shared<std::string>();
  CLI::App* s = app.add_subcommand("status", "Summarize a results database");
  s->add_option("--db", *db, "Results database")->required();
  s->callback([db, exit_code] { *exit_code = Status(*db); });

  auto mdb = std::make_shared<std::string>();
  CLI::App* m = app.add_subcommand("migrate", "Bring a results database to this cavopt's schema version");
  m->add_option("--db", *mdb, "Results database")->required();
  m->callback([mdb, exit_code] { *exit_code = Migrate(*mdb); });

  auto w = std::make_shared<WorkerJob>();
  auto seed = std::make_shared<int64_t>(0);
  auto attempt = std::make_shared<int>(0);
  CLI::App* wk = app.add_subcommand("worker", "(internal) solve one job of a run, in its own process");
  wk->group("");  // hidden from --help
  wk->add_option("--db", w->db_path)->required();
  wk->add_option("--job", w->job_id)->required();
  wk->add_option("--seed-job", *seed);
  wk->add_option("--ipopt-log", w->ipopt_log);
  wk->add_option("--attempt", *attempt);
  wk->add_option("--busy-timeout", w->busy_timeout_s);
  wk->add_option("--threads", w->threads)->check(CLI::Range(1, 64));
  wk->add_option("--seed-perturbation", w->seed_perturbation);
  wk->add_flag("--seed-limit-path", w->seed_limit_path);
  wk->add_flag("--start-on-seed-mesh", w->start_on_seed_mesh);
  wk->add_option("--watchdog-factor", w->watchdog_factor);
  wk->add_option("--watchdog-floor", w->watchdog_floor_iterations);
  wk->callback([w, seed, attempt, exit_code] {
    if (*seed > 0) w->seed_job_id = *seed;
    if (*attempt > 0) w->attempt = *attempt;
    *exit_code = RunWorkerJob(*w);
  });
}

}  // namespace cavopt
