// The study file's TOML helpers, shared by its parts (sweep/study_file.cpp,
// sweep/search_block.cpp): where a value is (file and line), errors at a
// value, a table's entries in file order, and a scalar as a case parameter.
#pragma once

#include <algorithm>
#include <string>
#include <utility>
#include <vector>
#include <toml.hpp>

#include "case/case_spec.hpp"
#include "sweep/study_file.hpp"

namespace cavopt::study_toml {

// Where a value starts in its file, in O(1): toml11's location() counts the
// lines from the start of the file and copies the value's whole line, so
// calling it for every value of a long list is quadratic in the file size.
inline size_t OffsetOf(const toml::value& v) {
  const auto* r = dynamic_cast<const toml::detail::region*>(toml::detail::get_region(v));
  if (!r || !r->is_ok()) return 0;
  return static_cast<size_t>(r->first() - r->begin());
}

struct Context {
  std::string file;
  std::vector<StudyError>* errors;
  std::vector<size_t> line_starts;  // offsets of each line's first character
  explicit Context(std::string f, std::vector<StudyError>* e, const std::string& text)
      : file(std::move(f)), errors(e) {
    line_starts.push_back(0);
    for (size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') line_starts.push_back(i + 1);
  }
  int Line(const toml::value& v) const {
    const size_t off = OffsetOf(v);
    return static_cast<int>(std::upper_bound(line_starts.begin(), line_starts.end(), off) -
                            line_starts.begin());
  }
  void Error(const toml::value& at, const std::string& key, const std::string& message) const {
    errors->push_back({file, Line(at), key, message});
  }
};

// "key: message" split in two (a message without a key keeps it all).
inline std::pair<std::string, std::string> SplitWhy(const std::string& why) {
  const auto c = why.find(": ");
  if (c == std::string::npos) return {"", why};
  return {why.substr(0, c), why.substr(c + 2)};
}

// The entries of a table, ordered by their line in the file (toml11 keeps
// tables unordered), so errors and the expansion follow the file.
inline std::vector<std::pair<std::string, const toml::value*>> Ordered(const toml::value& table) {
  std::vector<std::pair<std::string, const toml::value*>> v;
  for (const auto& [k, x] : table.as_table()) v.emplace_back(k, &x);
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    const size_t oa = OffsetOf(*a.second), ob = OffsetOf(*b.second);
    return oa != ob ? oa < ob : a.first < b.first;
  });
  return v;
}

// A TOML scalar as a parameter value of `info`'s kind; false after reporting.
inline bool ToParamValue(const Context& cx, const std::string& key, const toml::value& v,
                         ParamValue* out) {
  const ParamInfo* info = FindCaseParameter(key);
  if (!info) {
    cx.Error(v, key, "unknown parameter");
    return false;
  }
  ParamValue p;
  if (v.is_integer()) p = static_cast<int64_t>(v.as_integer());
  else if (v.is_floating()) p = static_cast<double>(v.as_floating());
  else if (v.is_boolean()) p = v.as_boolean();
  else if (v.is_string()) {
    p = static_cast<std::string>(v.as_string());
    if (info->kind == ParamKind::kOptionalReal && std::get<std::string>(p) == "none")
      p = std::monostate{};
  } else {
    cx.Error(v, key, "must be a single value here");
    return false;
  }
  std::string why;
  if (!CheckParamValue(*info, &p, &why)) {
    cx.Error(v, key, SplitWhy(why).second);
    return false;
  }
  *out = std::move(p);
  return true;
}

}  // namespace cavopt::study_toml
