// cavopt: parametric design studies of the Common Aero Vehicle.
#include <CLI/CLI.hpp>

#include "cli/blas_threads.hpp"
#include "cli/export_command.hpp"
#include "cli/guide_command.hpp"
#include "cli/solve_command.hpp"
#include "cli/study_commands.hpp"

int main(int argc, char** argv) {
  cavopt::UseOneBlasThread();
  CLI::App app{"cavopt - CAV trajectory optimization by the Legendre pseudospectral method"};
  app.require_subcommand(1);
  int exit_code = 0;
  cavopt::AddSolveCommand(app, &exit_code);
  cavopt::AddExportCommand(app, &exit_code);
  cavopt::AddStudyCommands(app, &exit_code);
  cavopt::AddGuideCommand(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}
