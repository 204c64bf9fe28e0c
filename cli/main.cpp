// cavopt: parametric design studies of the Common Aero Vehicle.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "cli/blas_kernel.hpp"
#include "cli/blas_threads.hpp"
#include "cli/cluster_commands.hpp"
#include "cli/export_command.hpp"
#include "cli/guide_command.hpp"
#include "cli/report_command.hpp"
#include "cli/solve_command.hpp"
#include "cli/study_commands.hpp"

int main(int argc, char** argv) {
  cavopt::PinBlasKernel(argv);  // may re-execute this program once
  cavopt::UseOneBlasThread();
  CLI::App app{"cavopt - CAV trajectory optimization by the Legendre pseudospectral method"};
  app.require_subcommand(1);
  int exit_code = 0;
  cavopt::AddSolveCommand(app, &exit_code);
  cavopt::AddExportCommand(app, &exit_code);
  cavopt::AddStudyCommands(app, &exit_code);
  cavopt::AddGuideCommand(app, &exit_code);
  cavopt::AddClusterCommands(app, &exit_code);
  cavopt::AddReportCommand(app, &exit_code);
  // A first word that is no command is named as such (CLI11 would say only
  // that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      if (!sub->get_group().empty()) names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "cavopt: unknown command '" << argv[1] << "' (commands: " << names
                << "; cavopt --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}
