// Parsing of a study file's [[search]] blocks (sweep/study_search.hpp),
// for sweep/study_file.cpp: every problem reported with file, line and key.
#pragma once

#include <toml.hpp>
#include <vector>

#include "case/case_spec.hpp"
#include "sweep/study_search.hpp"
#include "sweep/study_toml.hpp"

namespace cavopt {

/// The blocks of `v` (the root's "search" value) appended to *out, each on
/// `base` (the study's base case, mesh defaults applied; `given` its keys);
/// a bad block is reported and left out.
void ParseSearchBlocks(const study_toml::Context& cx, const toml::value& v, const CaseSpec& base,
                       const KeysGiven& given, std::vector<StudySearch>* out);

/// Whether a [[sweep]] block is kind = "adaptive" (issue 38): parsed as a
/// search of kind kAdaptive (its keys reported as sweep.<key>), not expanded.
bool IsAdaptiveSweep(const toml::value& block);
/// The adaptive blocks of `v` (the root's "sweep" value) appended to *out.
void ParseAdaptiveSweeps(const study_toml::Context& cx, const toml::value& v, const CaseSpec& base,
                         const KeysGiven& given, std::vector<StudySearch>* out);

}  // namespace cavopt
