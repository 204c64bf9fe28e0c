#include "design/search_problem.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cavopt::design {

namespace {

std::string Number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

}  // namespace

bool SearchVariable::IsValid(std::string* why) const {
  auto fail = [&](const std::string& field, const std::string& m) {
    if (why) *why = name + "." + field + ": " + m;
    return false;
  };
  if (!std::isfinite(min) || !std::isfinite(max)) return fail("min", "the bounds must be finite numbers");
  if (!(min < max)) return fail("max", "must be above min (" + Number(min) + "), is " + Number(max));
  if (start && !(*start >= min && *start <= max))
    return fail("start", "must lie in [min, max] = [" + Number(min) + ", " + Number(max) + "], is " +
                             Number(*start));
  if (tolerance && !(*tolerance > 0 && *tolerance < Range()))
    return fail("tolerance", "must be positive and under the range " + Number(Range()) + ", is " +
                                 Number(*tolerance));
  return true;
}

bool OutputConstraint::Parse(const std::string& text, OutputConstraint* c, std::string* why) {
  for (const char* op : {"<=", ">="}) {
    const size_t at = text.find(op);
    if (at == std::string::npos) continue;
    const std::string lhs = Trim(text.substr(0, at)), rhs = Trim(text.substr(at + 2));
    char* end = nullptr;
    const double v = std::strtod(rhs.c_str(), &end);
    if (lhs.empty() || rhs.empty() || *end != '\0' || !std::isfinite(v)) break;
    c->output = lhs;
    c->op = op[0] == '<' ? Comparison::kAtMost : Comparison::kAtLeast;
    c->bound = v;
    return true;
  }
  if (why) *why = "must read \"output <= number\" or \"output >= number\", is \"" + text + "\"";
  return false;
}

std::string OutputConstraint::ToString() const {
  return output + (op == Comparison::kAtMost ? " <= " : " >= ") + Number(bound);
}

const char* ToString(Evaluation::Result r) {
  switch (r) {
    case Evaluation::Result::kSolved: return "solved";
    case Evaluation::Result::kInfeasible: return "infeasible";
    case Evaluation::Result::kFailed: return "failed";
  }
  return "unknown";
}

}  // namespace cavopt::design
