#include "results_schema/search_records.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace cavopt {

namespace {

// Numbers as a JSON array (NaN as null), and back.
std::string Json(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return a.dump();
}
std::string Json(const std::vector<std::string>& v) { return nlohmann::json(v).dump(); }
std::vector<double> Numbers(const std::string& text) {
  std::vector<double> v;
  if (text.empty()) return v;
  for (const nlohmann::json& x : nlohmann::json::parse(text)) v.push_back(x.is_number() ? x.get<double>() : NAN);
  return v;
}
std::vector<std::string> Texts(const std::string& text) {
  return text.empty() ? std::vector<std::string>{} : nlohmann::json::parse(text).get<std::vector<std::string>>();
}

Statement& BindOptional(Statement& s, int i, const std::optional<int64_t>& v) {
  return v ? s.Bind(i, *v) : s.BindNull(i);
}
Statement& BindText(Statement& s, int i, const std::string& v) {
  return v.empty() ? s.BindNull(i) : s.Bind(i, v);
}
std::optional<int64_t> OptionalInt(const Statement& s, int i) {
  if (s.IsNull(i)) return std::nullopt;
  return s.Int(i);
}

void WriteSteps(Database& db, const SearchRecord& r) {
  Statement s = db.Prepare(
      "INSERT INTO design_search_step (study_id, name, step, evaluation, frontier_position, job_id,"
      " result, feasible, objective, variables, constraint_values, gradient, active)"
      " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)");
  for (const SearchStepRecord& p : r.steps) {
    s.Reset();
    s.Bind(1, r.study_id).Bind(2, r.name).Bind(3, p.step).Bind(4, p.evaluation);
    if (p.frontier_position) s.Bind(5, *p.frontier_position);
    else s.BindNull(5);
    BindOptional(s, 6, p.job_id);
    s.Bind(7, p.result).Bind(8, p.feasible ? 1 : 0).Bind(9, p.objective).Bind(10, Json(p.variables));
    if (p.constraint_values.empty()) s.BindNull(11);
    else s.Bind(11, Json(p.constraint_values));
    if (p.gradient.empty()) s.BindNull(12);
    else s.Bind(12, Json(p.gradient));
    if (r.kind == "adaptive") s.Bind(13, Json(p.active));
    else s.BindNull(13);
    s.Run();
  }
}

void WriteFrontier(Database& db, const SearchRecord& r) {
  Statement s = db.Prepare(
      "INSERT INTO design_frontier_point (study_id, name, position, swept_parameter, swept_value,"
      " searched_parameter, state, feasible_value, feasible_job_id, other_value, other_job_id,"
      " other_result, width, evaluations) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  for (const FrontierPointRecord& f : r.frontier) {
    s.Reset();
    s.Bind(1, r.study_id).Bind(2, r.name).Bind(3, f.position);
    BindText(s, 4, f.swept_parameter).Bind(5, f.swept_value).Bind(6, f.searched_parameter);
    s.Bind(7, f.state).Bind(8, f.feasible_value);
    BindOptional(s, 9, f.feasible_job_id).Bind(10, f.other_value);
    BindOptional(s, 11, f.other_job_id);
    BindText(s, 12, f.other_result).Bind(13, f.width).Bind(14, f.evaluations);
    s.Run();
  }
}

void WriteBreakpoints(Database& db, const SearchRecord& r) {
  Statement s = db.Prepare(
      "INSERT INTO design_breakpoint (study_id, name, position, parameter, kind, lo, hi, lo_job_id,"
      " hi_job_id, width, resolved, bounds_added, bounds_removed, solved_end, other_result)"
      " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  for (const BreakpointRecord& b : r.breakpoints) {
    s.Reset();
    s.Bind(1, r.study_id).Bind(2, r.name).Bind(3, b.position).Bind(4, b.parameter).Bind(5, b.kind);
    s.Bind(6, b.lo).Bind(7, b.hi);
    BindOptional(s, 8, b.lo_job_id);
    BindOptional(s, 9, b.hi_job_id).Bind(10, b.width).Bind(11, b.resolved ? 1 : 0);
    const bool active_set = b.kind == "active_set";
    if (active_set) s.Bind(12, Json(b.bounds_added)).Bind(13, Json(b.bounds_removed));
    else s.BindNull(12).BindNull(13);
    BindText(s, 14, b.solved_end);
    BindText(s, 15, b.other_result).Run();
  }
}

void ReadBreakpoints(Database& db, SearchRecord* out) {
  Statement b = db.Prepare(
      "SELECT position, parameter, kind, lo, hi, lo_job_id, hi_job_id, width, resolved,"
      " coalesce(bounds_added, ''), coalesce(bounds_removed, ''), coalesce(solved_end, ''),"
      " coalesce(other_result, '') FROM design_breakpoint WHERE study_id = ? AND name = ? ORDER BY position");
  b.Bind(1, out->study_id).Bind(2, out->name);
  while (b.Step()) {
    BreakpointRecord x;
    x.position = static_cast<int>(b.Int(0));
    x.parameter = b.Text(1);
    x.kind = b.Text(2);
    x.lo = b.Double(3);
    x.hi = b.Double(4);
    x.lo_job_id = OptionalInt(b, 5);
    x.hi_job_id = OptionalInt(b, 6);
    x.width = b.Double(7);
    x.resolved = b.Int(8) != 0;
    x.bounds_added = Texts(b.Text(9));
    x.bounds_removed = Texts(b.Text(10));
    x.solved_end = b.Text(11);
    x.other_result = b.Text(12);
    out->breakpoints.push_back(std::move(x));
  }
}

// A search's steps, in order.
void ReadSteps(Database& db, SearchRecord* out) {
  SearchRecord& r = *out;
  const std::string active = db.UserVersion() >= 20 ? "coalesce(active, '')" : "''";
  Statement p = db.Prepare(
      "SELECT step, evaluation, frontier_position, job_id, result, feasible, objective, variables,"
      " coalesce(constraint_values, ''), coalesce(gradient, ''), " + active + " FROM design_search_step"
      " WHERE study_id = ? AND name = ? ORDER BY step");
  p.Bind(1, r.study_id).Bind(2, r.name);
  while (p.Step()) {
    SearchStepRecord x;
    x.step = static_cast<int>(p.Int(0));
    x.evaluation = static_cast<int>(p.Int(1));
    if (!p.IsNull(2)) x.frontier_position = static_cast<int>(p.Int(2));
    x.job_id = OptionalInt(p, 3);
    x.result = p.Text(4);
    x.feasible = p.Int(5) != 0;
    x.objective = p.OptionalDouble(6);
    x.variables = Numbers(p.Text(7));
    x.constraint_values = Numbers(p.Text(8));
    x.gradient = Numbers(p.Text(9));
    x.active = Texts(p.Text(10));
    r.steps.push_back(std::move(x));
  }
}

// A frontier's points, in order.
void ReadFrontier(Database& db, SearchRecord* out) {
  SearchRecord& r = *out;
  Statement f = db.Prepare(
      "SELECT position, coalesce(swept_parameter, ''), swept_value, searched_parameter, state,"
      " feasible_value, feasible_job_id, other_value, other_job_id, coalesce(other_result, ''),"
      " width, evaluations FROM design_frontier_point WHERE study_id = ? AND name = ? ORDER BY position");
  f.Bind(1, r.study_id).Bind(2, r.name);
  while (f.Step()) {
    FrontierPointRecord x;
    x.position = static_cast<int>(f.Int(0));
    x.swept_parameter = f.Text(1);
    x.swept_value = f.OptionalDouble(2);
    x.searched_parameter = f.Text(3);
    x.state = f.Text(4);
    x.feasible_value = f.OptionalDouble(5);
    x.feasible_job_id = OptionalInt(f, 6);
    x.other_value = f.OptionalDouble(7);
    x.other_job_id = OptionalInt(f, 8);
    x.other_result = f.Text(9);
    x.width = f.OptionalDouble(10);
    x.evaluations = static_cast<int>(f.Int(11));
    r.frontier.push_back(std::move(x));
  }
}

}  // namespace

void WriteSearchRecord(Database& db, const SearchRecord& r) {
  Transaction t(db);
  for (const char* table : {"design_search_step", "design_frontier_point", "design_breakpoint", "design_search"})
    db.Prepare(std::string("DELETE FROM ") + table + " WHERE study_id = ? AND name = ?")
        .Bind(1, r.study_id).Bind(2, r.name).Run();
  Statement s = db.Prepare(
      "INSERT INTO design_search (study_id, name, kind, definition, algorithm, variables,"
      " constraints, state, result, reason, evaluations, solves, best_job_id, best_objective,"
      " best_variables, updated_at) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  s.Bind(1, r.study_id).Bind(2, r.name).Bind(3, r.kind).Bind(4, r.definition);
  BindText(s, 5, r.algorithm).Bind(6, Json(r.variables)).Bind(7, Json(r.constraints));
  s.Bind(8, r.state);
  BindText(s, 9, r.result);
  BindText(s, 10, r.reason).Bind(11, r.evaluations).Bind(12, r.solves);
  BindOptional(s, 13, r.best_job_id).Bind(14, r.best_objective);
  if (r.best_variables.empty()) s.BindNull(15);
  else s.Bind(15, Json(r.best_variables));
  s.Bind(16, UtcNow()).Run();
  WriteSteps(db, r);
  WriteFrontier(db, r);
  WriteBreakpoints(db, r);
  t.Commit();
}

std::vector<SearchRecord> ReadSearchRecords(Database& db, std::optional<int64_t> study_id) {
  std::vector<SearchRecord> out;
  if (db.UserVersion() < 18) return out;
  Statement s = db.Prepare(
      "SELECT study_id, name, kind, definition, coalesce(algorithm, ''), variables, constraints,"
      " state, coalesce(result, ''), coalesce(reason, ''), evaluations, solves, best_job_id,"
      " best_objective, coalesce(best_variables, '') FROM design_search"
      " WHERE ?1 IS NULL OR study_id = ?1 ORDER BY study_id, name");
  if (study_id) s.Bind(1, *study_id);
  else s.BindNull(1);
  while (s.Step()) {
    SearchRecord r;
    r.study_id = s.Int(0);
    r.name = s.Text(1);
    r.kind = s.Text(2);
    r.definition = s.Text(3);
    r.algorithm = s.Text(4);
    r.variables = Texts(s.Text(5));
    r.constraints = Texts(s.Text(6));
    r.state = s.Text(7);
    r.result = s.Text(8);
    r.reason = s.Text(9);
    r.evaluations = static_cast<int>(s.Int(10));
    r.solves = static_cast<int>(s.Int(11));
    r.best_job_id = OptionalInt(s, 12);
    r.best_objective = s.OptionalDouble(13);
    r.best_variables = Numbers(s.Text(14));
    out.push_back(std::move(r));
  }
  for (SearchRecord& r : out) {
    ReadSteps(db, &r);
    ReadFrontier(db, &r);
    if (db.UserVersion() >= 20) ReadBreakpoints(db, &r);
  }
  return out;
}

}  // namespace cavopt
