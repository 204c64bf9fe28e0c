#include "sweep/imported_starts.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace cavopt {

namespace {

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

}  // namespace

ImportedStarts::ImportedStarts(const std::vector<std::string>& seeds_from, const ResultsReader& own,
                               const std::set<int64_t>& run_jobs, bool other_meshes,
                               std::vector<std::string>* warnings)
    : own_(own) {
  auto index = [&](Source& s) {
    for (const JobRecord& j : ReaderOf(s).Jobs({}))
      if (kinds_.For(j.spec).SeedsFromNeighbours() && !(s.own && run_jobs.count(j.job_id)))
        s.jobs.emplace(j.spec.ProblemHash(), j.job_id);
  };
  bool own_named = false;
  for (const std::string& path : seeds_from) {
    Source s;
    s.path = path;
    if (SameFile(path, own.db().path())) {
      s.own = own_named = true;
    } else if (!std::filesystem::exists(path)) {
      warnings->push_back("seeds_from: " + path + " does not exist: no starts from it");
      continue;
    } else {
      try {
        s.reader = std::make_unique<ResultsReader>(path);
      } catch (const std::exception& e) {
        throw std::runtime_error("seeds_from: " + path + ": " + e.what());
      }
    }
    index(s);
    sources_.push_back(std::move(s));
  }
  if (other_meshes && !own_named) {
    Source s;
    s.path = own.db().path();
    s.own = s.adaptive_only = true;
    index(s);
    sources_.push_back(std::move(s));
  }
}

std::vector<std::string> ImportedStarts::For(const CaseSpec& spec, ResultsWriter& writer) const {
  std::vector<std::string> uids;
  if (!kinds_.For(spec).SeedsFromNeighbours()) return uids;
  const std::string problem = spec.ProblemHash(), hash = spec.Hash();
  const bool adaptive = spec.Text("mesh") == "adaptive";
  for (const Source& s : sources_) {
    if (s.adaptive_only && !adaptive) continue;
    const auto [from, to] = s.jobs.equal_range(problem);
    for (auto it = from; it != to; ++it) {
      std::optional<ImportedPoint> p = ReaderOf(s).SolutionAsImport(it->second);
      if (!p || (s.own && p->source_case_hash == hash)) continue;
      if (std::find(uids.begin(), uids.end(), p->uid) != uids.end()) continue;
      p->problem_hash = problem;
      writer.Import(*p);
      uids.push_back(p->uid);
    }
  }
  return uids;
}

}  // namespace cavopt
