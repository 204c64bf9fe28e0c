// The series the report plots for one job: its solution at the LGL nodes,
// and for a guided flight the flown trajectory and the re-solves. SI units
// and the unit-named columns of the store (`t_s`, `altitude_km`, ...).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "results_schema/sqlite_db.hpp"

namespace cavopt {

/// The stored solution at its nodes (time, altitude, speed, q, energy,
/// ground track, controls, heating, load, segment); {} if it has none.
nlohmann::json SolutionSeries(const Database& db, int64_t job_id);

/// The flown trajectory of a guided flight, thinned to at most
/// `max_points` samples (the first and last always kept).
nlohmann::json FlownSeries(const Database& db, int64_t job_id, int max_points);

/// The refinement passes of an adaptive solution (pass, segments, nodes,
/// iterations, seconds, J, max error); {} for a solution of one pass.
nlohmann::json MeshPassSeries(const Database& db, int64_t job_id);

/// A guided flight's re-solves: cycle, time, solve time, iterations, status.
nlohmann::json CycleSeries(const Database& db, int64_t job_id);

}  // namespace cavopt
