#include "cli/case_flags.hpp"

#include <algorithm>

namespace cavopt {

namespace {
// Short names kept from the first CLI.
const std::map<std::string, std::string>& Aliases() {
  static const std::map<std::string, std::string> a = {
      {"tolerance", "--tol"}, {"max_iterations", "--max-iter"}, {"verify_step_s", "--verify-step"}};
  return a;
}
}  // namespace

CaseFlags::CaseFlags(CLI::App* c) {
  for (const ParamInfo& p : CaseParameterTable()) {
    std::string flag = "--" + std::string(p.name);
    std::replace(flag.begin(), flag.end(), '_', '-');
    if (auto it = Aliases().find(std::string(p.name)); it != Aliases().end())
      flag += "," + it->second;
    auto e = std::make_unique<Entry>();
    std::string help(p.help);
    if (p.kind == ParamKind::kBoolean) {
      e->option = c->add_flag(flag, e->flag, help);
    } else {
      help += " (default " + FormatParamValue(p.default_value) + ")";
      e->option = c->add_option(flag, e->value, help);
    }
    entries_[std::string(p.name)] = std::move(e);
  }
}

bool CaseFlags::ToSpec(CaseSpec* spec, std::string* why) const {
  CaseSpec s;
  for (const auto& [name, e] : entries_) {
    if (e->option->count() == 0) continue;
    const ParamInfo& info = *FindCaseParameter(name);
    ParamValue v;
    if (info.kind == ParamKind::kBoolean) v = e->flag;
    else if (!ParseParamValue(info, e->value, &v, why)) return false;
    if (!s.Set(name, v, why)) return false;
  }
  KeysGiven given;
  for (const auto& [name, e] : entries_)
    if (e->option->count() > 0) given.Note(name);
  ApplyMeshDependentDefaults(given, &s);
  if (!s.IsValid(why)) return false;
  *spec = std::move(s);
  return true;
}

}  // namespace cavopt
