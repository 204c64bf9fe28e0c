// The machine-readable outputs of a solved case: the JSON summary (SI, angles
// in degrees) and the per-node CSV (unit-named columns).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "core/case_solver.hpp"

namespace cavopt {

/// The continuation record: one {nodes, status, iterations, seconds, cost_J} per solve.
nlohmann::json StagesJson(const CaseResult& result);

/// Every scalar of the case: the fields of its solution record
/// (case/result_records.hpp) under their column names, the parameters, the
/// continuation stages and the guess.
nlohmann::json SummaryJson(const CavParameters& params, const CaseResult& result);

/// CSV (RFC 4180 fields, LF line ends): a header row of unit-named columns, then one row per node,
/// every double printed with 17 significant digits (round-trips exactly).
void WriteCsv(std::ostream& out, const NodeTable& table);

}  // namespace cavopt
