// The guidance loop's situation, shared by the re-solve benchmarks: the
// nominal plan on the options' mesh, flown 10 s through a +5 % dense
// atmosphere, and what the loop then re-solves (spec §10).
#pragma once

#include <optional>

#include "core/case_solver.hpp"
#include "core/guidance_simulation.hpp"
#include "core/rk4_propagator.hpp"

namespace cavopt {

struct GuidanceLeg {
  CaseResult plan;
  CavParameters next;  // the re-solve's problem from the true state after 10 s
  StartPoint duals;    // the plan's multipliers
  /// The re-solve's seed: the remaining plan on the plan's mesh, or on
  /// `mesh` (one of the plan mesh's degrees: the multipliers fit it).
  CaseSeed Seed(const std::optional<Mesh>& mesh = std::nullopt) const {
    const Mesh& on = mesh ? *mesh : plan.mesh;
    return CaseSeed{next, on, ResolveStart(next, on, *plan.trajectory, 10.0, duals)};
  }
};

/// Empty if the plan does not converge.
inline std::optional<GuidanceLeg> MakeGuidanceLeg(const CaseSolver::Options& o, int nodes) {
  const CavParameters p;
  GuidanceLeg c;
  c.plan = SolveCase(o, p, nodes);
  if (!c.plan.Converged() || !c.plan.trajectory) return std::nullopt;
  PropagationOptions env;
  env.step = 1.0;
  env.max_time = 10.0;
  env.dispersion.density_scale = 1.05;
  State<double> x0{};
  for (int i = 0; i < kStateDim; ++i) x0[i] = c.plan.trajectory->Node(0)(i);
  const ControlLaw law = InterpolatedControl(*c.plan.trajectory, p.alpha_min, p.alpha_max);
  const PropagationResult leg = PropagateToImpact(p, x0, 0.0, law, env);
  c.next = ResolveParameters(p, leg.final_state, 0.0);
  c.duals = StartPoint{Eigen::VectorXd(), c.plan.summary.lambda, c.plan.summary.z_lo,
                       c.plan.summary.z_up};
  return c;
}

}  // namespace cavopt
