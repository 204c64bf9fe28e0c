// Plot-ready CSV from the store (`cavopt export`): tidy/long tables, one row
// per node or sample with the case's parameters as columns, or one row per
// case. RFC 4180 quoting, a header of unit-named columns, a stable column
// order, doubles with 17 significant digits, NULL as an empty field.
#pragma once

#include <ostream>
#include <string>

#include "results_schema/results_reader.hpp"

namespace cavopt {

enum class ExportWhat {
  kNodes,       // the stored LGL nodes
  kSummary,     // one row per case (the solution_summary view)
  kSamples,     // the LGL interpolant resampled at a uniform step
  kPropagated,  // the RK4 trajectory stored by verification
  kGuidance,    // one row per guided flight (the guidance_summary view)
  kCycles,      // one row per guidance re-solve
  kFlown,       // the true trajectory of each guided flight
  kSearch,      // one row per step of each design search (design_search_path)
  kFrontier,    // one row per feasibility frontier point (design_frontier_point)
  kFootprint,   // one row per footprint ray and side, in boundary order (footprint_boundary)
  kBreakpoints, // one row per adaptive sweep's breakpoint, by value (adaptive_breakpoint)
};

/// The most rows `samples` writes in one export (a 1 ms step over a few
/// hundred cases); more is an error that names the count.
constexpr long kMaxSampleRows = 20'000'000;

struct ExportOptions {
  ExportWhat what = ExportWhat::kSummary;
  JobSelector selector;
  double dt_s = 1.0;  // kSamples step
  bool IsValid(std::string* why) const;
};

/// Parses "nodes", "summary", "samples", "propagated", "guidance", "cycles",
/// "flown", "search", "frontier".
bool ParseExportWhat(const std::string& text, ExportWhat* what);

/// Writes the CSV; returns the number of data rows.
long ExportCsv(const ResultsReader& reader, const ExportOptions& options, std::ostream& out);

}  // namespace cavopt
