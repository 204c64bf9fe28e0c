#include "sweep/study_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <cmath>
#include <random>
#include <cctype>
#include <cstdio>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "core/initial_guess.hpp"
#include "sweep/search_block.hpp"
#include "sweep/study_toml.hpp"

namespace cavopt {

using study_toml::Context;
using study_toml::OffsetOf;
using study_toml::Ordered;
using study_toml::SplitWhy;
using study_toml::ToParamValue;

namespace {

// The ranges of the [study] keys (inclusive), written once: the parser's
// messages and SearchPolicy::IsValid read them.
struct KeyRange {
  double lo, hi;
  bool Holds(double v) const { return v >= lo && v <= hi; }
  std::string Text() const {
    std::ostringstream s;
    s << "[" << lo << ", " << hi << "]";
    return s.str();
  }
};
constexpr KeyRange kPolishPasses{0, 20}, kPolishOptima{1, 10}, kPlanWidth{1, 1024},
    kSeedPerturbation{0, 1e-3}, kWatchdogFactor{0, 100};

// The deepest nesting of arrays and inline tables, outside strings and
// comments, and the line where it is first passed `limit` (0 if never): a
// bound checked before the recursive TOML parser sees the text.
int NestingTooDeep(const std::string& t, int limit) {
  int depth = 0, line = 1;
  for (size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '\n') ++line;
    else if (c == '#') {
      while (i + 1 < t.size() && t[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const bool multi = t.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = multi ? std::string(3, c) : std::string(1, c);
      i += close.size();
      while (i < t.size() && t.compare(i, close.size(), close) != 0) {
        if (t[i] == '\n') ++line;
        if (c == '"' && t[i] == '\\') ++i;  // an escaped character
        ++i;
      }
      i += close.size() - 1;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return line;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return 0;
}

// A study name: letters, digits, _ and -, not too long (a loop: std::regex
// recurses per character and overflows the stack on long input).
bool IsStudyName(const std::string& s) {
  if (s.empty() || s.size() > StudyLimits::kMaxNameLength) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}

std::string TooManyCases(double n) {
  char b[160];
  std::snprintf(b, sizeof b, "expands into %.0f cases; a study may have at most %zu", n,
                StudyLimits::kMaxCases);
  return b;
}

// (key, value, line of the value) applied to the base, in order.
struct Override {
  std::string key;
  ParamValue value;
  int line = 0;
};
using Overrides = std::vector<Override>;

// A parameter's list of values in a grid or one_at_a_time block.
bool ValueList(const Context& cx, const std::string& key, const toml::value& v,
               std::vector<Override>* out) {
  if (!v.is_array()) {
    ParamValue p;
    if (!ToParamValue(cx, key, v, &p)) return false;
    out->push_back({key, p, cx.Line(v)});
    return true;
  }
  if (v.as_array().empty()) {
    cx.Error(v, key, "the list of values is empty");
    return false;
  }
  bool ok = true;
  for (const toml::value& x : v.as_array()) {
    ParamValue p;
    if (ToParamValue(cx, key, x, &p)) out->push_back({key, p, cx.Line(x)});
    else ok = false;
  }
  return ok;
}

struct Block {
  int line = 0;
  std::vector<Overrides> cases;
};

// Crosses every case of the block with its `nodes` list, if it has one.
void CrossNodes(const std::vector<Override>& nodes, std::vector<Overrides>* cases) {
  if (nodes.empty()) return;
  std::vector<Overrides> out;
  for (const Overrides& c : *cases)
    for (const Override& n : nodes) {
      Overrides o = c;
      o.push_back(n);
      out.push_back(std::move(o));
    }
  *cases = std::move(out);
}

// Reproducible draws: std::mt19937_64 is fully specified by the standard,
// the distributions are ours (std::normal_distribution is not portable).
class Draws {
 public:
  explicit Draws(uint64_t seed) : gen_(seed) {}
  double Uniform01() { return double(gen_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Normal() {  // Box-Muller
    const double u1 = 1.0 - Uniform01(), u2 = Uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 gen_;
};

struct Distribution {
  std::string key;
  bool normal = true;
  double a = 0, b = 0;  // normal: mean, sigma; uniform: min, max
  int line = 0;
};

// A number from a distribution table, or false after reporting.
bool Number(const Context& cx, const toml::value& t, const std::string& key, const char* field,
            double* out) {
  const auto& tab = t.as_table();
  const auto it = tab.find(field);
  if (it == tab.end()) return false;
  if (it->second.is_integer()) *out = double(it->second.as_integer());
  else if (it->second.is_floating()) *out = it->second.as_floating();
  else {
    cx.Error(it->second, key + "." + field, "must be a number");
    return false;
  }
  return true;
}

// kind = "monte_carlo": `runs` cases, each parameter drawn from its
// distribution, { distribution = "normal", sigma = S [, mean = M] } or
// { distribution = "uniform", min = A, max = B }, seeded by `seed`.
bool ParseMonteCarlo(const Context& cx, const toml::value& block, Block* out) {
  bool ok = true;
  int64_t runs = 0, seed = 1;
  std::vector<Distribution> dists;
  std::vector<Override> nodes;
  for (const auto& [key, v] : Ordered(block)) {
    if (key == "kind") continue;
    if (key == "runs" || key == "seed") {
      if (!v->is_integer() || v->as_integer() < (key == "runs" ? 1 : 0)) {
        cx.Error(*v, key, key == "runs" ? "must be an integer >= 1" : "must be an integer >= 0");
        ok = false;
      } else {
        (key == "runs" ? runs : seed) = v->as_integer();
      }
      continue;
    }
    if (key == "nodes") {
      ok = ValueList(cx, key, *v, &nodes) && ok;
      continue;
    }
    const ParamInfo* info = FindCaseParameter(key);
    if (!info) {
      cx.Error(*v, key, "unknown parameter");
      ok = false;
      continue;
    }
    if (!v->is_table() || (info->kind != ParamKind::kReal)) {
      cx.Error(*v, key, "in a monte_carlo block a parameter takes a distribution, e.g."
                        " { distribution = \"normal\", sigma = 0.01 }");
      ok = false;
      continue;
    }
    Distribution d;
    d.key = key;
    d.line = cx.Line(*v);
    const auto& t = v->as_table();
    const auto di = t.find("distribution");
    const std::string name = di != t.end() && di->second.is_string() ? std::string(di->second.as_string()) : "";
    for (const auto& [f, x] : t)
      if (f != "distribution" && f != "sigma" && f != "mean" && f != "min" && f != "max") {
        cx.Error(x, key + "." + f, "unknown key (distribution, sigma, mean, min, max)");
        ok = false;
      }
    if (name == "normal") {
      d.normal = true;
      Number(cx, *v, key, "mean", &d.a);
      if (!Number(cx, *v, key, "sigma", &d.b) || !(d.b >= 0)) {
        cx.Error(*v, key + ".sigma", "a normal distribution needs sigma >= 0");
        ok = false;
      }
    } else if (name == "uniform") {
      d.normal = false;
      if (!Number(cx, *v, key, "min", &d.a) || !Number(cx, *v, key, "max", &d.b) || !(d.b >= d.a)) {
        cx.Error(*v, key, "a uniform distribution needs min <= max");
        ok = false;
      }
    } else {
      cx.Error(*v, key + ".distribution", "must be \"normal\" or \"uniform\"");
      ok = false;
    }
    dists.push_back(d);
  }
  if (runs < 1) {
    if (ok) cx.Error(block, "runs", "a monte_carlo block needs runs = N");
    return false;
  }
  if (double(runs) * double(std::max<size_t>(nodes.size(), 1)) > double(StudyLimits::kMaxCases)) {
    cx.Error(block, "runs", "the block " + TooManyCases(double(runs) * double(std::max<size_t>(nodes.size(), 1))));
    return false;
  }
  if (!ok) return false;
  Draws draws(static_cast<uint64_t>(seed));
  for (int64_t r = 0; r < runs; ++r) {
    Overrides o;
    for (const Distribution& d : dists) {
      const double x = d.normal ? d.a + d.b * draws.Normal() : d.a + (d.b - d.a) * draws.Uniform01();
      ParamValue p = x;
      std::string why;
      if (!CheckParamValue(*FindCaseParameter(d.key), &p, &why)) {
        cx.Error(block, d.key, "run " + std::to_string(r + 1) + " drew " + SplitWhy(why).second);
        return false;
      }
      o.push_back({d.key, p, d.line});
    }
    out->cases.push_back(std::move(o));
  }
  CrossNodes(nodes, &out->cases);
  return true;
}

bool ParseSweep(const Context& cx, const toml::value& block, Block* out) {
  out->line = cx.Line(block);
  if (!block.is_table()) {
    cx.Error(block, "sweep", "each [[sweep]] must be a table");
    return false;
  }
  const auto& t = block.as_table();
  const auto kind_it = t.find("kind");
  if (kind_it == t.end() || !kind_it->second.is_string()) {
    cx.Error(block, "kind", "each [[sweep]] needs kind = \"grid\", \"list\" or \"one_at_a_time\"");
    return false;
  }
  const std::string kind = kind_it->second.as_string();
  if (kind == "monte_carlo") return ParseMonteCarlo(cx, block, out);
  if (kind != "grid" && kind != "list" && kind != "one_at_a_time") {
    cx.Error(kind_it->second, "kind",
             "must be \"grid\", \"list\", \"one_at_a_time\", \"monte_carlo\" or \"adaptive\" (is \"" +
                 kind + "\")");
    return false;
  }
  bool ok = true;
  std::vector<Override> nodes;
  std::vector<std::vector<Override>> lists;
  const toml::value* cases = nullptr;
  for (const auto& [key, v] : Ordered(block)) {
    if (key == "kind") continue;
    if (key == "cases" && kind == "list") {
      cases = v;
      continue;
    }
    std::vector<Override> values;
    if (!ValueList(cx, key, *v, &values)) {
      ok = false;
      continue;
    }
    if (key == "nodes") nodes = values;
    else if (kind == "list") {
      cx.Error(*v, key, "a list block takes only `cases` (and `nodes`); put it in a case or in [base]");
      ok = false;
    } else lists.push_back(values);
  }
  std::vector<Overrides>& out_cases = out->cases;
  double count = kind == "grid" ? 1.0 : 0.0;
  for (const auto& values : lists)
    count = kind == "grid" ? count * double(values.size()) : count + double(values.size());
  if (kind == "list" && cases && cases->is_array()) count = double(cases->as_array().size());
  count *= double(std::max<size_t>(nodes.size(), 1));
  if (count > double(StudyLimits::kMaxCases)) {
    cx.Error(block, "sweep", "this " + kind + " block " + TooManyCases(count));
    return false;
  }
  if (kind == "grid") {
    out_cases = {Overrides{}};
    for (const auto& values : lists) {
      std::vector<Overrides> next;
      for (const Overrides& c : out_cases)
        for (const Override& x : values) {
          Overrides o = c;
          o.push_back(x);
          next.push_back(std::move(o));
        }
      out_cases = std::move(next);
    }
  } else if (kind == "one_at_a_time") {
    if (lists.empty() && nodes.empty()) {
      cx.Error(block, "one_at_a_time", "lists no parameter to vary");
      ok = false;
    }
    for (const auto& values : lists)
      for (const Override& x : values) out_cases.push_back({x});
    if (lists.empty()) out_cases = {Overrides{}};
  } else {  // list
    if (!cases || !cases->is_array() || cases->as_array().empty()) {
      cx.Error(cases ? *cases : block, "cases", "a list block needs cases = [ {...}, ... ]");
      return false;
    }
    for (const toml::value& c : cases->as_array()) {
      if (!c.is_table()) {
        cx.Error(c, "cases", "each case must be a table of parameter overrides");
        ok = false;
        continue;
      }
      Overrides o;
      for (const auto& [key, v] : Ordered(c)) {
        ParamValue p;
        if (ToParamValue(cx, key, *v, &p)) o.push_back({key, p, cx.Line(*v)});
        else ok = false;
      }
      out_cases.push_back(std::move(o));
    }
  }
  CrossNodes(nodes, &out_cases);
  return ok;
}


// The text's bounds, checked before the TOML parser sees it: the length of
// each line and the depth of nesting. False after reporting.
bool WithinTextLimits(const Context& cx, const std::string& text) {
  const std::string& path = cx.file;
  std::vector<StudyError>* errors = cx.errors;
  for (size_t i = 1; i < cx.line_starts.size() + 1; ++i) {
    const size_t begin = cx.line_starts[i - 1];
    const size_t end = i < cx.line_starts.size() ? cx.line_starts[i] : text.size();
    if (end - begin > StudyLimits::kMaxLineBytes + 1) {
      errors->push_back({path, static_cast<int>(i), "",
                         "the line has " + std::to_string(end - begin) + " characters; at most " +
                             std::to_string(StudyLimits::kMaxLineBytes) +
                             " (split a long list over several lines)"});
      return false;
    }
  }
  if (const int line = NestingTooDeep(text, StudyLimits::kMaxNesting)) {
    errors->push_back({path, line, "", "arrays or inline tables nested deeper than " +
                                           std::to_string(StudyLimits::kMaxNesting)});
    return false;
  }
  return true;
}

// The text as TOML into *root; false after reporting a syntax error.
bool ParseToml(const std::string& text, const std::string& path, toml::value* root,
               std::vector<StudyError>* errors) {
  try {
    std::istringstream in(text);
    *root = toml::parse(in, path);
  } catch (const toml::syntax_error& e) {
    // toml11's message already names the file and line.
    errors->push_back({path, static_cast<int>(e.location().line()), "", e.what()});
    return false;
  }
  return true;
}

// The files a [study] table includes, with the line each is named on.
using Includes = std::vector<std::pair<std::string, int>>;

// [study] include = [ "file", ... ].
void ParseIncludes(const Context& cx, const toml::value& x, Includes* includes) {
  if (!x.is_array()) {
    cx.Error(x, "study.include", "must be a list of study files");
    return;
  }
  for (const toml::value& f : x.as_array()) {
    if (!f.is_string()) {
      cx.Error(f, "study.include", "must be a list of file names");
      continue;
    }
    includes->push_back({f.as_string(), cx.Line(f)});
  }
}

// [study] name, description or seeding (key k), the keys that take a string.
void ParseStudyString(const Context& cx, const std::string& k, const toml::value& x,
                      StudyDefinition* s) {
  if (!x.is_string()) {
    cx.Error(x, "study." + k, "must be a string");
    return;
  }
  const std::string str = x.as_string();
  if (k == "name") {
    if (!IsStudyName(str))
      cx.Error(x, "study.name",
               "must be 1 to " + std::to_string(StudyLimits::kMaxNameLength) +
                   " letters, digits, _ or - (is \"" +
                   (str.size() > 80 ? str.substr(0, 80) + "...\", " +
                                          std::to_string(str.size()) + " characters"
                                    : str + "\"") + ")");
    s->name = str;
  } else if (k == "description") {
    s->description = str;
  } else if (str == "nearest" || str == "cold") {
    s->seeding = str == "cold" ? SeedingMode::kCold : SeedingMode::kNearest;
  } else {
    cx.Error(x, "study.seeding", "must be \"nearest\" or \"cold\" (is \"" + str + "\")");
  }
}

// [study] extra_starts = [ "start", ... ]: guess variants, each kept once.
void ParseExtraStarts(const Context& cx, const toml::value& x, SearchPolicy* search) {
  search->extra_starts.clear();
  if (!x.is_array()) {
    cx.Error(x, "study.extra_starts", "must be a list of start names");
    return;
  }
  for (const toml::value& f : x.as_array()) {
    GuessOptions g;
    if (!f.is_string() || !ApplyGuessVariant(f.as_string(), &g)) {
      std::string names;
      for (const std::string& n : GuessVariantNames()) names += (names.empty() ? "" : ", ") + n;
      cx.Error(f, "study.extra_starts", "each start must be one of " + names);
      continue;
    }
    if (std::find(search->extra_starts.begin(), search->extra_starts.end(), f.as_string()) ==
        search->extra_starts.end())
      search->extra_starts.push_back(f.as_string());
  }
}

// [study] seeds_from = [ "db", ... ]: databases, relative to the study's
// folder, each kept once.
void ParseSeedsFrom(const Context& cx, const toml::value& x, SearchPolicy* search) {
  search->seeds_from.clear();
  if (!x.is_array()) {
    cx.Error(x, "study.seeds_from", "must be a list of database files");
    return;
  }
  for (const toml::value& f : x.as_array()) {
    const std::string name = f.is_string() ? std::string(f.as_string()) : std::string();
    if (name.empty()) {
      cx.Error(f, "study.seeds_from", "must be a list of database file names");
      continue;
    }
    const std::filesystem::path named(name);
    const std::string path =
        std::filesystem::absolute(named.is_absolute() ? named
                                                      : std::filesystem::path(cx.file).parent_path() / named)
            .lexically_normal()
            .string();
    if (std::find(search->seeds_from.begin(), search->seeds_from.end(), path) == search->seeds_from.end())
      search->seeds_from.push_back(path);
  }
}

// The [study] table into *s, its includes into *includes; each bad key is
// reported and left at its default.
void ParseStudyTable(const Context& cx, const toml::value& v, StudyDefinition* s,
                     Includes* includes) {
  if (!v.is_table()) {
    cx.Error(v, "study", "must be a table");
    return;
  }
  for (const auto& [k, x] : Ordered(v)) {
    if (k == "include") {
      ParseIncludes(cx, *x, includes);
    } else if (k == "name" || k == "description" || k == "seeding") {
      ParseStudyString(cx, k, *x, s);
    } else if (k == "extra_starts") {
      ParseExtraStarts(cx, *x, &s->search);
    } else if (k == "seeds_from") {
      ParseSeedsFrom(cx, *x, &s->search);
    } else if (k == "guess_start") {
      if (!x->is_boolean()) {
        cx.Error(*x, "study.guess_start", "must be true or false");
        continue;
      }
      s->search.guess_start = x->as_boolean();
    } else if (k == "seed_limit_path") {
      if (!x->is_boolean()) {
        cx.Error(*x, "study.seed_limit_path", "must be true or false");
        continue;
      }
      s->search.seed_limit_path = x->as_boolean();
    } else if (k == "polish_passes") {
      if (!x->is_integer() || !kPolishPasses.Holds(double(x->as_integer()))) {
        cx.Error(*x, "study.polish_passes", "must be an integer in " + kPolishPasses.Text());
        continue;
      }
      s->search.polish_passes = static_cast<int>(x->as_integer());
    } else if (k == "polish_optima") {
      if (!x->is_integer() || !kPolishOptima.Holds(double(x->as_integer()))) {
        cx.Error(*x, "study.polish_optima", "must be an integer in " + kPolishOptima.Text());
        continue;
      }
      s->search.polish_optima = static_cast<int>(x->as_integer());
    } else if (k == "plan_width") {
      if (!x->is_integer() || !kPlanWidth.Holds(double(x->as_integer()))) {
        cx.Error(*x, "study.plan_width", "must be an integer in " + kPlanWidth.Text());
        continue;
      }
      s->search.plan_width = static_cast<int>(x->as_integer());
    } else if (k == "seed_perturbation" || k == "watchdog_factor") {
      const KeyRange& range = k == "seed_perturbation" ? kSeedPerturbation : kWatchdogFactor;
      const double e = x->is_floating() ? x->as_floating()
                       : x->is_integer() ? double(x->as_integer()) : -1.0;
      if (!range.Holds(e)) {
        cx.Error(*x, "study." + k, "must be a number in " + range.Text());
        continue;
      }
      (k == "seed_perturbation" ? s->search.seed_perturbation : s->search.watchdog_factor) = e;
    } else {
      cx.Error(*x, "study." + k,
               "unknown key (name, description, seeding, extra_starts, guess_start, polish_passes,"
               " polish_optima, seed_limit_path, seeds_from, plan_width, seed_perturbation, watchdog_factor,"
               " include)");
    }
  }
}

// The [base] table into *base (each bad value reported and left out), its
// line into *line, and the keys it gives into *given.
void ParseBase(const Context& cx, const toml::value& v, CaseSpec* base, int* line,
               KeysGiven* given) {
  if (!v.is_table()) {
    cx.Error(v, "base", "must be a table of case parameters");
    return;
  }
  *line = cx.Line(v);
  for (const auto& [k, x] : Ordered(v)) {
    given->Note(k);
    ParamValue p;
    std::string why;
    if (ToParamValue(cx, k, *x, &p)) base->Set(k, p, &why);
  }
}

// The [[sweep]] blocks, appended to *blocks; a bad block is reported and left out.
void ParseSweeps(const Context& cx, const toml::value& v, std::vector<Block>* blocks) {
  if (!v.is_array()) {
    cx.Error(v, "sweep", "write sweep blocks as [[sweep]]");
    return;
  }
  for (const toml::value& b : v.as_array()) {
    if (IsAdaptiveSweep(b)) continue;  // a search's (ParseAdaptiveSweeps)
    Block block;
    if (ParseSweep(cx, b, &block)) blocks->push_back(std::move(block));
  }
}

// The blocks' cases, each the base with a block's overrides, appended to
// s->entries in file order; a case made invalid by an override is reported at
// that override's line, one made invalid by the base (`base_why`) not again.
// False if there are too many cases to expand.
bool ExpandBlocks(const std::string& path, const std::vector<Block>& blocks,
                  const std::string& base_why, const KeysGiven& base_given, StudyDefinition* s,
                  std::vector<StudyError>* errors) {
  const bool cold = s->seeding == SeedingMode::kCold;
  size_t total = 0;
  for (const Block& b : blocks) total += b.cases.size();
  if (total > StudyLimits::kMaxCases) {
    errors->push_back({path, 1, "sweep", "the study " + TooManyCases(double(total))});
    return false;
  }
  std::string why;
  for (const Block& b : blocks)
    for (const Overrides& o : b.cases) {
      StudyCase c{s->base, b.line, cold, s->search.extra_starts};
      KeysGiven given = base_given;
      for (const Override& x : o) {
        c.spec.Set(x.key, x.value, &why);
        given.Note(x.key);
      }
      ApplyMeshDependentDefaults(given, &c.spec);
      if (!c.spec.IsValid(&why)) {
        if (why == base_why) continue;  // reported once, for the base
        const auto [key, message] = SplitWhy(why);
        int line = b.line;  // the line of the value that made the case invalid
        for (const Override& x : o)
          if (x.key == key) line = x.line;
        const StudyError e{path, line, key, message + " (case " + c.spec.Label() + ")"};
        if (errors->empty() || errors->back().ToString() != e.ToString()) errors->push_back(e);
        continue;
      }
      s->entries.push_back(std::move(c));
    }
  return true;
}

bool LoadStudy(const std::string& path, std::vector<std::string>* chain, StudyDefinition* study,
               std::vector<StudyError>* errors);

// Each included file loaded (relative to the including one, `path`) and its
// cases appended to s->entries, it and its own included studies to
// s->included; an include that loops, nests too deep, fails or brings too
// many cases is reported and left out.
void IncludeStudies(const std::string& path, const Includes& includes,
                    std::vector<std::string>* chain, StudyDefinition* s,
                    std::vector<StudyError>* errors) {
  for (const auto& [file, line] : includes) {
    const std::string inc =
        (std::filesystem::path(path).parent_path() / file).lexically_normal().string();
    if (std::find(chain->begin(), chain->end(), inc) != chain->end()) {
      errors->push_back({path, line, "study.include", "includes itself: " + inc});
      continue;
    }
    if (static_cast<int>(chain->size()) >= StudyLimits::kMaxIncludeDepth) {
      errors->push_back({path, line, "study.include",
                         "includes nested deeper than " + std::to_string(StudyLimits::kMaxIncludeDepth)});
      continue;
    }
    StudyDefinition part;
    std::vector<StudyError> part_errors;
    if (!LoadStudy(inc, chain, &part, &part_errors)) {
      // A file that cannot be read at all is named where it is included.
      for (StudyError& e : part_errors)
        if (e.line == 0 && e.file == inc)
          e = {path, line, "study.include", "\"" + file + "\": " + inc + ": " + e.message};
      errors->insert(errors->end(), part_errors.begin(), part_errors.end());
      continue;
    }
    if (s->entries.size() + part.entries.size() > StudyLimits::kMaxCases) {
      errors->push_back({path, line, "study.include",
                         "with \"" + file + "\" the study " +
                             TooManyCases(double(s->entries.size() + part.entries.size()))});
      continue;
    }
    s->entries.insert(s->entries.end(), part.entries.begin(), part.entries.end());
    bool named_twice = false;
    for (const StudySearch& x : part.searches)
      for (const StudySearch& y : s->searches)
        if (x.name == y.name) {
          errors->push_back({path, line, "study.include",
                             "\"" + file + "\" has a search named " + x.name + ", as this study has"});
          named_twice = true;
        }
    if (!named_twice) s->searches.insert(s->searches.end(), part.searches.begin(), part.searches.end());
    for (StudyDefinition& sub : part.included) s->included.push_back(std::move(sub));
    part.included.clear();
    s->included.push_back(std::move(part));
  }
}

bool ParseStudy(const std::string& text, const std::string& path, std::vector<std::string>* chain,
                StudyDefinition* study, std::vector<StudyError>* errors) {
  const Context cx(path, errors, text);
  if (!WithinTextLimits(cx, text)) return false;
  toml::value root;
  if (!ParseToml(text, path, &root, errors)) return false;
  StudyDefinition s;
  s.file_path = path;
  s.file_text = text;
  bool have_study = false;
  std::vector<Block> blocks;
  Includes includes;
  int base_line = 0;
  KeysGiven base_given;
  const toml::value* searches = nullptr;  // parsed on the base, once it is read
  const toml::value* sweeps = nullptr;    // their adaptive blocks too
  for (const auto& [key, v] : Ordered(root)) {
    if (key == "study") {
      have_study = true;
      ParseStudyTable(cx, *v, &s, &includes);
    } else if (key == "base") {
      ParseBase(cx, *v, &s.base, &base_line, &base_given);
    } else if (key == "sweep") {
      ParseSweeps(cx, *v, &blocks);
      sweeps = v;
    } else if (key == "search") {
      searches = v;
    } else {
      cx.Error(*v, key, "unknown key or table (study, base, sweep, search)");
    }
  }
  if (!have_study || s.name.empty())
    errors->push_back({path, 1, "study.name", "a study needs [study] name = \"...\""});

  // Expand even after errors (bad values were left at their defaults), so
  // that problems of the cases themselves are reported in the same pass.
  std::string base_why;
  CaseSpec base_case = s.base;  // the base as a case of its own
  ApplyMeshDependentDefaults(base_given, &base_case);
  if (!s.base.IsValid(&base_why)) {
    const auto [key, message] = SplitWhy(base_why);
    errors->push_back({path, base_line, key, "base case: " + message});
  }
  if (blocks.empty() && includes.empty())
    s.entries.push_back({base_case, base_line, s.seeding == SeedingMode::kCold, s.search.extra_starts});
  if (sweeps) ParseAdaptiveSweeps(cx, *sweeps, base_case, base_given, &s.searches);
  if (searches) ParseSearchBlocks(cx, *searches, base_case, base_given, &s.searches);
  if (!ExpandBlocks(path, blocks, base_why, base_given, &s, errors)) return false;
  IncludeStudies(path, includes, chain, &s, errors);
  if (!errors->empty()) return false;
  *study = std::move(s);
  return true;
}

bool LoadStudy(const std::string& path, std::vector<std::string>* chain, StudyDefinition* study,
               std::vector<StudyError>* errors) {
  // Regular files only (a FIFO would block, /dev/zero never end), and only
  // up to the size limit.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    errors->assign(1, {path, 0, "", "cannot read the file: no such file"});
    return false;
  }
  if (!std::filesystem::is_regular_file(status)) {
    errors->assign(1, {path, 0, "", "not a regular file"});
    return false;
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > StudyLimits::kMaxFileBytes) {
    errors->assign(1, {path, 0, "", "the file has " + std::to_string(size) +
                                        " bytes; a study file may have at most " +
                                        std::to_string(StudyLimits::kMaxFileBytes)});
    return false;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    errors->assign(1, {path, 0, "", "cannot read the file"});
    return false;
  }
  std::string text(std::min<size_t>(ec ? 0 : size, StudyLimits::kMaxFileBytes), '\0');
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(f.gcount()));
  if (f.peek() != std::char_traits<char>::eof()) {
    errors->assign(1, {path, 0, "", "the file grew while it was read, or exceeds " +
                                        std::to_string(StudyLimits::kMaxFileBytes) + " bytes"});
    return false;
  }
  chain->push_back(std::filesystem::path(path).lexically_normal().string());
  const bool ok = ParseStudy(text, path, chain, study, errors);
  chain->pop_back();
  return ok;
}

}  // namespace

std::string StudyError::ToString() const {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line;
  s << ": ";
  if (!key.empty()) s << key << ": ";
  s << message;
  return s.str();
}

std::vector<StudyCase> StudyDefinition::DistinctCases() const {
  std::vector<StudyCase> out;
  std::map<std::string, size_t> seen;  // hash -> index in out
  for (const StudyCase& c : entries) {
    const auto [it, added] = seen.emplace(c.spec.Hash(), out.size());
    if (added) {
      out.push_back(c);
      continue;
    }
    std::vector<std::string>& e = out[it->second].extra_starts;
    for (const std::string& x : c.extra_starts)
      if (std::find(e.begin(), e.end(), x) == e.end()) e.push_back(x);
  }
  return out;
}

bool ParseStudyText(const std::string& text, const std::string& path, StudyDefinition* study,
                    std::vector<StudyError>* errors) {
  errors->clear();
  if (text.size() > StudyLimits::kMaxFileBytes) {
    errors->push_back({path, 0, "", "the text has " + std::to_string(text.size()) +
                                        " bytes; a study file may have at most " +
                                        std::to_string(StudyLimits::kMaxFileBytes)});
    return false;
  }
  std::vector<std::string> chain = {std::filesystem::path(path).lexically_normal().string()};
  return ParseStudy(text, path, &chain, study, errors);
}

bool LoadStudyFile(const std::string& path, StudyDefinition* study,
                   std::vector<StudyError>* errors) {
  errors->clear();
  std::vector<std::string> chain;
  return LoadStudy(path, &chain, study, errors);
}

bool SearchPolicy::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  for (const std::string& n : extra_starts) {
    GuessOptions g;
    if (!ApplyGuessVariant(n, &g)) return fail("extra_starts: no start named \"" + n + "\"");
  }
  if (!kPolishPasses.Holds(polish_passes)) return fail("polish_passes: must lie in " + kPolishPasses.Text());
  if (!kPolishOptima.Holds(polish_optima))
    return fail("polish_optima: must lie in " + kPolishOptima.Text());
  if (!kPlanWidth.Holds(plan_width)) return fail("plan_width: must lie in " + kPlanWidth.Text());
  if (!(neighbour_reach >= 1)) return fail("neighbour_reach: must be >= 1");
  if (max_neighbours < 1) return fail("max_neighbours: must be >= 1");
  if (!kSeedPerturbation.Holds(seed_perturbation))
    return fail("seed_perturbation: must lie in " + kSeedPerturbation.Text());
  if (!kWatchdogFactor.Holds(watchdog_factor))
    return fail("watchdog_factor: must lie in " + kWatchdogFactor.Text());
  if (watchdog_floor_iterations < 1) return fail("watchdog_floor_iterations: must be >= 1");
  return true;
}

}  // namespace cavopt
