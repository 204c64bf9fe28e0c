// Who seeds whom, planned before a sweep runs. Each job is warm-started from
// its nearest neighbour in normalized parameter space among the jobs solved
// before it (a different node count is bridged by interpolation), or cold
// from the program's own guess. The order is found by simulating the worker
// pool with estimated solve costs, so that both workers stay busy: a chain
// such as q_min 11.97 -> 23.94 -> 35.91 -> 47.88 becomes a fan when a farther
// seed lets a second worker start at once.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "case/case_spec.hpp"
#include "sweep/study_file.hpp"

namespace cavopt {

/// Distance between cases, normalized per parameter over a set of cases:
/// each numeric case parameter that varies maps to [0, 1] (on a log scale
/// when it spans a decade or more, as the weights do); "no limit" lies
/// beyond the loosest limit; the node count weighs a quarter; a different
/// branch puts cases out of reach. Solver options do not count.
class CaseDistance {
 public:
  explicit CaseDistance(const std::vector<CaseSpec>& cases);
  double operator()(const CaseSpec& a, const CaseSpec& b) const;
  /// The distance without the node count (0 = the same physical case).
  double Physical(const CaseSpec& a, const CaseSpec& b) const;

  /// A case's normalized coordinates, computed once for many distances
  /// (the planner's inner loop).
  struct Point {
    std::vector<double> coords;  // weighted, one per axis
    ParamValue branch;
  };
  Point At(const CaseSpec& c) const;
  double Between(const Point& a, const Point& b, bool with_nodes = true) const;

 private:
  struct Axis {
    std::string name;
    double lo = 0, hi = 0;
    bool log = false;
    double weight = 1.0;
  };
  double Coordinate(const Axis& axis, const CaseSpec& c) const;
  std::vector<Axis> axes_;
  size_t nodes_axis_ = 0;
};

struct PlanInput {
  int64_t job_id = 0;
  CaseSpec spec;
  bool cold = false;  // must start from the program's own guess
};

struct PlannedJob {
  int64_t job_id = 0;
  std::optional<int64_t> seed;  // none = cold (the program's guess)
  double distance = 0.0;        // to the seed
  int worker = 0;
  double est_start = 0, est_finish = 0;  // in units of a warm N=100 solve
};

struct SeedPlanner {
  struct Options {
    SeedingMode mode = SeedingMode::kNearest;
    int workers = 2;
    /// Estimated cost of a solve at N = 100, in units of a short warm start:
    /// cold = cold_cost, warm = warm_cost + warm_cost_per_distance * d.
    /// Cold is the guess plus a 25 -> 50 -> M ladder, measured ~4x a warm
    /// start from a neighbour; costs scale as (M/100)^1.5.
    double cold_cost = 4.0, warm_cost = 0.5, warm_cost_per_distance = 3.0;
    bool IsValid(std::string* why) const;
  };
};

/// Plans `todo` given the already-solved jobs (available as seeds at once).
/// `base` decides which cases may start cold in kNearest mode: those at the
/// base's physical parameters (any node count); when nothing else can seed
/// a job, the case nearest the base starts cold.
std::vector<PlannedJob> PlanSeeds(const SeedPlanner::Options& options, const CaseSpec& base,
                                  const std::vector<PlanInput>& todo,
                                  const std::vector<PlanInput>& solved);

/// The polishing neighbours of each case (issue 13), in the order of
/// `cases`: the nearest case on each side along each swept axis (differing
/// in that parameter alone), however uneven the spacing, and the cases at
/// its least distance and those within `reach` times it (the nearest of a
/// list); at most `max_neighbours`, nearest first (ties in the order of
/// `cases`); never a case of the other branch. With `polished` (one flag per
/// case), only the flagged cases are given neighbours, drawn from all: the
/// others are seeds only (a search's evaluations, not polished themselves).
std::vector<std::vector<int64_t>> PolishNeighbours(const std::vector<PlanInput>& cases, double reach,
                                                   int max_neighbours,
                                                   const std::vector<bool>& polished = {});

/// The candidates ordered by distance to `spec`, nearest first.
std::vector<int64_t> NearestFirst(const CaseDistance& distance, const CaseSpec& spec,
                                  const std::vector<PlanInput>& candidates);

}  // namespace cavopt
