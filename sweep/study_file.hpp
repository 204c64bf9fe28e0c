// Study files (TOML): a name, a base case, sweep blocks. Parsed and checked
// completely before anything runs; every problem is reported at once with
// file, line and key.
//
//   [study]
//   name = "qmin"                   # letters, digits, _ and -
//   description = "Effect of q_min (thesis §5.3)"
//   seeding = "nearest"             # or "cold": every case from the program's own guess
//   include = ["weights.toml"]      # other study files (relative to this one) whose
//                                   # cases join this study's, each keeping its own
//                                   # base and seeding and registered under its name
//
//   [base]                          # any case parameter; omitted = the spec's nominal
//   nodes = 100
//   k3 = 0.1
//
//   [[sweep]]
//   kind = "grid"                   # cartesian product of the listed values
//   q_min_kpa = [11.97, 23.94, 35.91, 47.88]
//
//   [[sweep]]
//   kind = "one_at_a_time"          # each parameter over its values, the others at base
//   k1 = [0.1, 1, 10, 100]
//   k2 = [0.1, 1, 10, 100]
//   nodes = [50, 100]               # in any block: crossed with all of its cases
//
//   [[sweep]]
//   kind = "list"                   # explicit cases, each a table of overrides
//   cases = [ { k1 = 10 }, { q_min_kpa = 20.0, heat_load_max_mj_m2 = 1500 } ]
#pragma once

#include <string>
#include <vector>

#include "case/case_spec.hpp"

namespace cavopt {

/// The bounds every study file is held to, so that no input can exhaust
/// memory or time: checked before parsing (size, kind of file, nesting) or
/// before expanding (cases), each with its number in the message.
struct StudyLimits {
  static constexpr size_t kMaxFileBytes = 1 << 20;  // 1 MiB per study file
  static constexpr int kMaxNesting = 32;            // arrays and inline tables
  /// toml11 scans a value's whole line for each value it reads, so a long
  /// line costs its length squared; lists can be split over lines.
  static constexpr size_t kMaxLineBytes = 8192;
  static constexpr size_t kMaxCases = 50000;        // entries of a study, includes too
  static constexpr size_t kMaxNameLength = 64;      // study.name
  static constexpr int kMaxIncludeDepth = 16;
};

/// One problem in a study file.
struct StudyError {
  std::string file;
  int line = 0;  // 0 when the file could not be read at all
  std::string key;
  std::string message;
  std::string ToString() const;  // "file:line: key: message"
};

/// One case of the expansion, with where in the file it came from.
struct StudyCase {
  CaseSpec spec;
  int line = 0;  // the sweep block's line (the [base] line for the base case)
  bool cold = false;  // from a study with seeding = "cold"
};

enum class SeedingMode { kNearest, kCold };

struct StudyDefinition {
  std::string name, description;
  std::string file_path, file_text;
  SeedingMode seeding = SeedingMode::kNearest;
  CaseSpec base;
  /// The expansion in file order, duplicates included (the thesis's weight
  /// study has 12 entries and 10 distinct cases).
  std::vector<StudyCase> entries;
  /// The distinct cases in first-appearance order.
  std::vector<StudyCase> DistinctCases() const;
  /// The included studies (already expanded into `entries` too).
  std::vector<StudyDefinition> included;
};

/// Parses, validates and expands a study file and the files it includes. On
/// any error returns false with every error found in *errors (and *study
/// untouched).
bool LoadStudyFile(const std::string& path, StudyDefinition* study,
                   std::vector<StudyError>* errors);
/// The same from text (`path` only names it in messages).
bool ParseStudyText(const std::string& text, const std::string& path, StudyDefinition* study,
                    std::vector<StudyError>* errors);

}  // namespace cavopt
