// A stored solution as a start for the same problem elsewhere (issue 34):
// the row of imported_point (schema v11), written by ResultsWriter::Import
// and read by ResultsReader::Imported / SolutionAsImport.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "case/case_spec.hpp"
#include "core/ipopt_solver.hpp"
#include "core/mesh.hpp"

namespace cavopt {

/// A stored solution copied from another database, or from another mesh of
/// this one, as a start for the same problem (imported_point, schema v11;
/// sweep/imported_starts.hpp), with its origin.
struct ImportedPoint {
  std::string uid;          // the source attempt's uid: one solution, imported once
  std::string source_file;  // absolute
  int64_t source_job_id = 0;
  int source_attempt = 0;
  std::string source_case_hash, problem_hash;
  CaseSpec spec;            // the source case
  double cost_J = 0.0;
  std::optional<double> tf_s;
  StartPoint point;
  Mesh mesh;
};

}  // namespace cavopt
