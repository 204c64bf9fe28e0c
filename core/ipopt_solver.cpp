#include "core/ipopt_solver.hpp"

#include <sched.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>

#include "core/kkt_linear_solver.hpp"
#include "kkt/hsl_ma57_interface.hpp"

namespace cavopt {

namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kIpoptInf = 1e20;  // Ipopt treats |bound| >= 1e19 as infinite

double Clip(double v) { return std::clamp(v, -kIpoptInf, kIpoptInf); }

// The adapter from our Nlp to Ipopt's TNLP.
class TnlpAdapter : public Ipopt::TNLP {
 public:
  using Clock = std::chrono::steady_clock;
  TnlpAdapter(const Nlp& nlp, const StartPoint& start, bool with_duals, double max_wall_seconds,
              std::stop_token stop, ParallelFor parallel, IpoptSolver::Summary* out)
      : nlp_(nlp), start_(start), with_duals_(with_duals), stop_(std::move(stop)),
        parallel_(std::move(parallel)), out_(out) {
    nlp_.Bounds(&x_lo_, &x_up_, &g_lo_, &g_up_);
    last_iteration_end_ = Clock::now();
    if (max_wall_seconds > 0)
      deadline_ = last_iteration_end_ + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(max_wall_seconds));
  }
  bool DeadlinePassed() const { return deadline_passed_; }
  bool StopRequested() const { return stop_requested_; }

  // Called by Ipopt after every iteration; false stops it: at once when a
  // stop was requested (Options::stop), and otherwise before an iteration that
  // could end past the deadline, judged by three times the longest one so
  // far. That is a forecast, not a guarantee: one iteration
  // whose inertia correction needs ~25 factorizations can still overrun
  // (seen with twice the longest and no cap on the Hessian shift: 1.33 s on a
  // 1 s budget, N = 50).
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (stop_.stop_requested()) {
      stop_requested_ = true;
      return false;
    }
    if (!deadline_) return true;
    const Clock::time_point now = Clock::now();
    longest_iteration_ = std::max(longest_iteration_, now - last_iteration_end_);
    last_iteration_end_ = now;
    if (now + 3 * longest_iteration_ > *deadline_) deadline_passed_ = true;
    return !deadline_passed_;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.NumVariables();
    m = nlp_.NumConstraints();
    nnz_jac = nlp_.JacobianPattern().NumNonZeros();
    nnz_h = nlp_.HessianPattern().NumNonZeros();
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl,
                       Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = Clip(x_lo_(i));
      xu[i] = Clip(x_up_(i));
    }
    for (Index i = 0; i < m; ++i) {
      gl[i] = Clip(g_lo_(i));
      gu[i] = Clip(g_up_(i));
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* zl,
                          Number* zu, Index m, bool init_lambda, Number* lambda) override {
    if (init_x) std::copy(start_.x.data(), start_.x.data() + n, x);
    if (init_z) {
      if (!with_duals_) return false;
      std::copy(start_.z_lo.data(), start_.z_lo.data() + n, zl);
      std::copy(start_.z_up.data(), start_.z_up.data() + n, zu);
    }
    if (init_lambda) {
      if (!with_duals_) return false;
      std::copy(start_.lambda.data(), start_.lambda.data() + m, lambda);
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = nlp_.Cost(Map(x, n));
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    Eigen::VectorXd g;
    nlp_.CostGradient(Map(x, n), &g);
    std::copy(g.data(), g.data() + n, grad);
    return g.allFinite();
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    Eigen::VectorXd gv;
    nlp_.Constraints(Map(x, n), &gv);
    std::copy(gv.data(), gv.data() + m, g);
    return gv.allFinite();
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele, Index* rows,
                  Index* cols, Number* values) override {
    if (values == nullptr) {
      const SparsityPattern& p = nlp_.JacobianPattern();
      std::copy(p.rows.begin(), p.rows.end(), rows);
      std::copy(p.cols.begin(), p.cols.end(), cols);
      return true;
    }
    nlp_.JacobianValues(Map(x, n), values);
    return std::all_of(values, values + nele, [](double v) { return std::isfinite(v); });
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m,
              const Number* lambda, bool, Index nele, Index* rows, Index* cols,
              Number* values) override {
    if (values == nullptr) {
      const SparsityPattern& p = nlp_.HessianPattern();
      std::copy(p.rows.begin(), p.rows.end(), rows);
      std::copy(p.cols.begin(), p.cols.end(), cols);
      return true;
    }
    nlp_.HessianValues(Map(x, n), obj_factor, Map(lambda, m), values, parallel_);
    return std::all_of(values, values + nele, [](double v) { return std::isfinite(v); });
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* zl,
                         const Number* zu, Index m, const Number*, const Number* lambda,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_->x = Map(x, n);
    out_->z_lo = Map(zl, n);
    out_->z_up = Map(zu, n);
    out_->lambda = Map(lambda, m);
    out_->objective = obj;
  }

 private:
  static Eigen::VectorXd Map(const Number* p, Index n) {
    return Eigen::Map<const Eigen::VectorXd>(p, n);
  }
  const Nlp& nlp_;
  const StartPoint& start_;
  bool with_duals_;
  std::stop_token stop_;
  bool stop_requested_ = false;
  ParallelFor parallel_;  // the evaluations' threads (the factorization's)
  IpoptSolver::Summary* out_;
  Eigen::VectorXd x_lo_, x_up_, g_lo_, g_up_;
  std::optional<Clock::time_point> deadline_;
  Clock::time_point last_iteration_end_;
  Clock::duration longest_iteration_{0};
  bool deadline_passed_ = false;
};

SolveStatus FromIpopt(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded: return SolveStatus::kConverged;
    case Solved_To_Acceptable_Level: return SolveStatus::kAcceptable;
    case Infeasible_Problem_Detected: return SolveStatus::kInfeasible;
    case Maximum_Iterations_Exceeded: return SolveStatus::kMaxIterations;
    case Maximum_CpuTime_Exceeded: return SolveStatus::kMaxTime;
    case Restoration_Failed: return SolveStatus::kRestorationFailed;
    case Search_Direction_Becomes_Too_Small:
    case Diverging_Iterates:
    case Error_In_Step_Computation:
    case Feasible_Point_Found:
    case User_Requested_Stop: return SolveStatus::kNumericalFailure;
    case Invalid_Problem_Definition:
    case Invalid_Option:
    case Invalid_Number_Detected:
    case Not_Enough_Degrees_Of_Freedom: return SolveStatus::kInvalidInput;
    default: return SolveStatus::kInternalError;
  }
}

const char* IpoptName(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded: return "Solve_Succeeded";
    case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates: return "Diverging_Iterates";
    case User_Requested_Stop: return "User_Requested_Stop";
    case Feasible_Point_Found: return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Restoration_Failed: return "Restoration_Failed";
    case Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Invalid_Option: return "Invalid_Option";
    case Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Unrecoverable_Exception: return "Unrecoverable_Exception";
    case NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Insufficient_Memory: return "Insufficient_Memory";
    case Internal_Error: return "Internal_Error";
  }
  return "Unknown";
}

}  // namespace

const char* ToString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kAcceptable: return "acceptable";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kMaxTime: return "max_time";
    case SolveStatus::kWatchdog: return "watchdog";
    case SolveStatus::kAbandoned: return "abandoned";
    case SolveStatus::kRestorationFailed: return "restoration_failed";
    case SolveStatus::kNumericalFailure: return "numerical_failure";
    case SolveStatus::kInvalidInput: return "invalid_input";
    case SolveStatus::kInternalError: return "internal_error";
  }
  return "unknown";
}

bool IpoptSolver::Options::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(tolerance > 0)) return fail("tolerance: must be > 0");
  if (!(constraint_tolerance > 0)) return fail("constraint_tolerance: must be > 0");
  if (max_iterations < 0) return fail("max_iterations: must be >= 0");
  if (!(max_cpu_seconds > 0)) return fail("max_cpu_seconds: must be > 0");
  if (print_level < 0 || print_level > 12) return fail("print_level: must be in 0..12");
  if (threads < 1 || threads > 64) return fail("threads: must be in 1..64");
  if (file_print_level < 0 || file_print_level > 12)
    return fail("file_print_level: must be in 0..12");
  if (mu_strategy != "adaptive" && mu_strategy != "monotone")
    return fail("mu_strategy: must be \"adaptive\" or \"monotone\"");
  // Only what Debian's Ipopt can run: its MUMPS, and ours (HSL's and
  // Pardiso's libraries are not installed, so Ipopt would fail on them).
  if (linear_solver != "mumps" && linear_solver != kKktLinearSolver)
    return fail("linear_solver: unknown \"" + linear_solver + "\" (\"mumps\" or \"" +
                kKktLinearSolver + "\")");
  if (std::string kkt_why; !kkt.IsValid(&kkt_why)) return fail("kkt." + kkt_why);
  if (!(warm_start_bound_push > 0)) return fail("warm_start_bound_push: must be > 0");
  if (!(warm_start_mu_init > 0)) return fail("warm_start_mu_init: must be > 0");
  if (!(max_hessian_perturbation > 0)) return fail("max_hessian_perturbation: must be > 0");
  if (mumps_pivot_order < 0 || mumps_pivot_order > 7)
    return fail("mumps_pivot_order: must be in 0..7");
  if (mumps_mem_percent < 0) return fail("mumps_mem_percent: must be >= 0");
  if (kkt_planted_failure < 0) return fail("kkt_planted_failure: must be >= 0");
  if (watchdog_iterations < 0) return fail("watchdog_iterations: must be >= 0 (0 = none)");
  return true;
}

double MaxViolation(const Nlp& nlp, const Eigen::VectorXd& x) {
  Eigen::VectorXd xl, xu, gl, gu, g;
  nlp.Bounds(&xl, &xu, &gl, &gu);
  nlp.Constraints(x, &g);
  double v = 0.0;
  for (int i = 0; i < x.size(); ++i) v = std::max({v, xl(i) - x(i), x(i) - xu(i)});
  for (int i = 0; i < g.size(); ++i) v = std::max({v, gl(i) - g(i), g(i) - gu(i)});
  return v;
}

namespace {
// Every Ipopt option of a call: ours, then the caller's extra ones by name
// (an integer, a number or a text, as the value parses). False with the
// offending extra option in `why`.
bool SetIpoptOptions(const IpoptSolver::Options& options, bool with_duals, Ipopt::OptionsList& o,
                     std::string* why) {
  o.SetStringValue("sb", "yes");
  o.SetNumericValue("tol", options.tolerance);
  o.SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  o.SetIntegerValue("max_iter", options.watchdog_iterations > 0
                                    ? std::min(options.max_iterations, options.watchdog_iterations)
                                    : options.max_iterations);
  o.SetNumericValue("max_cpu_time", options.max_cpu_seconds);
  o.SetIntegerValue("print_level", options.print_level);
  if (options.linear_solver == kKktLinearSolver) {
    RegisterKktWithIpopt();
    o.SetStringValue("linear_solver", "ma57");
    o.SetStringValue("linear_system_scaling", "none");  // no MC19 behind the loader
  } else {
    o.SetStringValue("linear_solver", options.linear_solver);
  }
  o.SetStringValue("mu_strategy", options.mu_strategy);
  if (options.linear_solver == "mumps") {
    o.SetIntegerValue("mumps_pivot_order", options.mumps_pivot_order);
    o.SetIntegerValue("mumps_mem_percent", options.mumps_mem_percent);
  }
  o.SetNumericValue("max_hessian_perturbation", options.max_hessian_perturbation);
  o.SetStringValue("hessian_approximation",
                   options.exact_hessian ? "exact" : "limited-memory");
  if (with_duals) {
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", options.warm_start_bound_push);
    o.SetNumericValue("warm_start_bound_frac", options.warm_start_bound_push);
    o.SetNumericValue("warm_start_slack_bound_push", options.warm_start_bound_push);
    o.SetNumericValue("warm_start_slack_bound_frac", options.warm_start_bound_push);
    o.SetNumericValue("warm_start_mult_bound_push", options.warm_start_bound_push);
    o.SetNumericValue("mu_init", options.warm_start_mu_init);
  }
  if (!options.output_file.empty()) {
    o.SetStringValue("output_file", options.output_file);
    o.SetIntegerValue("file_print_level", options.file_print_level);
  }
  for (const auto& [name, value] : options.extra) {
    char* end = nullptr;
    const long iv = std::strtol(value.c_str(), &end, 10);
    if (!value.empty() && *end == '\0' && o.SetIntegerValue(name, static_cast<Index>(iv), true, false))
      continue;
    const double dv = std::strtod(value.c_str(), &end);
    if (!value.empty() && *end == '\0' && o.SetNumericValue(name, dv, true, false)) continue;
    if (!o.SetStringValue(name, value, true, false)) {
      *why = "invalid Ipopt option " + name + "=" + value;
      return false;
    }
  }
  return true;
}

// Iterations, infeasibilities and evaluations from Ipopt's statistics.
void ReadStatistics(Ipopt::IpoptApplication& app, IpoptSolver::Summary* summary) {
  Ipopt::SmartPtr<Ipopt::SolveStatistics> st = app.Statistics();
  if (!IsValid(st)) return;
  summary->iterations = st->IterationCount();
  Number dual_inf, constr_viol, compl_, kkt;
  st->Infeasibilities(dual_inf, constr_viol, compl_, kkt);
  summary->scaled_violation = constr_viol;
  summary->dual_infeasibility = dual_inf;
  Index obj_evals, con_evals, grad_evals, jac_evals, hess_evals;
  st->NumberOfEvaluations(obj_evals, con_evals, grad_evals, jac_evals, hess_evals);
  summary->function_evals = con_evals;
}
}  // namespace

namespace {

// Our factorization's counts in this call: the increments of its context.
void RecordKkt(const kkt::Ma57Context* context, const kkt::Ma57Counts& before,
               IpoptSolver::Summary* summary) {
  if (context == nullptr) return;
  const kkt::Ma57Counts& c = context->Counts();
  summary->analyses = c.analyses - before.analyses;
  summary->reused_analyses = c.reused_analyses - before.reused_analyses;
  summary->failed_factorizations = c.failures - before.failures;
  summary->factorizations = c.factorizations - before.factorizations;
  summary->singular_factorizations = c.singular - before.singular;
  summary->linear_solves = c.solves - before.solves;
  summary->factorization_seconds = c.factor_seconds - before.factor_seconds;
}

// Status and message from Ipopt's return code and why the adapter stopped it.
void RecordOutcome(const IpoptSolver::Options& options, Ipopt::ApplicationReturnStatus rc,
                   const TnlpAdapter& adapter, IpoptSolver::Summary* summary) {
  summary->status = FromIpopt(rc);
  summary->ipopt_status = IpoptName(rc);
  summary->message = summary->ipopt_status;
  if (rc == Ipopt::User_Requested_Stop && adapter.StopRequested()) {
    summary->status = SolveStatus::kAbandoned;
    summary->message = "User_Requested_Stop (stop requested)";
  } else if (rc == Ipopt::User_Requested_Stop && adapter.DeadlinePassed()) {
    summary->status = SolveStatus::kMaxTime;
    summary->message = "User_Requested_Stop (max_wall_seconds)";
  } else if (rc == Ipopt::Maximum_Iterations_Exceeded && options.watchdog_iterations > 0 &&
             options.watchdog_iterations < options.max_iterations) {
    summary->status = SolveStatus::kWatchdog;
    summary->watchdog_reason =
        "watchdog: " + std::to_string(options.watchdog_iterations) + " iterations passed";
    summary->message = "Maximum_Iterations_Exceeded (" + summary->watchdog_reason + ")";
  }
}

// Why a call of ours should be solved again with MUMPS, or "" if not: it
// did not converge and an entry point failed (a non-finite matrix, a lost
// handle, a planted failure), or Ipopt found no Hessian shift that gave our
// factorization the inertia it needs (Error_In_Step_Computation), or the
// solve threw.
std::string FallbackReason(const IpoptSolver::Summary& s) {
  // A budget that ended the call (iterations, the watchdog, a deadline, a
  // stop) is no factorization's failure, and a second solve would overrun it.
  if (s.Converged() || s.status == SolveStatus::kMaxIterations ||
      s.status == SolveStatus::kWatchdog || s.status == SolveStatus::kMaxTime ||
      s.status == SolveStatus::kAbandoned)
    return "";
  std::string why;
  if (s.failed_factorizations > 0)
    why = std::to_string(s.failed_factorizations) + " factorization failure(s)";
  else if (s.ipopt_status == "Error_In_Step_Computation") why = "inertia not settled";
  else if (s.status == SolveStatus::kInternalError && s.ipopt_status.empty()) why = s.message;
  if (why.empty()) return why;
  return "cavopt: " + why + " after " + std::to_string(s.iterations) + " iterations and " +
         std::to_string(s.factorizations) + " factorizations (" + s.message + ")";
}

// One Ipopt call with the linear solver options.linear_solver names.
void SolveOnce(const IpoptSolver::Options& options, const Nlp& nlp, const StartPoint& start,
               IpoptSolver::Summary* summary) {
  *summary = IpoptSolver::Summary{};
  std::string why;
  if (!options.IsValid(&why)) {
    summary->status = SolveStatus::kInvalidInput;
    summary->message = "invalid options: " + why;
    return;
  }
  if (start.x.size() != nlp.NumVariables() || !start.x.allFinite()) {
    summary->status = SolveStatus::kInvalidInput;
    summary->message = "invalid start point: wrong size or non-finite";
    return;
  }
  const bool with_duals = options.warm_start && start.HasMultipliers() &&
                          start.lambda.size() == nlp.NumConstraints() &&
                          start.z_lo.size() == nlp.NumVariables() &&
                          start.z_up.size() == nlp.NumVariables();

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  if (std::string bad; !SetIpoptOptions(options, with_duals, *app->Options(), &bad)) {
    summary->status = SolveStatus::kInvalidInput;
    summary->message = bad;
    return;
  }
  const bool ours = options.linear_solver == kKktLinearSolver;
  // No options file: Initialize() would read ./ipopt.opt (Ipopt's
  // option_file_name), so a stray file where a study runs would change every
  // solve unrecorded (measured: 263 -> 639 iterations of the cold adaptive
  // nominal with perturb_dec_fact 0.9 in it). Options come only from here.
  if (app->Initialize(std::string()) != Ipopt::Solve_Succeeded) {
    summary->status = SolveStatus::kInvalidInput;
    summary->message = "Ipopt initialization failed";
    return;
  }
  // One set of threads for this call, shared by our factorization and the
  // Hessian's node evaluations (two sets would spin against each other):
  // neither's result depends on them (kkt/subtree_partition.hpp).
  std::optional<kkt::WorkerThreads> workers;
  if (options.threads > 1) workers.emplace(options.threads - 1);
  ParallelFor parallel = [&workers](int n, const std::function<void(int, int)>& body) {
    if (!workers || n < 2) return body(0, n);
    const int chunks = workers->Helpers() + 1;
    workers->Run([&](int t) { body(static_cast<int>(static_cast<long long>(n) * t / chunks),
                                   static_cast<int>(static_cast<long long>(n) * (t + 1) / chunks)); });
  };
  // Ipopt's SmartPtr is intrusive: it takes the object from new.
  Ipopt::SmartPtr<TnlpAdapter> adapter = new TnlpAdapter(
      nlp, start, with_duals, options.max_wall_seconds, options.stop, parallel, summary);
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = Ipopt::GetRawPtr(adapter);
  summary->linear_solver = options.linear_solver;
  const auto t0 = std::chrono::steady_clock::now();
  Ipopt::ApplicationReturnStatus rc = Ipopt::Internal_Error;
  // Our factorization's state for this call, on this thread (see
  // kkt/hsl_ma57_interface.hpp); none with MUMPS. A context the caller
  // installed itself (a benchmark keeping the matrices) serves instead, with
  // its own options; this call's counts are its increments.
  std::optional<kkt::AnalysisCache> own_cache;
  std::optional<kkt::Ma57Context> kkt_context;
  kkt::Ma57Context* context = ours ? kkt::Ma57Context::Current() : nullptr;
  if (ours && context == nullptr) {
    kkt::AnalysisCache* cache = options.kkt_analysis_cache.get();
    if (cache == nullptr) cache = &own_cache.emplace();
    context = &kkt_context.emplace(options.kkt, cache);
  }
  if (context) context->PlantFailure(options.kkt_planted_failure);
  kkt::WorkerThreads* previous_workers = context ? context->Workers() : nullptr;
  if (context && workers) context->SetWorkers(&*workers);
  const kkt::Ma57Counts before = context ? context->Counts() : kkt::Ma57Counts{};
  auto finish = [&] {
    if (context && workers) context->SetWorkers(previous_workers);
    summary->solve_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    RecordKkt(context, before, summary);
  };
  try {
    rc = app->OptimizeTNLP(tnlp);
  } catch (const std::exception& e) {  // outcomes are data: nothing escapes a solve
    finish();
    summary->status = SolveStatus::kInternalError;
    summary->message = std::string("exception during the solve: ") + e.what();
    return;
  }
  finish();
  RecordOutcome(options, rc, *adapter, summary);
  ReadStatistics(*app, summary);
  if (summary->x.size() == nlp.NumVariables()) summary->max_violation = MaxViolation(nlp, summary->x);
}

}  // namespace

void IpoptSolver::Solve(const Options& options, const Nlp& nlp, const StartPoint& start,
                        Summary* summary) {
  if (options.append_output && !options.output_file.empty()) {
    // Debian's Ipopt (3.11) always truncates its output file: this call
    // writes a file of its own (closed when its application is released),
    // then appended to the log.
    Options once = options;
    once.append_output = false;
    once.output_file = options.output_file + ".call";
    Solve(once, nlp, start, summary);
    {
      std::ifstream in(once.output_file, std::ios::binary);
      std::ofstream out(options.output_file, std::ios::binary | std::ios::app);
      if (in && in.peek() != std::ifstream::traits_type::eof()) out << in.rdbuf();
    }
    std::remove(once.output_file.c_str());
    return;
  }
  SolveOnce(options, nlp, start, summary);
  if (options.linear_solver != kKktLinearSolver || !options.fallback_to_mumps) return;
  const std::string reason = FallbackReason(*summary);
  if (reason.empty()) return;
  // The same call with MUMPS from the same start; ours's counts are kept.
  Options mumps = options;
  mumps.linear_solver = "mumps";
  mumps.fallback_to_mumps = false;
  mumps.append_output = !options.output_file.empty();  // ours's log stays before it
  const Summary ours = std::move(*summary);
  Solve(mumps, nlp, start, summary);
  summary->analyses = ours.analyses;
  summary->reused_analyses = ours.reused_analyses;
  summary->failed_factorizations = ours.failed_factorizations;
  summary->factorizations = ours.factorizations;
  summary->singular_factorizations = ours.singular_factorizations;
  summary->linear_solves = ours.linear_solves;
  summary->factorization_seconds = ours.factorization_seconds;
  summary->solve_seconds += ours.solve_seconds;
  summary->fallback_reason = reason;
}

bool IpoptSolver::Summary::IsSolutionUsable() const {
  return x.size() > 0 && x.allFinite();
}

std::string IpoptSolver::Summary::Report() const {
  std::ostringstream s;
  char line[160];
  // The message may be long (a fallback's reasons appended): not clipped.
  std::snprintf(line, sizeof line, "%-22s %s", "Status", ToString(status));
  s << line << " (" << message << ")\n";
  std::snprintf(line, sizeof line, "%-22s %d\n", "Iterations", iterations);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.10e\n", "Objective", objective);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.3e (scaled %.3e)\n", "Max violation",
                max_violation, scaled_violation);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.3e\n", "Dual infeasibility", dual_infeasibility);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.3f s\n", "Solve time", solve_seconds);
  s << line;
  if (!linear_solver.empty()) {
    std::snprintf(line, sizeof line, "%-22s %s", "Linear solver", linear_solver.c_str());
    s << line;
    if (factorizations > 0) {
      std::snprintf(line, sizeof line, " (%d factorizations, %.3f s; %d singular; %d analyses)",
                    factorizations, factorization_seconds, singular_factorizations, analyses);
      s << line;
    }
    s << "\n";
  }
  if (!fallback_reason.empty()) {
    std::snprintf(line, sizeof line, "%-22s ", "Fallback to MUMPS");
    s << line << fallback_reason << "\n";
  }
  if (!watchdog_reason.empty()) {
    std::snprintf(line, sizeof line, "%-22s ", "Watchdog");
    s << line << watchdog_reason << "\n";
  }
  return s.str();
}

int SolveThreadsFor(int processes) {
  // The CPUs this process may run on (a Slurm job's or a container's cpuset,
  // not the host's), else the machine's.
  int cores = static_cast<int>(std::thread::hardware_concurrency());
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) cores = CPU_COUNT(&set);
  return std::clamp(cores / std::max(1, processes), 1, 4);
}

}  // namespace cavopt
