// Our KKT factorization (kkt/) as Ipopt's linear solver: registration of the
// MA57-shaped entry points with Debian's Ipopt 3.11 run-time loader. The
// contract and where the state lives: kkt/hsl_ma57_interface.hpp.
#pragma once

namespace cavopt {

/// The name of our factorization in IpoptSolver::Options::linear_solver.
inline constexpr const char* kKktLinearSolver = "cavopt";

/// Registers kkt's MA57 entry points with Ipopt's loader (LSL_setMA57),
/// once per process: the one process-wide registration, which Ipopt's
/// loader keeps in its own globals. Afterwards `linear_solver ma57` uses
/// them; each call still needs a kkt::Ma57Context on its thread.
void RegisterKktWithIpopt();

/// Whether Ipopt's loader reports MA57 as available (LSL_isMA57available).
bool IpoptHasMa57();

}  // namespace cavopt
